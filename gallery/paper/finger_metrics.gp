# finger_metrics.gp: written by scripts/finger_metrics; gnuplot finger_metrics.gp
set xlabel 't (ms)'
set grid lc rgb '#dddddd'
set xrange [0:17.5]
set terminal pngcairo size 1500,950 font 'DejaVu Sans,11'
set output 'finger_metrics.png'
set multiplot layout 2,3 margins 0.06,0.98,0.07,0.91 spacing 0.07,0.1
set ylabel '<k> (rad/mm)'
set yrange [0:3.355]
set key at screen 0.5,0.985 center top horizontal font ',11' samplen 2
plot 'finger_metrics.dat' index 0 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 1 notitle, \
     '' index 0 using 1:2 with lines lw 2 lc 1 title 'P_I = 50 kPa', \
     'finger_metrics.dat' index 1 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 2 notitle, \
     '' index 1 using 1:2 with lines lw 2 lc 2 title 'P_I = 100 kPa', \
     'finger_metrics.dat' index 2 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 3 notitle, \
     '' index 2 using 1:2 with lines lw 2 lc 3 title 'P_I = 150 kPa', \
     'finger_metrics.dat' index 3 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 4 notitle, \
     '' index 3 using 1:2 with lines lw 2 lc 4 title 'P_I = 200 kPa', \
     'finger_metrics.dat' index 4 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 5 notitle, \
     '' index 4 using 1:2 with lines lw 2 lc 5 title 'P_I = 250 kPa', \
     'finger_metrics.dat' index 5 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 6 notitle, \
     '' index 5 using 1:2 with lines lw 2 lc 6 title 'P_I = 300 kPa'
set ylabel 'k_{peak} (rad/mm)'
set yrange [0:3.513]
unset key
plot 'finger_metrics.dat' index 6 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 1 notitle, \
     '' index 6 using 1:2 with lines lw 2 lc 1 title 'P_I = 50 kPa', \
     'finger_metrics.dat' index 7 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 2 notitle, \
     '' index 7 using 1:2 with lines lw 2 lc 2 title 'P_I = 100 kPa', \
     'finger_metrics.dat' index 8 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 3 notitle, \
     '' index 8 using 1:2 with lines lw 2 lc 3 title 'P_I = 150 kPa', \
     'finger_metrics.dat' index 9 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 4 notitle, \
     '' index 9 using 1:2 with lines lw 2 lc 4 title 'P_I = 200 kPa', \
     'finger_metrics.dat' index 10 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 5 notitle, \
     '' index 10 using 1:2 with lines lw 2 lc 5 title 'P_I = 250 kPa', \
     'finger_metrics.dat' index 11 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 6 notitle, \
     '' index 11 using 1:2 with lines lw 2 lc 6 title 'P_I = 300 kPa'
set ylabel 'fingers per row, fixed band'
set yrange [0:20.71]
unset key
plot 'finger_metrics.dat' index 12 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 1 notitle, \
     '' index 12 using 1:2 with lines lw 2 lc 1 title 'P_I = 50 kPa', \
     'finger_metrics.dat' index 13 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 2 notitle, \
     '' index 13 using 1:2 with lines lw 2 lc 2 title 'P_I = 100 kPa', \
     'finger_metrics.dat' index 14 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 3 notitle, \
     '' index 14 using 1:2 with lines lw 2 lc 3 title 'P_I = 150 kPa', \
     'finger_metrics.dat' index 15 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 4 notitle, \
     '' index 15 using 1:2 with lines lw 2 lc 4 title 'P_I = 200 kPa', \
     'finger_metrics.dat' index 16 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 5 notitle, \
     '' index 16 using 1:2 with lines lw 2 lc 5 title 'P_I = 250 kPa', \
     'finger_metrics.dat' index 17 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 6 notitle, \
     '' index 17 using 1:2 with lines lw 2 lc 6 title 'P_I = 300 kPa'
set ylabel 'fingers per row, outer half of Y_t'
set yrange [0:17.94]
unset key
plot 'finger_metrics.dat' index 18 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 1 notitle, \
     '' index 18 using 1:2 with lines lw 2 lc 1 title 'P_I = 50 kPa', \
     'finger_metrics.dat' index 19 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 2 notitle, \
     '' index 19 using 1:2 with lines lw 2 lc 2 title 'P_I = 100 kPa', \
     'finger_metrics.dat' index 20 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 3 notitle, \
     '' index 20 using 1:2 with lines lw 2 lc 3 title 'P_I = 150 kPa', \
     'finger_metrics.dat' index 21 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 4 notitle, \
     '' index 21 using 1:2 with lines lw 2 lc 4 title 'P_I = 200 kPa', \
     'finger_metrics.dat' index 22 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 5 notitle, \
     '' index 22 using 1:2 with lines lw 2 lc 5 title 'P_I = 250 kPa', \
     'finger_metrics.dat' index 23 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 6 notitle, \
     '' index 23 using 1:2 with lines lw 2 lc 6 title 'P_I = 300 kPa'
