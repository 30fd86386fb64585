# k_mu.png: run `gnuplot k_mu.gp` in this directory
set terminal pngcairo noenhanced font 'sans,10' size 1500,560
set output 'k_mu.png'
set style line 1 lc rgb '#000000' pt 7 ps 0.8
set style line 2 lc rgb '#d62728' lw 2
set style line 3 lc rgb '#1f77b4' lw 2 dt 2
set style line 4 lc rgb '#2ca02c' lw 1.5 dt 3
set style line 5 lc rgb '#9467bd' lw 1.5 dt 4
set style line 6 lc rgb '#ff7f0e' lw 1.5 dt 5
set style line 7 lc rgb '#7f7f7f' lw 1 dt 1
set grid lc rgb '#dddddd'
set key top left box opaque
set multiplot layout 1,3
set xlabel 'wall friction mu_w'
set ylabel 'k'
set title 'k = R/(2 mu_w l) from the Janssen fit'
set key below font ',8'
set yrange [0:*]
set xrange [0:*]
set offsets 0.05, 0.05, graph 0.6, 0
plot 'summary.dat' index 0 u 1:3:4 w yerrorlines pt 7 lw 2 lc 1 t 'fit, d = 2', \
  'summary.dat' index 0 u 1:7 w lp ls 4 t 'Jaky', 'summary.dat' index 0 u 1:8 w lp ls 5 t 'Rankine active', 'summary.dat' index 0 u 1:9 w lp ls 6 t 'Walker (mu_w <= mu)', \
  'summary.dat' index 0 u 1:10 w p pt 4 ps 1.2 lc 1 t 'k meas = sigma_rr/sigma_zz at the wall, d = 2', \
  'summary.dat' index 0 u 1:17 w p pt 8 ps 1.2 lc 1 t 'f wall x k meas, d = 2'
set title 'screening length from the Janssen fit'
set ylabel 'l/R'
set logscale y
set yrange [*:*]
set offsets 0.05, 0.05, 0, 0
plot 'summary.dat' index 0 u 1:5:6 w yerrorlines pt 7 lw 2 lc 1 t 'fit, d = 2'
unset logscale y
set title 'wall friction: Janssen assumes full mobilisation'
set ylabel 'fraction'
set yrange [0:1.45]
plot 'summary.dat' index 0 u 1:14 w lp pt 7 lw 2 lc 1 t 'f = |tau_rz|/(mu_w sigma_rr), d = 2', \
  'summary.dat' index 0 u 1:15 w lp pt 6 dt 2 lc 1 t 'mean |F_t|/(mu_w |F_n|), d = 2', \
  'summary.dat' index 0 u 1:16 w lp pt 4 dt 3 lc 1 t 'wall Coulomb share, d = 2', 1 w l ls 7 notitle
unset multiplot
