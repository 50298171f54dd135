# gnuplot script of scripts/punch-sweep.sh (gnuplot 5.4, pngcairo):
#   gnuplot -e "tmp='DIR'; out='FILE.png'" scripts/punch.gp
# DIR/vars.gp and DIR/{line,circular}.dat (v_p, W/(2 dgamma A)) come from
# the sweep script. W(v_p) in units of 2 dgamma x face area, with both
# limits marked: the elastic pulls at E0 (v_p -> 0) and E1 (v_p -> inf) on
# the same grid (symbols at the ends) and the continuum periodic-cell value
# (dashed; the same for both ends).
load tmp.'/vars.gp'
set terminal pngcairo size 900,600 enhanced font ',12'
set output out
set grid
set logscale x
set format x '10^{%T}'
set xrange [2e-8:5e4]
set xlabel 'pull-off velocity v_p  [R_0/{/Symbol t}]'
set ylabel 'W / (2 {/Symbol D}{/Symbol g} A_{face})'
set key at graph 0.98, graph 0.80 right font ',10'
set title "Flat punches, E_1/E_0 = 10: work of separation; left/right end symbols: elastic pulls at E_0 (v_p -> 0) and E_1 (v_p -> {/Symbol \245})\n dashed: continuum adiabatic W (periodic cell), the same for both limits" font ',10'
xl = 1e-7; xr = 1e4  # where the elastic ends are drawn
set label 1 "elastic E_0\n(v_p -> 0)" at first xl, graph 0.93 center font ',9'
set label 2 "elastic E_1\n(v_p -> {/Symbol \245})" at first xr, graph 0.93 center font ',9'
set arrow 1 from first 3e-7, graph 0 to first 3e-7, graph 1 nohead dt 2 lw 1.5 lc rgb 'gray50'
set arrow 2 from first 3e3, graph 0 to first 3e3, graph 1 nohead dt 2 lw 1.5 lc rgb 'gray50'
set yrange [0:*]
plot \
  (have_line ? tmp.'/line.dat' : '+') u 1:(have_line ? $2 : 1/0) w lp pt 7 ps 1.2 lw 2 lc rgb '#1f77b4' title 'line punch (1-D, N = 16384)', \
  (have_line ? th_line : 1/0) w l dt 2 lw 1.5 lc rgb '#1f77b4' notitle, \
  '+' u (xl):(have_line && e0_line > 0 ? e0_line : 1/0) w p pt 4 ps 2 lw 2 lc rgb '#1f77b4' title 'line: elastic E_0 / E_1', \
  '+' u (xr):(have_line && e1_line > 0 ? e1_line : 1/0) w p pt 4 ps 2 lw 2 lc rgb '#1f77b4' notitle, \
  (have_circular ? tmp.'/circular.dat' : '+') u 1:(have_circular ? $2 : 1/0) w lp pt 5 ps 1.2 lw 2 lc rgb '#d62728' title 'circular punch (128^2, coarse)', \
  (have_circular ? th_circular : 1/0) w l dt 2 lw 1.5 lc rgb '#d62728' notitle, \
  '+' u (xl):(have_circular && e0_circular > 0 ? e0_circular : 1/0) w p pt 6 ps 2 lw 2 lc rgb '#d62728' title 'circular: elastic E_0 / E_1', \
  '+' u (xr):(have_circular && e1_circular > 0 ? e1_circular : 1/0) w p pt 6 ps 2 lw 2 lc rgb '#d62728' notitle, \
  1 w l dt 3 lc rgb 'gray40' title 'W = 2 {/Symbol D}{/Symbol g} A (isolated circular punch)'
