# gnuplot script of scripts/figures.sh (gnuplot 5.4, pngcairo). Called as
#   gnuplot -e "tmp='DIR'; figdir='DIR'; gc=0.0175156" scripts/figures.gp
# after scripts/figures_prep.py wrote DIR/{sim,th,series}_*.dat and DIR/vars.gp.
load tmp.'/vars.gp'
set terminal pngcairo size 900,650 enhanced font ',12'
set grid
set key top left
col(i) = word("#1f77b4 #d62728 #2ca02c #9467bd #ff7f0e #8c564b", i+1)

# ---- fig2b-like: F_p(v)/F_p(0) - 1 against the crack-tip speed v at F_p
set output figdir.'/fig2b.png'
set logscale xy
set format x '10^{%T}'
set format y '10^{%T}'
set xlabel 'crack-tip speed v at F_p  [R_0/{/Symbol t}]'
set ylabel 'F_p(v)/F_p(0) - 1'
set title 'Cylinder R_0 = 1: symbols simulation, solid Persson-Brener (q_0 = 2{/Symbol p}/0.019), dashed {/Symbol s}_c w/F_p(0) - 1' font ',10'
set xrange [1e-4:1e5]
set yrange [1e-2:1e2]
plot for [i=0:nsim-1] tmp.sprintf('/th_%d.dat', i) u 1:2 w l lw 2 lc rgb col(i) notitle, \
     for [i=0:nsim-1] tmp.sprintf('/sim_%d.dat', i) u 3:7 w l dt 2 lw 1.5 lc rgb col(i) notitle, \
     for [i=0:nsim-1] tmp.sprintf('/sim_%d.dat', i) u 3:2 w p pt 7 ps 1.2 lc rgb col(i) \
         title sprintf('E_1/E_0 = %g', value(sprintf('E1_%d', i)))
unset title

# ---- fig3c: F(d) at several v_p, R0 = 1
set output figdir.'/fig3c.png'
unset logscale
set format x '%g'
set format y '%g'
set xrange [*:*]
set yrange [*:*]
set xlabel 'pulled distance d  [R_0]'
set ylabel 'tensile force F  [E_0^* R_0]'
set key top right
set title sprintf('R_0 = 1, E_1/E_0 = %g: F(d) at several v_p (d from the force-free relaxed state)', E1_ser) font ',10'
plot for [j=0:nser-1] tmp.sprintf('/series_%d.dat', j) u 1:2 w l lw 2 lc rgb col(j) \
     title sprintf('v_p = %g', value(sprintf('vp_%d', j)))
unset title

# ---- fig3d: W against v_p
set output figdir.'/fig3d.png'
set logscale x
set format x '10^{%T}'
set xrange [*:*]
set xlabel 'pull-off velocity v_p  [R_0/{/Symbol t}]'
set ylabel 'work of separation W  [E_0^* R_0^2]'
set key top left
plot for [i=0:nsim-1] tmp.sprintf('/sim_%d.dat', i) u 1:6 w lp pt 7 lw 1.5 lc rgb col(i) \
     title sprintf('E_1/E_0 = %g', value(sprintf('E1_%d', i)))

# ---- extra: d_max against v_p, with g_c/2
set output figdir.'/dmax.png'
set ylabel 'd_{max} (pulled distance at F_p)  [R_0]'
set logscale y
set format y '%g'
set key bottom left
plot for [i=0:nsim-1] tmp.sprintf('/sim_%d.dat', i) u 1:5 w lp pt 7 lw 1.5 lc rgb col(i) \
     title sprintf('E_1/E_0 = %g', value(sprintf('E1_%d', i))), \
     gc/2 w l dt 2 lc rgb 'black' title 'g_c/2'
