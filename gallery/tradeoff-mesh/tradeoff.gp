set terminal pngcairo size 1000,700
set output 'tradeoff.png'
set logscale xy
set xlabel 'wall time (s)'
set ylabel 'error against the reference (relative L2)'
set title 'aerofrac tradeoff: error against time (reference wall 99.5 s)'
set key top right
set grid
set arrow from graph 0, first 0.01742 to graph 1, first 0.01742 nohead dt 2 lc rgb '#e69f00'
set label 'Y_t bias floor (perturbed)' at graph 0.02, first 0.01742 offset 0,0.6 font ',8' tc rgb '#e69f00'
set arrow from graph 0, first 0.004264 to graph 1, first 0.004264 nohead dt 2 lc rgb '#c8b400'
set label 'P(y) bias floor (perturbed)' at graph 0.02, first 0.004264 offset 0,0.6 font ',8' tc rgb '#c8b400'
plot 'tradeoff.dat' u 1:2 w p pt 7 ps 1.5 t 'Y_t(t) error', '' u 1:2:4 w labels offset 0,1 font ',8' noenhanced notitle, '' u 1:3 w p pt 5 ps 1.2 t 'pressure field error', '' u 1:5 w p pt 6 ps 1.5 t 'Y_t(t) bias (seed ensemble)', '' u 1:6 w p pt 4 ps 1.2 t 'P(y) bias (seed ensemble)'
