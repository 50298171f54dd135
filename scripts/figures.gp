# gnuplot script of scripts/figures.sh (gnuplot 5.4, pngcairo). Called as
#   gnuplot -e "tmp='DIR'; figdir='DIR'; gc=0.0175156" scripts/figures.gp
# after scripts/figures_prep.py wrote DIR/*.dat and DIR/vars.gp (see there
# for the columns). Writes fig1c, fig2a, fig2b, fig3c, fig3d, figS3, dmax.
load tmp.'/vars.gp'
set terminal pngcairo size 900,650 enhanced font ',12'
set grid
col(i) = word("#1f77b4 #d62728 #2ca02c #9467bd #ff7f0e #8c564b #17becf", i+1)
sc = 'σ_c'

# ---------------------------------------------------------------- fig 2a / 2b
# main panel: F_p(v)/F_p(0) - 1 against the crack-tip speed v at F_p;
# inset: G/G0 = (F_p/F_p(0))^(3/2) (symbols) and Persson-Brener G/G0 (lines)
if (na > 0) {
  set output figdir.'/fig2a.png'
  set multiplot
  set origin 0,0; set size 1,1
  set logscale xy
  set format x '10^{%T}'; set format y '10^{%T}'
  set xrange [1e-4:1e5]; set yrange [1e-2:1e2]
  set xlabel 'crack-tip speed v at F_p  [R_0/{/Symbol t}]'
  set ylabel 'F_p(v)/F_p(0) - 1'
  set key top left
  set title sprintf("E_1/E_0 = 100: symbols simulation, black Persson-Brener (q_0 = 2{/Symbol p}/0.019),\ndashed {/Symbol s}_c w/F_p(0) - 1 (w at F_p)%s", \
      missing_a eq "" ? "" : sprintf("; missing: %s", missing_a)) font ',10'
  plot tmp.'/a_th.dat' u 1:2 w l lw 2 lc rgb 'black' title 'Persson-Brener', \
       for [i=0:na-1] tmp.sprintf('/a_sim_%d.dat', i) u 3:7 w l dt 2 lw 1.5 lc rgb col(i) notitle, \
       for [i=0:na-1] tmp.sprintf('/a_sim_%d.dat', i) u 3:2 w p pt 7 ps 1.2 lc rgb col(i) \
           title sprintf('R_0 = %g', value(sprintf('R0a_%d', i)))
  unset title
  set origin 0.56,0.115; set size 0.42,0.4
  set xrange [1e-4:1e4]; set yrange [0.8:200]
  set xlabel 'v' offset 0,0.6 font ',9'; set ylabel 'G/G_0' offset 2,0 font ',9'
  set tics font ',8'
  set object 1 rect from graph 0,0 to graph 1,1 behind fc rgb 'white' fs solid 1.0
  unset key
  plot tmp.'/a_th.dat' u 1:3 w l lw 1.5 lc rgb 'black', \
       100 w l dt 3 lc rgb 'gray30', \
       for [i=0:na-1] tmp.sprintf('/a_sim_%d.dat', i) u 3:8 w p pt 7 ps 0.7 lc rgb col(i)
  unset object 1
  set tics font ',12'
  unset multiplot
  set origin 0,0; set size 1,1
}

