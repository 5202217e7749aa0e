# fig3_pressure.gp, written by `aerofrac figures`: fig3_pressure.png as a PDF (17 cm wide), for a paper.
#   gnuplot fig3_pressure.gp
if (!exists("outfile")) outfile = "fig3_pressure.pdf"
set terminal pdfcairo size 17cm,19.1744cm
set output outfile
unset border
unset tics
unset key
set margins 0, 0, 0, 0
set size ratio -1
set xrange [-0.5:2064-0.5]
set yrange [-0.5:2328-0.5]
plot "fig3_pressure.png" binary filetype=png with rgbimage
