# fig4_tip.gp, written by `aerofrac figures`. Restyle it freely, then redraw in this folder:
#   gnuplot fig4_tip.gp
# Data: fig4_tip.csv, one block of rows per group of runs (column 'group': a P_I, or a point of
# the varied keys; the key names it): the mean over
# seeds (line) and, where there are several seeds, their min-max band.
if (!exists("outfile")) outfile = "fig4_tip.png"
set terminal pngcairo size 1000,700 enhanced font "DejaVu Sans,12"
set output outfile
set datafile separator comma
set grid
set key top left
set xlabel "t (ms)"
set ylabel "Y_t (cm)"
# The window of the fit of beta (figures.json).
set arrow 1 from 0.300005862, graph 0 to 0.300005862, graph 1 nohead dt 2 lc rgb "gray40"
set arrow 2 from 2.24999663, graph 0 to 2.24999663, graph 1 nohead dt 2 lc rgb "gray40"
set title "Most advanced finger tip\nbeta = 0.506 +- 0.081 (Y_t ~ P_I^beta, fitted over dashed window)" noenhanced
ngroups = 6
array label[6] = ["P_I = 50 kPa (6 seeds)", "P_I = 100 kPa (6 seeds)", "P_I = 150 kPa (6 seeds)", "P_I = 200 kPa (6 seeds)", "P_I = 250 kPa (6 seeds)", "P_I = 300 kPa (6 seeds)"]
plot for [g=0:ngroups-1] "fig4_tip.csv" skip 1 using 3:(column(1)==g ? column(5) : NaN):(column(1)==g ? column(6) : NaN) \
       with filledcurves fs transparent solid 0.2 noborder lc g+1 notitle, \
     for [g=0:ngroups-1] "fig4_tip.csv" skip 1 using 3:(column(1)==g ? column(4) : NaN) \
       with lines lw 2 lc g+1 title label[g+1] noenhanced
