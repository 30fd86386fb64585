# verdict_map.png: run `gnuplot verdict_map.gp` in this directory
set terminal pngcairo noenhanced font 'sans,10' size 900,500
set output 'verdict_map.png'
set style line 1 lc rgb '#000000' pt 7 ps 0.8
set style line 2 lc rgb '#d62728' lw 2
set style line 3 lc rgb '#1f77b4' lw 2 dt 2
set style line 4 lc rgb '#2ca02c' lw 1.5 dt 3
set style line 5 lc rgb '#9467bd' lw 1.5 dt 4
set style line 6 lc rgb '#ff7f0e' lw 1.5 dt 5
set style line 7 lc rgb '#7f7f7f' lw 1 dt 1
set grid lc rgb '#dddddd'
set key top left box opaque
set title 'verdict per mu_w: RMS relative deviation of the Janssen fit, bars = interval over seeds'
set xlabel 'wall friction mu_w'
set ylabel 'RMS relative deviation (%)'
set offsets 0.08, 0.08, 0, 0
set yrange [0:*]
set key outside right
plot 5 w l lc rgb '#000000' dt 2 t 'tolerance 5%', \
  'verdicts.dat' u 1:($6==0?$3:NaN):4:5 w yerrorbars pt 7 ps 2 lw 2 lc rgb '#2ca02c' t 'Janssen holds', \
  'verdicts.dat' u 1:($6==1?$3:NaN):4:5 w yerrorbars pt 7 ps 2 lw 2 lc rgb '#1f77b4' t 'hydrostatic zone', \
  'verdicts.dat' u 1:($6==2?$3:NaN):4:5 w yerrorbars pt 7 ps 2 lw 2 lc rgb '#d62728' t 'breaks down', \
  'verdicts.dat' u 1:($6==3?$3:NaN):4:5 w yerrorbars pt 7 ps 2 lw 2 lc rgb '#7f7f7f' t 'undecided'
