set terminal pngcairo size 1400,840 font 'DejaVu Sans,11'
set output 'convergence.png'
set datafile separator ','
set multiplot layout 2,2
set xlabel 't (ms)'
set ylabel 'Y_t (mm)'
set key left top
set label 1 '100 kPa' at graph 0.85, 0.1
plot 'tip_PI100kPa-dxW.csv' every ::1 using ($1*1e3):(($2-$3)*1e3):(($2+$3)*1e3) with filledcurves lc rgb '#1b9e77' fs transparent solid 0.2 notitle, 'tip_PI100kPa-dxW.csv' every ::1 using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#1b9e77' title 'dx = W', 'tip_PI100kPa-dxW2.csv' every ::1 using ($1*1e3):(($2-$3)*1e3):(($2+$3)*1e3) with filledcurves lc rgb '#d95f02' fs transparent solid 0.2 notitle, 'tip_PI100kPa-dxW2.csv' every ::1 using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#d95f02' title 'dx = W/2'
set label 1 '100 kPa' at graph 0.05, 0.1
set xlabel 'y, distance from the inlet (mm)'
set ylabel '(P - P_0) / P_I, averaged across the cell'
set key right top
plot 'pressure_PI100kPa-dxW.csv' every ::1 using ($1*1e3):($2-$3):($2+$3) with filledcurves lc rgb '#1b9e77' fs transparent solid 0.2 notitle, 'pressure_PI100kPa-dxW.csv' every ::1 using ($1*1e3):2 with lines lw 2 lc rgb '#1b9e77' title 'dx = W', 'pressure_PI100kPa-dxW2.csv' every ::1 using ($1*1e3):($2-$3):($2+$3) with filledcurves lc rgb '#d95f02' fs transparent solid 0.2 notitle, 'pressure_PI100kPa-dxW2.csv' every ::1 using ($1*1e3):2 with lines lw 2 lc rgb '#d95f02' title 'dx = W/2'
unset label 1
set xlabel 't (ms)'
set ylabel 'Y_t (mm)'
set key left top
set label 1 '300 kPa' at graph 0.85, 0.1
plot 'tip_PI300kPa-dxW.csv' every ::1 using ($1*1e3):(($2-$3)*1e3):(($2+$3)*1e3) with filledcurves lc rgb '#1b9e77' fs transparent solid 0.2 notitle, 'tip_PI300kPa-dxW.csv' every ::1 using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#1b9e77' title 'dx = W', 'tip_PI300kPa-dxW2.csv' every ::1 using ($1*1e3):(($2-$3)*1e3):(($2+$3)*1e3) with filledcurves lc rgb '#d95f02' fs transparent solid 0.2 notitle, 'tip_PI300kPa-dxW2.csv' every ::1 using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#d95f02' title 'dx = W/2'
set label 1 '300 kPa' at graph 0.05, 0.1
set xlabel 'y, distance from the inlet (mm)'
set ylabel '(P - P_0) / P_I, averaged across the cell'
set key right top
plot 'pressure_PI300kPa-dxW.csv' every ::1 using ($1*1e3):($2-$3):($2+$3) with filledcurves lc rgb '#1b9e77' fs transparent solid 0.2 notitle, 'pressure_PI300kPa-dxW.csv' every ::1 using ($1*1e3):2 with lines lw 2 lc rgb '#1b9e77' title 'dx = W', 'pressure_PI300kPa-dxW2.csv' every ::1 using ($1*1e3):($2-$3):($2+$3) with filledcurves lc rgb '#d95f02' fs transparent solid 0.2 notitle, 'pressure_PI300kPa-dxW2.csv' every ::1 using ($1*1e3):2 with lines lw 2 lc rgb '#d95f02' title 'dx = W/2'
unset label 1
unset multiplot
