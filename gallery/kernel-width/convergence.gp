set terminal pngcairo size 1400,840 font 'DejaVu Sans,11'
set output 'convergence.png'
set datafile separator ','
set multiplot layout 2,2
set xlabel 't (ms)'
set ylabel 'Y_t (mm)'
set key left top
set label 1 '100 kPa' at graph 0.85, 0.1
plot 'tip_PI100kPa-kernel2d.csv' every ::1 using ($1*1e3):(($2-$3)*1e3):(($2+$3)*1e3) with filledcurves lc rgb '#e7298a' fs transparent solid 0.2 notitle, 'tip_PI100kPa-kernel2d.csv' every ::1 using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#e7298a' title 'W = 2d, dx = d', 'tip_PI100kPa-kernel3d.csv' every ::1 using ($1*1e3):(($2-$3)*1e3):(($2+$3)*1e3) with filledcurves lc rgb '#7570b3' fs transparent solid 0.2 notitle, 'tip_PI100kPa-kernel3d.csv' every ::1 using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#7570b3' title 'W = 3d, dx = d', 'tip_PI100kPa-kernel5d.csv' every ::1 using ($1*1e3):(($2-$3)*1e3):(($2+$3)*1e3) with filledcurves lc rgb '#66a61e' fs transparent solid 0.2 notitle, 'tip_PI100kPa-kernel5d.csv' every ::1 using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#66a61e' title 'W = 5d, dx = d'
set label 1 '100 kPa' at graph 0.05, 0.1
set xlabel 'y, distance from the inlet (mm)'
set ylabel '(P - P_0) / P_I, averaged across the cell'
set key right top
plot 'pressure_PI100kPa-kernel2d.csv' every ::1 using ($1*1e3):($2-$3):($2+$3) with filledcurves lc rgb '#e7298a' fs transparent solid 0.2 notitle, 'pressure_PI100kPa-kernel2d.csv' every ::1 using ($1*1e3):2 with lines lw 2 lc rgb '#e7298a' title 'W = 2d, dx = d', 'pressure_PI100kPa-kernel3d.csv' every ::1 using ($1*1e3):($2-$3):($2+$3) with filledcurves lc rgb '#7570b3' fs transparent solid 0.2 notitle, 'pressure_PI100kPa-kernel3d.csv' every ::1 using ($1*1e3):2 with lines lw 2 lc rgb '#7570b3' title 'W = 3d, dx = d', 'pressure_PI100kPa-kernel5d.csv' every ::1 using ($1*1e3):($2-$3):($2+$3) with filledcurves lc rgb '#66a61e' fs transparent solid 0.2 notitle, 'pressure_PI100kPa-kernel5d.csv' every ::1 using ($1*1e3):2 with lines lw 2 lc rgb '#66a61e' title 'W = 5d, dx = d'
unset label 1
set xlabel 't (ms)'
set ylabel 'Y_t (mm)'
set key left top
set label 1 '300 kPa' at graph 0.85, 0.1
plot 'tip_PI300kPa-kernel2d.csv' every ::1 using ($1*1e3):(($2-$3)*1e3):(($2+$3)*1e3) with filledcurves lc rgb '#e7298a' fs transparent solid 0.2 notitle, 'tip_PI300kPa-kernel2d.csv' every ::1 using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#e7298a' title 'W = 2d, dx = d', 'tip_PI300kPa-kernel3d.csv' every ::1 using ($1*1e3):(($2-$3)*1e3):(($2+$3)*1e3) with filledcurves lc rgb '#7570b3' fs transparent solid 0.2 notitle, 'tip_PI300kPa-kernel3d.csv' every ::1 using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#7570b3' title 'W = 3d, dx = d', 'tip_PI300kPa-kernel5d.csv' every ::1 using ($1*1e3):(($2-$3)*1e3):(($2+$3)*1e3) with filledcurves lc rgb '#66a61e' fs transparent solid 0.2 notitle, 'tip_PI300kPa-kernel5d.csv' every ::1 using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#66a61e' title 'W = 5d, dx = d'
set label 1 '300 kPa' at graph 0.05, 0.1
set xlabel 'y, distance from the inlet (mm)'
set ylabel '(P - P_0) / P_I, averaged across the cell'
set key right top
plot 'pressure_PI300kPa-kernel2d.csv' every ::1 using ($1*1e3):($2-$3):($2+$3) with filledcurves lc rgb '#e7298a' fs transparent solid 0.2 notitle, 'pressure_PI300kPa-kernel2d.csv' every ::1 using ($1*1e3):2 with lines lw 2 lc rgb '#e7298a' title 'W = 2d, dx = d', 'pressure_PI300kPa-kernel3d.csv' every ::1 using ($1*1e3):($2-$3):($2+$3) with filledcurves lc rgb '#7570b3' fs transparent solid 0.2 notitle, 'pressure_PI300kPa-kernel3d.csv' every ::1 using ($1*1e3):2 with lines lw 2 lc rgb '#7570b3' title 'W = 3d, dx = d', 'pressure_PI300kPa-kernel5d.csv' every ::1 using ($1*1e3):($2-$3):($2+$3) with filledcurves lc rgb '#66a61e' fs transparent solid 0.2 notitle, 'pressure_PI300kPa-kernel5d.csv' every ::1 using ($1*1e3):2 with lines lw 2 lc rgb '#66a61e' title 'W = 5d, dx = d'
unset label 1
unset multiplot