set ylabel 'finger width (mm)'
set yrange [0:4.148]
unset key
plot 'finger_metrics.dat' index 24 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 1 notitle, \
     '' index 24 using 1:2 with lines lw 2 lc 1 title 'P_I = 50 kPa', \
     'finger_metrics.dat' index 25 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 2 notitle, \
     '' index 25 using 1:2 with lines lw 2 lc 2 title 'P_I = 100 kPa', \
     'finger_metrics.dat' index 26 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 3 notitle, \
     '' index 26 using 1:2 with lines lw 2 lc 3 title 'P_I = 150 kPa', \
     'finger_metrics.dat' index 27 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 4 notitle, \
     '' index 27 using 1:2 with lines lw 2 lc 4 title 'P_I = 200 kPa', \
     'finger_metrics.dat' index 28 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 5 notitle, \
     '' index 28 using 1:2 with lines lw 2 lc 5 title 'P_I = 250 kPa', \
     'finger_metrics.dat' index 29 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 6 notitle, \
     '' index 29 using 1:2 with lines lw 2 lc 6 title 'P_I = 300 kPa'
set ylabel 'Y_t (cm)'
set yrange [0:5.483]
unset key
plot 'finger_metrics.dat' index 30 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 1 notitle, \
     '' index 30 using 1:2 with lines lw 2 lc 1 title 'P_I = 50 kPa', \
     'finger_metrics.dat' index 31 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 2 notitle, \
     '' index 31 using 1:2 with lines lw 2 lc 2 title 'P_I = 100 kPa', \
     'finger_metrics.dat' index 32 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 3 notitle, \
     '' index 32 using 1:2 with lines lw 2 lc 3 title 'P_I = 150 kPa', \
     'finger_metrics.dat' index 33 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 4 notitle, \
     '' index 33 using 1:2 with lines lw 2 lc 4 title 'P_I = 200 kPa', \
     'finger_metrics.dat' index 34 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 5 notitle, \
     '' index 34 using 1:2 with lines lw 2 lc 5 title 'P_I = 250 kPa', \
     'finger_metrics.dat' index 35 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 6 notitle, \
     '' index 35 using 1:2 with lines lw 2 lc 6 title 'P_I = 300 kPa'
unset multiplot
set terminal pdfcairo size 15in,9.5in font 'DejaVu Sans,11'
set output 'finger_metrics.pdf'
set multiplot layout 2,3 margins 0.06,0.98,0.07,0.91 spacing 0.07,0.1
set ylabel '<k> (rad/mm)'
set yrange [0:3.355]
set key at screen 0.5,0.985 center top horizontal font ',11' samplen 2
plot 'finger_metrics.dat' index 0 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 1 notitle, \
     '' index 0 using 1:2 with lines lw 2 lc 1 title 'P_I = 50 kPa', \
     'finger_metrics.dat' index 1 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 2 notitle, \
     '' index 1 using 1:2 with lines lw 2 lc 2 title 'P_I = 100 kPa', \
     'finger_metrics.dat' index 2 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 3 notitle, \
     '' index 2 using 1:2 with lines lw 2 lc 3 title 'P_I = 150 kPa', \
     'finger_metrics.dat' index 3 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 4 notitle, \
     '' index 3 using 1:2 with lines lw 2 lc 4 title 'P_I = 200 kPa', \
     'finger_metrics.dat' index 4 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 5 notitle, \
     '' index 4 using 1:2 with lines lw 2 lc 5 title 'P_I = 250 kPa', \
     'finger_metrics.dat' index 5 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 6 notitle, \
     '' index 5 using 1:2 with lines lw 2 lc 6 title 'P_I = 300 kPa'
set ylabel 'k_{peak} (rad/mm)'
set yrange [0:3.513]
unset key
plot 'finger_metrics.dat' index 6 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 1 notitle, \
     '' index 6 using 1:2 with lines lw 2 lc 1 title 'P_I = 50 kPa', \
     'finger_metrics.dat' index 7 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 2 notitle, \
     '' index 7 using 1:2 with lines lw 2 lc 2 title 'P_I = 100 kPa', \
     'finger_metrics.dat' index 8 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 3 notitle, \
     '' index 8 using 1:2 with lines lw 2 lc 3 title 'P_I = 150 kPa', \
     'finger_metrics.dat' index 9 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 4 notitle, \
     '' index 9 using 1:2 with lines lw 2 lc 4 title 'P_I = 200 kPa', \
     'finger_metrics.dat' index 10 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 5 notitle, \
     '' index 10 using 1:2 with lines lw 2 lc 5 title 'P_I = 250 kPa', \
     'finger_metrics.dat' index 11 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 6 notitle, \
     '' index 11 using 1:2 with lines lw 2 lc 6 title 'P_I = 300 kPa'
