# radial_dimension.gp, written by `aerofrac figures`. Restyle it freely, then redraw in this folder:
#   gnuplot radial_dimension.gp                       (the PNG)
#   gnuplot -e "format='pdf'" radial_dimension.gp    (the PDF)
# Data: radial_dimension.csv: a row per run: P_I, seed, the pattern's box-counting and
# mass-radius dimensions at its last row that has them (NaN: too small a pattern).
if (!exists("format")) format = "png"
set encoding utf8
if (format eq "pdf") {
  set terminal pdfcairo size 17cm,9cm enhanced font "DejaVu Sans,9"
} else {
  set terminal pngcairo size 1200,640 enhanced font "DejaVu Sans,12"
}
if (!exists("outfile")) outfile = "radial_dimension." . format
set output outfile
set datafile separator comma
set grid
set key outside right top Left reverse samplen 2
set logscale x
set xlabel "{/:Italic P}_{I} (kPa)"
set ylabel "dimension"
set yrange [1:2.1]
set offsets graph 0.05, graph 0.05, 0, 0
plot "radial_dimension.csv" skip 1 using 1:3 with points pt 7 ps 1.3 lc 1 title "box counting", \
     "radial_dimension.csv" skip 1 using 1:4 with points pt 6 ps 1.3 lc 2 title "mass-radius"
