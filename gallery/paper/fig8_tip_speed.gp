# fig8_tip_speed.gp, written by `aerofrac figures`. Restyle it freely, then redraw in this folder:
#   gnuplot fig8_tip_speed.gp                       (the PNG)
#   gnuplot -e "format='pdf'" fig8_tip_speed.gp    (the PDF)
# Data: fig8_tip_speed.csv: a row per run: P_I, seed, the tip speed on the linear
# stretch, and whether it fingers (figures.json's tip_speed gives the rule).
if (!exists("format")) format = "png"
set encoding utf8
if (format eq "pdf") {
  set terminal pdfcairo size 17cm,9cm enhanced font "DejaVu Sans,9"
} else {
  set terminal pngcairo size 1200,640 enhanced font "DejaVu Sans,12"
}
if (!exists("outfile")) outfile = "fig8_tip_speed." . format
set output outfile
set datafile separator comma
set grid
set key outside right top Left reverse samplen 2
set logscale xy
set xtics 12.5, 2
set ytics 0.125, 2
set mxtics 2
set mytics 2
set xlabel "{/:Italic P}_{I} (kPa)"
set ylabel "tip speed {/:Italic v} (m/s)"
set xrange [40:375]
set yrange [2.58824:9.84221]
A = 1.00460173
gamma = 0.36263722
plot "fig8_tip_speed.csv" skip 1 using 1:(column(4)==1 ? column(3) : NaN) with points pt 7 ps 1.3 lc 1 title "runs that finger", \
     "fig8_tip_speed.csv" skip 1 using 1:(column(4)==0 ? column(3) : NaN) with points pt 6 ps 1.3 lc 2 title "runs that do not finger", \
     A * x**gamma with lines lw 2 lc rgb "black" title "{/:Italic v} ∝ {/:Italic P}_{I}^{γ}, γ = 0.363 ± 0.024"
