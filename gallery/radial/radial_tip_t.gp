# radial_tip_t.gp, written by `aerofrac figures`. Restyle it freely, then redraw in this folder:
#   gnuplot radial_tip_t.gp                       (the PNG)
#   gnuplot -e "format='pdf'" radial_tip_t.gp    (the PDF)
# Data: radial_tip_t.csv: a block per group: t, the mean of R_t over its seeds and their
# range (band).
if (!exists("format")) format = "png"
set encoding utf8
if (format eq "pdf") {
  set terminal pdfcairo size 17cm,9cm enhanced font "DejaVu Sans,9"
} else {
  set terminal pngcairo size 1200,640 enhanced font "DejaVu Sans,12"
}
if (!exists("outfile")) outfile = "radial_tip_t." . format
set output outfile
set datafile separator comma
set grid
set key outside right top Left reverse samplen 2
set autoscale xfix
set xlabel "{/:Italic t} (ms)"
set ylabel "{/:Italic R}_{t} (mm), from the hole's edge"
nsets = 9
array label[9] = ["{/:Italic P}_{I} = 2 kPa, dx = 0 m (3 seeds)", "{/:Italic P}_{I} = 5 kPa, dx = 0 m (3 seeds)", "{/:Italic P}_{I} = 10 kPa, dx = 0 m (3 seeds)", "{/:Italic P}_{I} = 30 kPa, dx = 0 m (3 seeds)", "{/:Italic P}_{I} = 60 kPa, dx = 0 m (3 seeds)", "{/:Italic P}_{I} = 100 kPa, dx = 0 m (3 seeds)", "{/:Italic P}_{I} = 200 kPa, dx = 0 m (3 seeds)", "{/:Italic P}_{I} = 200 kPa, dx = 0.00021 m (3 seeds)", "{/:Italic P}_{I} = 300 kPa, dx = 0 m (3 seeds)"]
plot for [g=0:nsets-1] "radial_tip_t.csv" skip 1 using 3:(column(1)==g ? column(5) : NaN):(column(1)==g ? column(6) : NaN) \
       with filledcurves fs transparent solid 0.2 noborder lc g+1 notitle, \
     for [g=0:nsets-1] "radial_tip_t.csv" skip 1 using 3:(column(1)==g ? column(4) : NaN) \
       with lines lw 2 lc g+1 title label[g+1]