set ylabel 'fingers per row, fixed band'
set yrange [0:20.71]
unset key
plot 'finger_metrics.dat' index 12 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 1 notitle, \
     '' index 12 using 1:2 with lines lw 2 lc 1 title 'P_I = 50 kPa', \
     'finger_metrics.dat' index 13 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 2 notitle, \
     '' index 13 using 1:2 with lines lw 2 lc 2 title 'P_I = 100 kPa', \
     'finger_metrics.dat' index 14 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 3 notitle, \
     '' index 14 using 1:2 with lines lw 2 lc 3 title 'P_I = 150 kPa', \
     'finger_metrics.dat' index 15 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 4 notitle, \
     '' index 15 using 1:2 with lines lw 2 lc 4 title 'P_I = 200 kPa', \
     'finger_metrics.dat' index 16 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 5 notitle, \
     '' index 16 using 1:2 with lines lw 2 lc 5 title 'P_I = 250 kPa', \
     'finger_metrics.dat' index 17 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 6 notitle, \
     '' index 17 using 1:2 with lines lw 2 lc 6 title 'P_I = 300 kPa'
set ylabel 'fingers per row, outer half of Y_t'
set yrange [0:17.94]
unset key
plot 'finger_metrics.dat' index 18 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 1 notitle, \
     '' index 18 using 1:2 with lines lw 2 lc 1 title 'P_I = 50 kPa', \
     'finger_metrics.dat' index 19 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 2 notitle, \
     '' index 19 using 1:2 with lines lw 2 lc 2 title 'P_I = 100 kPa', \
     'finger_metrics.dat' index 20 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 3 notitle, \
     '' index 20 using 1:2 with lines lw 2 lc 3 title 'P_I = 150 kPa', \
     'finger_metrics.dat' index 21 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 4 notitle, \
     '' index 21 using 1:2 with lines lw 2 lc 4 title 'P_I = 200 kPa', \
     'finger_metrics.dat' index 22 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 5 notitle, \
     '' index 22 using 1:2 with lines lw 2 lc 5 title 'P_I = 250 kPa', \
     'finger_metrics.dat' index 23 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 6 notitle, \
     '' index 23 using 1:2 with lines lw 2 lc 6 title 'P_I = 300 kPa'
set ylabel 'finger width (mm)'
set yrange [0:4.148]
unset key
plot 'finger_metrics.dat' index 24 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 1 notitle, \
     '' index 24 using 1:2 with lines lw 2 lc 1 title 'P_I = 50 kPa', \
     'finger_metrics.dat' index 25 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 2 notitle, \
     '' index 25 using 1:2 with lines lw 2 lc 2 title 'P_I = 100 kPa', \
     'finger_metrics.dat' index 26 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 3 notitle, \
     '' index 26 using 1:2 with lines lw 2 lc 3 title 'P_I = 150 kPa', \
     'finger_metrics.dat' index 27 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 4 notitle, \
     '' index 27 using 1:2 with lines lw 2 lc 4 title 'P_I = 200 kPa', \
     'finger_metrics.dat' index 28 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 5 notitle, \
     '' index 28 using 1:2 with lines lw 2 lc 5 title 'P_I = 250 kPa', \
     'finger_metrics.dat' index 29 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 6 notitle, \
     '' index 29 using 1:2 with lines lw 2 lc 6 title 'P_I = 300 kPa'
set ylabel 'Y_t (cm)'
set yrange [0:5.483]
unset key
plot 'finger_metrics.dat' index 30 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 1 notitle, \
     '' index 30 using 1:2 with lines lw 2 lc 1 title 'P_I = 50 kPa', \
     'finger_metrics.dat' index 31 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 2 notitle, \
     '' index 31 using 1:2 with lines lw 2 lc 2 title 'P_I = 100 kPa', \
     'finger_metrics.dat' index 32 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 3 notitle, \
     '' index 32 using 1:2 with lines lw 2 lc 3 title 'P_I = 150 kPa', \
     'finger_metrics.dat' index 33 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 4 notitle, \
     '' index 33 using 1:2 with lines lw 2 lc 4 title 'P_I = 200 kPa', \
     'finger_metrics.dat' index 34 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 5 notitle, \
     '' index 34 using 1:2 with lines lw 2 lc 5 title 'P_I = 250 kPa', \
     'finger_metrics.dat' index 35 using 1:($2-$3 > 0 ? $2-$3 : 0):($2+$3) with filledcurves fs transparent solid 0.15 noborder lc 6 notitle, \
     '' index 35 using 1:2 with lines lw 2 lc 6 title 'P_I = 300 kPa'
unset multiplot
