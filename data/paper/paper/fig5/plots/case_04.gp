# case_04.png: run `gnuplot case_04.gp` in this directory
set terminal pngcairo noenhanced font 'sans,10' size 900,800
set output 'case_04.png'
set style line 1 lc rgb '#000000' pt 7 ps 0.8
set style line 2 lc rgb '#d62728' lw 2
set style line 3 lc rgb '#1f77b4' lw 2 dt 2
set style line 4 lc rgb '#2ca02c' lw 1.5 dt 3
set style line 5 lc rgb '#9467bd' lw 1.5 dt 4
set style line 6 lc rgb '#ff7f0e' lw 1.5 dt 5
set style line 7 lc rgb '#7f7f7f' lw 1 dt 1
set grid lc rgb '#dddddd'
set key top left box opaque
set multiplot layout 2,1
set lmargin 12
set rmargin 3
set size 1,0.66
set origin 0,0.34
set xlabel 'depth h below the free surface (d)'
set ylabel 'sigma_zz (m g/d^2)'
set title 'mu_w = 1, d = 2, R/d = 5: breaks down (RMS deviation 40.8% [40.1, 41.7])'
set yrange [0:105.83361]
set xrange [0:125.78405]
set key top left
set arrow 1 from 4, graph 0 to 4, graph 1 nohead lc rgb '#aaaaaa' dt 2
set arrow 2 from 123.78405, graph 0 to 123.78405, graph 1 nohead lc rgb '#aaaaaa' dt 2
plot 'case_04_data.dat' u 1:2:3 w yerrorbars ls 1 t 'DEM mean +- standard error over 3 seeds', \
  'case_04_data.dat' u ($1+0.25):2:5 w yerrorbars pt -1 lc rgb '#999999' t 'fit weight (SE raised to a floor), shifted right', \
  'case_04_curves.dat' u 1:6 w l ls 7 t 'hydrostatic rho g h', \
  'case_04_curves.dat' u 1:2 w l ls 2 t 'Janssen fit', \
  'case_04_curves.dat' u 1:3 w l ls 3 t 'Vanel-Clement fit', \
  'case_04_curves.dat' u 1:4 w l ls 4 t 'jaky k (predicted)', \
  'case_04_curves.dat' u 1:5 w l ls 5 t 'rankine-active k (predicted)'
unset arrow 1
unset arrow 2
set yrange [*:*]
set size 1,0.34
set origin 0,0
set title ''
set xlabel 'depth h below the free surface (d)'
set ylabel '(DEM - fit) / fit weight'
set key outside top center horizontal
plot 'case_04_resid.dat' u 1:2 w lp ls 2 pt 7 ps 0.6 t 'Janssen', 'case_04_resid.dat' u 1:3 w lp ls 3 pt 5 ps 0.6 t 'Vanel-Clement', 0 w l ls 7 notitle
unset multiplot
