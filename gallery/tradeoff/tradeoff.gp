# tradeoff.gp, written by `aerofrac tradeoff`: `gnuplot tradeoff.gp` draws tradeoff.png,
# `gnuplot -e "format='pdf'" tradeoff.gp` tradeoff.pdf.
if (!exists("format")) format = "png"
set encoding utf8
if (format eq "pdf") {
  set terminal pdfcairo size 17cm,11cm enhanced font "DejaVu Sans,8"
} else {
  set terminal pngcairo size 1200,700 enhanced font "DejaVu Sans,12"
}
set output 'tradeoff.' . format
set logscale xy
set xrange [1.267:30.21]
set yrange [0.003046:0.6497]
set xlabel 'wall time (s; the reference: 9.5 s)'
set ylabel 'error against the reference (relative L2)'
set rmargin at screen 0.70
set key at screen 0.72, screen 0.97 left top Left reverse
set grid
set xtics ('2' 2, '5' 5, '10' 10, '20' 20)
set label '12' at first 1.457, first 0.4493 left offset 0.8,0 font ',8'
set label '17' at first 2.248, first 0.04997 left offset 0.8,0 font ',8'
set label '5' at first 2.569, first 0.05661 left offset 0.8,0 font ',8'
set label '4' at first 3.773, first 0.05449 left offset 0.8,0 font ',8'
set label '18' at first 4.431, first 0.03729 center offset 0,0.9 font ',8'
set label '6' at first 4.603, first 0.03729 center offset 0,-0.9 font ',8'
set label '11' at first 4.672, first 0.03842 center offset 0,0.9 font ',8'
set label '7' at first 4.759, first 0.06151 center offset 0,-0.9 font ',8'
set label '9' at first 4.893, first 0.04892 center offset 0,0.9 font ',8'
set label '10' at first 5.366, first 0.03525 center offset 0,0.9 font ',8'
set label '16' at first 5.513, first 0.2042 center offset 0,-0.9 font ',8'
set label '3' at first 5.776, first 0.03842 center offset 0,0.9 font ',8'
set label '8' at first 7.036, first 0.05612 left offset 0.8,0 font ',8'
set label '15' at first 7.471, first 0.2948 left offset 0.8,0 font ',8'
set label '2' at first 9.572, first 0.03732 left offset 0.8,0 font ',8'
set label '13' at first 11.41, first 0.06707 left offset 0.8,0 font ',8'
set label '1' at first 17.63, first 0.03513 left offset 0.8,0 font ',8'
set label '14' at first 26.27, first 0.08848 left offset 0.8,0 font ',8'
set label ' 1  finer' at screen 0.73, screen 0.7400 font ',9' noenhanced
set label ' 2  perturbed' at screen 0.73, screen 0.7060 font ',9' noenhanced
set label ' 3  n20' at screen 0.73, screen 0.6720 font ',9' noenhanced
set label ' 4  n10' at screen 0.73, screen 0.6380 font ',9' noenhanced
set label ' 5  n5' at screen 0.73, screen 0.6040 font ',9' noenhanced
set label ' 6  gas_every_5' at screen 0.73, screen 0.5700 font ',9' noenhanced
set label ' 7  gas_every_20' at screen 0.73, screen 0.5360 font ',9' noenhanced
set label ' 8  implicit' at screen 0.73, screen 0.5020 font ',9' noenhanced
set label ' 9  implicit_every_10' at screen 0.73, screen 0.4680 font ',9' noenhanced
set label '10  skin_0.5' at screen 0.73, screen 0.4340 font ',9' noenhanced
set label '11  frames_256' at screen 0.73, screen 0.4000 font ',9' noenhanced
set label '12  grains_x2' at screen 0.73, screen 0.3660 font ',9' noenhanced
set label '13  dx_half' at screen 0.73, screen 0.3320 font ',9' noenhanced
set label '14  dx_third' at screen 0.73, screen 0.2980 font ',9' noenhanced
set label '15  kernel_2d' at screen 0.73, screen 0.2640 font ',9' noenhanced
set label '16  kernel_5d' at screen 0.73, screen 0.2300 font ',9' noenhanced
set label '17  preset_preview' at screen 0.73, screen 0.1960 font ',9' noenhanced
set label '18  preset_standard' at screen 0.73, screen 0.1620 font ',9' noenhanced
set arrow from graph 0, first 0.01742 to graph 1, first 0.01742 nohead dt 2 lc rgb '#e69f00'
set label 'Y_{t} bias floor (perturbed)' at graph 0.02, first 0.01742 offset 0,0.6 font ',8' tc rgb '#e69f00'
set arrow from graph 0, first 0.004264 to graph 1, first 0.004264 nohead dt 2 lc rgb '#c8b400'
set label 'P(y) bias floor (perturbed)' at graph 0.02, first 0.004264 offset 0,0.6 font ',8' tc rgb '#c8b400'
plot 'tradeoff.dat' u 1:2 w p pt 7 ps 1.5 lc rgb '#9400d3' t '{/:Italic Y}_{t}({/:Italic t}) error', '' u 1:3 w p pt 5 ps 1.2 lc rgb '#009e73' t 'pressure field error', '' u 1:5 w p pt 6 ps 1.5 lc rgb '#e69f00' t '{/:Italic Y}_{t}({/:Italic t}) bias (seed ensemble)', '' u 1:6 w p pt 4 ps 1.2 lc rgb '#c8b400' t '{/:Italic P}({/:Italic y}) bias (seed ensemble)'
