# fig4_tip.gp, written by `aerofrac figures`. Restyle it freely, then redraw in this folder:
#   gnuplot fig4_tip.gp                                         (the PNG)
#   gnuplot -e "format='pdf'" fig4_tip.gp                      (the PDF)
# Data: fig4_tip.csv, one block of rows per group of runs (column 'group': a P_I, or a point of
# the varied keys; the key names it): the mean over
# seeds (line) and, where there are several seeds, their min-max band.
if (!exists("format")) format = "png"
set encoding utf8
if (format eq "pdf") {
  set terminal pdfcairo size 17cm,9cm enhanced font "DejaVu Sans,9"
} else {
  set terminal pngcairo size 1200,640 enhanced font "DejaVu Sans,12"
}
if (!exists("outfile")) outfile = "fig4_tip." . format
set output outfile
set datafile separator comma
set grid
set key outside right top Left reverse samplen 2
set autoscale xfix
set yrange [0:*]
set xlabel "{/:Italic t} (ms)"
set ylabel "{/:Italic Y}_{t} (cm)"
# The window of the fit of beta (figures.json).
set arrow 1 from 0.200034883, graph 0 to 0.200034883, graph 1 nohead dt 2 lc rgb "gray40"
set arrow 2 from 5.90003503, graph 0 to 5.90003503, graph 1 nohead dt 2 lc rgb "gray40"
# What it shows: Most advanced finger tip
set key title "{/:Italic Y}_{t} ∝ {/:Italic P}_{I}^{β}: β = 0.416 ± 0.068\n(fitted between the dashed lines,\nwithout {/:Italic P}_{I} = 50 kPa)" left
ngroups = 6
array label[6] = ["{/:Italic P}_{I} = 50 kPa (2 seeds)", "{/:Italic P}_{I} = 100 kPa (2 seeds)", "{/:Italic P}_{I} = 150 kPa (2 seeds)", "{/:Italic P}_{I} = 200 kPa (2 seeds)", "{/:Italic P}_{I} = 250 kPa (2 seeds)", "{/:Italic P}_{I} = 300 kPa (2 seeds)"]
plot for [g=0:ngroups-1] "fig4_tip.csv" skip 1 using 3:(column(1)==g ? column(5) : NaN):(column(1)==g ? column(6) : NaN) \
       with filledcurves fs transparent solid 0.2 noborder lc g+1 notitle, \
     for [g=0:ngroups-1] "fig4_tip.csv" skip 1 using 3:(column(1)==g ? column(4) : NaN) \
       with lines lw 2 lc g+1 title label[g+1]
