# fig7_beta_t.gp, written by `aerofrac figures`. Restyle it freely, then redraw in this folder:
#   gnuplot fig7_beta_t.gp                       (the PNG)
#   gnuplot -e "format='pdf'" fig7_beta_t.gp    (the PDF)
# Data: fig7_beta_t.csv: beta(t), the slope of log Y_t on log P_I at each time, and its
# standard error (band); set 0 the runs that finger, set 1 (if any run was left out) all.
if (!exists("format")) format = "png"
set encoding utf8
if (format eq "pdf") {
  set terminal pdfcairo size 17cm,9cm enhanced font "DejaVu Sans,9"
} else {
  set terminal pngcairo size 1200,640 enhanced font "DejaVu Sans,12"
}
if (!exists("outfile")) outfile = "fig7_beta_t." . format
set output outfile
set datafile separator comma
set grid
set key outside right top Left reverse samplen 2
set autoscale xfix
set xlabel "{/:Italic t} (ms)"
set ylabel "β({/:Italic t})"
# The paper's exponent, 1/2.
set arrow 3 from graph 0, first 0.5 to graph 1, first 0.5 nohead dt 3 lc rgb "black"
set key title "β = 0.416 ± 0.068 over the window\n(dashed lines; dotted: 1/2)" left
set arrow 1 from 0.200034883, graph 0 to 0.200034883, graph 1 nohead dt 2 lc rgb "gray40"
set arrow 2 from 5.90003503, graph 0 to 5.90003503, graph 1 nohead dt 2 lc rgb "gray40"
nsets = 2
array label[2] = ["runs that finger", "all runs, with {/:Italic P}_{I} = 50 kPa"]
plot for [g=0:nsets-1] "fig7_beta_t.csv" skip 1 using 2:(column(1)==g ? column(3)-column(4) : NaN):(column(1)==g ? column(3)+column(4) : NaN) \
       with filledcurves fs transparent solid 0.2 noborder lc g+1 notitle, \
     for [g=0:nsets-1] "fig7_beta_t.csv" skip 1 using 2:(column(1)==g ? column(3) : NaN) \
       with lines lw 2 lc g+1 title label[g+1]