if (nb > 0) {
  set output figdir.'/fig2b.png'
  set multiplot
  set origin 0,0; set size 1,1
  set logscale xy
  set format x '10^{%T}'; set format y '10^{%T}'
  set xrange [1e-4:1e5]; set yrange [1e-2:1e2]
  set xlabel 'crack-tip speed v at F_p  [R_0/{/Symbol t}]' offset 0,0 font ',12'
  set ylabel 'F_p(v)/F_p(0) - 1' offset 0,0 font ',12'
  set key top left
  set title sprintf("R_0 = 1: symbols simulation, solid Persson-Brener (q_0 = 2{/Symbol p}/0.019),\ndashed {/Symbol s}_c w/F_p(0) - 1 (w at F_p)%s", \
      missing_b eq "" ? "" : sprintf("; missing: %s", missing_b)) font ',10'
  plot for [i=0:nb-1] tmp.sprintf('/b_th_%d.dat', i) u 1:2 w l lw 2 lc rgb col(i) notitle, \
       for [i=0:nb-1] tmp.sprintf('/b_sim_%d.dat', i) u 3:7 w l dt 2 lw 1.5 lc rgb col(i) notitle, \
       for [i=0:nb-1] tmp.sprintf('/b_sim_%d.dat', i) u 3:2 w p pt 7 ps 1.2 lc rgb col(i) \
           title sprintf('E_1/E_0 = %g', value(sprintf('E1b_%d', i)))
  unset title
  set origin 0.56,0.115; set size 0.42,0.4
  set xrange [1e-4:1e4]; set yrange [0.8:2000]
  set xlabel 'v' offset 0,0.6 font ',9'; set ylabel 'G/G_0' offset 2,0 font ',9'
  set tics font ',8'
  set object 1 rect from graph 0,0 to graph 1,1 behind fc rgb 'white' fs solid 1.0
  unset key
  plot for [i=0:nb-1] tmp.sprintf('/b_th_%d.dat', i) u 1:3 w l lw 1.5 lc rgb col(i), \
       for [i=0:nb-1] value(sprintf('E1b_%d', i)) w l dt 3 lc rgb col(i), \
       for [i=0:nb-1] tmp.sprintf('/b_sim_%d.dat', i) u 3:8 w p pt 7 ps 0.7 lc rgb col(i)
  unset object 1
  set tics font ',12'
  unset multiplot
  set origin 0,0; set size 1,1
}
set xlabel offset 0,0 font ',12'
set ylabel offset 0,0 font ',12'

# ---------------------------------------------------------------- fig 3c: F(d), R0 = 1
if (nser > 0) {
  set output figdir.'/fig3c.png'
  unset logscale
  set format x '%g'; set format y '%g'
  set xrange [*:*]; set yrange [*:*]
  set xlabel 'pulled distance d  [R_0]'
  set ylabel 'tensile force F  [E_0^* R_0]'
  set key top right
  set title sprintf('R_0 = 1, E_1/E_0 = %g: F(d) at several v_p (d from the force-free relaxed state)', E1_ser) font ',10'
  plot for [j=0:nser-1] tmp.sprintf('/series_%d.dat', j) u 1:2 w l lw 2 lc rgb col(j) \
       title sprintf('v_p = %g', value(sprintf('vp_%d', j)))
  unset title
}

# ---------------------------------------------------------------- fig 3d: W(v_p), R0 = 1
if (nb > 0) {
  set output figdir.'/fig3d.png'
  unset logscale
  set logscale x
  set format x '10^{%T}'; set format y '%g'
  set xrange [*:*]; set yrange [*:*]
  set xlabel 'pull-off velocity v_p  [R_0/{/Symbol t}]'
  set ylabel 'work of separation W  [E_0^* R_0^2]'
  set key top left
  set title 'R_0 = 1' font ',10'
  plot for [i=0:nb-1] tmp.sprintf('/b_sim_%d.dat', i) u 1:6 w lp pt 7 lw 1.5 lc rgb col(i) \
       title sprintf('E_1/E_0 = %g', value(sprintf('E1b_%d', i)))
  unset title

  # extra: d_max against v_p, with g_c/2
  set output figdir.'/dmax.png'
  set ylabel 'd_{max} (pulled distance at F_p)  [R_0]'
  set logscale y
  set key bottom left
  set title 'R_0 = 1' font ',10'
  plot for [i=0:nb-1] tmp.sprintf('/b_sim_%d.dat', i) u 1:5 w lp pt 7 lw 1.5 lc rgb col(i) \
       title sprintf('E_1/E_0 = %g', value(sprintf('E1b_%d', i))), \
       gc/2 w l dt 2 lc rgb 'black' title 'g_c/2'
  unset title
}

