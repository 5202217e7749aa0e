# radial_tip_pi.gp, written by `aerofrac figures`. Restyle it freely, then redraw in this folder:
#   gnuplot radial_tip_pi.gp                       (the PNG)
#   gnuplot -e "format='pdf'" radial_tip_pi.gp    (the PDF)
# Data: radial_tip_pi.csv: a row per run: P_I, seed, R_t at the latest time every run
# reached, R_t at the run's end and that end's time.
if (!exists("format")) format = "png"
set encoding utf8
if (format eq "pdf") {
  set terminal pdfcairo size 17cm,9cm enhanced font "DejaVu Sans,9"
} else {
  set terminal pngcairo size 1200,640 enhanced font "DejaVu Sans,12"
}
if (!exists("outfile")) outfile = "radial_tip_pi." . format
set output outfile
set datafile separator comma
set grid
set key outside right top Left reverse samplen 2
set logscale x
set xlabel "{/:Italic P}_{I} (kPa)"
set ylabel "{/:Italic R}_{t} (mm)"
set offsets graph 0.05, graph 0.05, 0, 0
plot "radial_tip_pi.csv" skip 1 using 1:3 with points pt 7 ps 1.3 lc 1 title "at {/:Italic t} = 0.5 ms", \
     "radial_tip_pi.csv" skip 1 using 1:4 with points pt 6 ps 1.3 lc 2 title "at the run's end"
