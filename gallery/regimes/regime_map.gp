# regime_map.gp, written by scripts/regime_map: gnuplot regime_map.gp (PNG),
# gnuplot -e "format='pdf'" regime_map.gp (PDF). Data: regime_map.dat, a row per run.
if (!exists("format")) format = "png"
set encoding utf8
if (format eq "pdf") { set terminal pdfcairo size 17cm,10cm enhanced font "DejaVu Sans,9" } \
else { set terminal pngcairo size 1200,700 enhanced font "DejaVu Sans,12" }
set output "regime_map." . format
set logscale xy
set format x "%g"
set format y "%g"
set grid
set key outside right top Left reverse
set xlabel "{/:Italic P}_{I} / {/:Italic P}_{0}"
set ylabel "drainage number {/:Italic D}_{0} / ({/:Italic c L})"
set offsets graph 0.1, graph 0.1, graph 0.1, graph 0.1
set title "filled: fingers; open: pushed off the inlet (no fingers); cross: nothing opened"
plot "regime_map.dat" using 1:($3==1 && $4==4 ? $2 : NaN) with points pt 7 ps 1.6 lc 1 title "fingers, {/Symbol g}{/Symbol l} = 4", \
     "" using 1:($3==0 && $4==4 ? $2 : NaN) with points pt 6 ps 1.6 lc 1 title "pushed, {/Symbol g}{/Symbol l} = 4", \
     "" using 1:($3==1 && $4==1 ? $2*1.05 : NaN) with points pt 9 ps 1.6 lc 2 title "fingers, {/Symbol g}{/Symbol l} = 1", \
     "" using 1:($3==0 && $4==1 ? $2*1.05 : NaN) with points pt 8 ps 1.6 lc 2 title "pushed, {/Symbol g}{/Symbol l} = 1", \
     "" using 1:($3==1 && $4==16 ? $2/1.05 : NaN) with points pt 5 ps 1.6 lc 7 title "fingers, {/Symbol g}{/Symbol l} = 16", \
     "" using 1:($3==0 && $4==16 ? $2/1.05 : NaN) with points pt 4 ps 1.6 lc 7 title "pushed, {/Symbol g}{/Symbol l} = 16", \
     "" using 1:($3==2 && $4==16 ? $2/1.05 : NaN) with points pt 2 ps 1.6 lc 7 title "nothing opened, {/Symbol g}{/Symbol l} = 16", \
     "" using 1:($3==2 && $4!=16 ? $2 : NaN) with points pt 2 ps 1.6 lc 8 title "nothing opened"
