# collapse.gp, written by scripts/cause_study: Y_t against tau = t sqrt(P_I / 100 kPa), the
# seed mean per P_I, for P_I/P0 = 1 and 3 (D0 kept) and for the paper's P0 = 1e5 Pa.
#   gnuplot collapse.gp            (collapse.png)
#   gnuplot -e "format='pdf'" collapse.gp
if (!exists("format")) format = "png"
set encoding utf8
if (format eq "pdf") {
  set terminal pdfcairo size 17cm,6.5cm enhanced font "DejaVu Sans,8"
} else {
  set terminal pngcairo size 1500,560 enhanced font "DejaVu Sans,12"
}
set output "collapse." . format
set datafile separator comma
set multiplot layout 1,3
set grid
set key top left Left reverse samplen 2
set xlabel "{/:Italic τ} = {/:Italic t} ({/:Italic P}_{I} / 100 kPa)^{1/2} (ms)"
set ylabel "{/:Italic Y}_{t} (mm)"
set autoscale xfix
set yrange [0:*]
heads = "'{/:Italic P}_{I} / {/:Italic P}_{0} = 1, {/:Italic D}_{0} kept' '{/:Italic P}_{I} / {/:Italic P}_{0} = 3, {/:Italic D}_{0} kept' '{/:Italic P}_{0} = 100 kPa (the paper)'"
do for [f=1:3] {
  set title word(heads, f)
  plot for [i=0:2] "collapse.csv" index (f - 1) * 3 + i using 3:5 \
       with linespoints lw 2 pt 7 ps 0.5 lc i + 1 title sprintf("{/:Italic P}_{I} = %d kPa", (i + 1) * 100)
}
unset multiplot
