# default_montage_density.gp: default_montage_density.png as a PDF (17 cm wide), for a paper, as
# `aerofrac figures` writes one beside its montages.
#   gnuplot default_montage_density.gp
if (!exists("outfile")) outfile = "default_montage_density.pdf"
set terminal pdfcairo size 17cm,4.6958cm
set output outfile
unset border
unset tics
unset key
set margins 0, 0, 0, 0
set size ratio -1
set xrange [-0.5:1716-0.5]
set yrange [-0.5:474-0.5]
plot "default_montage_density.png" binary filetype=png with rgbimage
