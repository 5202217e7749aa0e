# default_density_5ms.gp: default_density_5ms.png as a PDF (17 cm wide), for a paper, as `aerofrac figures` writes one beside
# its montages.
#   gnuplot default_density_5ms.gp
if (!exists("outfile")) outfile = "default_density_5ms.pdf"
set terminal pdfcairo size 17cm,15.1406cm
set output outfile
unset border
unset tics
unset key
set margins 0, 0, 0, 0
set size ratio -1
set xrange [-0.5:1024-0.5]
set yrange [-0.5:912-0.5]
plot "default_density_5ms.png" binary filetype=png with rgbimage
