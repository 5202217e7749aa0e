# regime_density.gp, written by scripts/regime_map: gnuplot regime_density.gp (PNG),
# gnuplot -e "format='pdf'" regime_density.gp (PDF). Data: regime_density.dat.
if (!exists("format")) format = "png"
set encoding utf8
if (format eq "pdf") { set terminal pdfcairo size 17cm,8cm enhanced font "DejaVu Sans,9" } \
else { set terminal pngcairo size 1200,560 enhanced font "DejaVu Sans,12" }
set output "regime_density." . format
set multiplot layout 1,2
set logscale x 2
set xrange [400:16000]
set xtics ("625" 625, "2500" 2500, "10000" 10000)
set grid
set xlabel "grain density {/Symbol r}_{m} (kg/m^3; glass 2500)"
set ylabel "exponent of the tip speed in {/:Italic P}_{I}"
set yrange [0.2:0.6]
set key bottom left
set title "the speed law (100-300 kPa, 2 seeds)"
plot "regime_density.dat" using 1:2:3 with yerrorbars pt 7 ps 1.4 lc 1 title "measured, +- standard error", \
     0.5 with lines dt 2 lc 8 title "the paper: 1/2"
set ylabel "arrest time (ms, 4 cm cell)"
set logscale y 2
set yrange [1:16]
set key top left
set title "when the tips stop"
plot "regime_density.dat" using 1:(($4+$5)/2):4:5 with yerrorbars pt 5 ps 1.4 lc 2 title "t_{stop}, range over runs", \
     "" using 1:6 with linespoints dt 3 pt 1 lc 8 title "{/:Italic L} / {/:Italic c}", \
     10*4/7 with lines dt 2 lc 8 title "10 ms in the paper's 7 cm, scaled to 4 cm"
unset multiplot
