# fig6_k_mean.gp, written by `aerofrac figures`. Restyle it freely, then redraw in this folder:
#   gnuplot fig6_k_mean.gp                                         (the PNG)
#   gnuplot -e "format='pdf'" fig6_k_mean.gp                      (the PDF)
# Data: fig6_k_mean.csv, one block of rows per group of runs (column 'group': a P_I, or a point of
# the varied keys; the key names it): the mean over
# seeds (line) and, where there are several seeds, their min-max band.
if (!exists("format")) format = "png"
set encoding utf8
if (format eq "pdf") {
  set terminal pdfcairo size 17cm,9cm enhanced font "DejaVu Sans,9"
} else {
  set terminal pngcairo size 1200,640 enhanced font "DejaVu Sans,12"
}
if (!exists("outfile")) outfile = "fig6_k_mean." . format
set output outfile
set datafile separator comma
set grid
set key outside right top Left reverse samplen 2
set autoscale xfix
set xlabel "{/:Italic t} (ms)"
set ylabel "⟨{/:Italic k}⟩ (rad/mm)"
# What it shows: Mean finger wavenumber <k> (Eq. 4)
ngroups = 5
array label[5] = ["{/:Italic P}_{I} = 100 kPa (2 seeds)", "{/:Italic P}_{I} = 150 kPa (2 seeds)", "{/:Italic P}_{I} = 200 kPa (2 seeds)", "{/:Italic P}_{I} = 250 kPa (2 seeds)", "{/:Italic P}_{I} = 300 kPa (2 seeds)"]
plot for [g=0:ngroups-1] "fig6_k_mean.csv" skip 1 using 3:(column(1)==g ? column(5) : NaN):(column(1)==g ? column(6) : NaN) \
       with filledcurves fs transparent solid 0.2 noborder lc g+1 notitle, \
     for [g=0:ngroups-1] "fig6_k_mean.csv" skip 1 using 3:(column(1)==g ? column(4) : NaN) \
       with lines lw 2 lc g+1 title label[g+1]