# ---------------------------------------------------------------- fig 1c: stress near the left crack tip
if (np1c > 0) {
  set terminal pngcairo size 900,(np1c*420+80) enhanced font ',12'
  set output figdir.'/fig1c.png'
  set multiplot layout np1c,1 title "E_1/E_0 = 100, snapshots at t_{max} (v = 0: t = 0, static, F = 0). Solid {/Symbol s}_{int} = V'(g), dashed {/Symbol s}_{el} = F^{-1}[q E_0^* u(q)/2];\nq_c(v)/q_0 of Persson-Brener (q_0 = 2{/Symbol p}/0.019); x_{lc}: left g = g_c/2 point; x up to the contact centre" font ',10'
  unset logscale
  set format x '%g'; set format y '%g'
  set xrange [-0.06:0.16]; set yrange [-0.05:1.1]
  set xlabel '(x - x_{lc}) q_c(v)/q_0  [R_0]'
  set ylabel 'stress / {/Symbol s}_c'
  set key top right font ',10'
  do for [p=0:np1c-1] {
    n = value(sprintf('c1n_%d', p))
    set label 1 sprintf('R_0 = %g', value(sprintf('c1R0_%d', p))) at graph 0.03,0.92 font ',13'
    plot for [k=0:n-1] tmp.sprintf('/c1_%d_%d.dat', p, k) u 1:2 w l lw 2 lc rgb col(k) \
           title (k == 0 ? 'v = 0 (t = 0)' : sprintf('v_p = %g: v = %g, q_c/q_0 = %g', value(sprintf('c1vp_%d_%d', p, k)), value(sprintf('c1v_%d_%d', p, k)), value(sprintf('c1q_%d_%d', p, k)))), \
         for [k=0:n-1] tmp.sprintf('/c1_%d_%d.dat', p, k) u 1:3 w l lw 1.5 dt 2 lc rgb col(k) notitle
  }
  unset label 1
  unset multiplot
  set terminal pngcairo size 900,650 enhanced font ',12'
}

# ---------------------------------------------------------------- fig S3: w(d), F(d), W(v_p)
if (ns3 > 0) {
  set output figdir.'/figS3.png'
  set terminal pngcairo size 900,1000 enhanced font ',12'
  set output figdir.'/figS3.png'
  set multiplot layout (ns3W > 0 ? 3 : 2),1 title sprintf("R_0 = %s, E_1/E_0 = 100%s", s3_R0, \
      s3_standin eq "" ? "" : sprintf(" (%s)", s3_standin)) font ',12'
  unset logscale
  set logscale x
  set format x '10^{%T}'; set format y '%g'
  set xrange [*:*]; set yrange [0:*]
  set xlabel 'moved distance d = v_p t  [R_0]'
  set ylabel '(a) contact width w  [R_0]'
  set key bottom left font ',10'
  plot for [k=0:ns3-1] tmp.sprintf('/s3_%d.dat', k) u 1:2 w l lw 2 lc rgb col(k) \
       title sprintf('v_p = %g', value(sprintf('s3vp_%d', k)))
  set ylabel '(b) tensile force F  [E_0^* R_0]'
  set key top left font ',10'
  plot for [k=0:ns3-1] tmp.sprintf('/s3_%d.dat', k) u 1:3 w l lw 2 lc rgb col(k) \
       title sprintf('v_p = %g', value(sprintf('s3vp_%d', k)))
  if (ns3W > 0) {
    set xlabel 'pull-off velocity v_p  [R_0/{/Symbol t}]'
    set ylabel '(c) work of separation W  [E_0^* R_0^2]'
    set yrange [*:*]
    unset key
    plot tmp.'/s3_W.dat' u 1:2 w lp pt 7 lw 1.5 lc rgb col(0)
  }
  unset multiplot
  set terminal pngcairo size 900,650 enhanced font ',12'
}
