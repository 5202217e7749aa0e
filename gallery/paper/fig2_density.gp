# fig2_density.gp, written by `aerofrac figures`: fig2_density.png as a PDF (17 cm wide), for a paper.
#   gnuplot fig2_density.gp
if (!exists("outfile")) outfile = "fig2_density.pdf"
set terminal pdfcairo size 17cm,19.1744cm
set output outfile
unset border
unset tics
unset key
set margins 0, 0, 0, 0
set size ratio -1
set xrange [-0.5:2064-0.5]
set yrange [-0.5:2328-0.5]
plot "fig2_density.png" binary filetype=png with rgbimage
