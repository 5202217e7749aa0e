set terminal pngcairo size 1000,700
set output 'tradeoff.png'
set logscale xy
set xlabel 'wall time (s)'
set ylabel 'error against the reference (relative L2)'
set title 'aerofrac tradeoff: error against time (reference wall 12.2 s)'
set key top right
set grid
plot 'tradeoff.dat' u 1:2 w p pt 7 ps 1.5 t 'Y_t(t)', '' u 1:2:4 w labels offset 0,1 font ',8' noenhanced notitle, '' u 1:3 w p pt 5 ps 1.2 t 'pressure field'
