# profiles.png: run `gnuplot profiles.gp` in this directory
set terminal pngcairo noenhanced font 'sans,10' size 1260,680
set output 'profiles.png'
set style line 1 lc rgb '#000000' pt 7 ps 0.8
set style line 2 lc rgb '#d62728' lw 2
set style line 3 lc rgb '#1f77b4' lw 2 dt 2
set style line 4 lc rgb '#2ca02c' lw 1.5 dt 3
set style line 5 lc rgb '#9467bd' lw 1.5 dt 4
set style line 6 lc rgb '#ff7f0e' lw 1.5 dt 5
set style line 7 lc rgb '#7f7f7f' lw 1 dt 1
set grid lc rgb '#dddddd'
set key top left box opaque
set multiplot layout 2,3
set xlabel 'depth h (d)'
set ylabel 'sigma_zz (m g/d^2)'
set key top left font ',8'
set title 'mu_w = 0.2, d = 2, R/d = 5: breaks down (RMS deviation 12.6% [9.9, 16.1])'
set yrange [0:127.55526]
set xrange [0:125.70539]
set key top left
set arrow 1 from 4, graph 0 to 4, graph 1 nohead lc rgb '#aaaaaa' dt 2
set arrow 2 from 123.70539, graph 0 to 123.70539, graph 1 nohead lc rgb '#aaaaaa' dt 2
plot 'case_00_data.dat' u 1:2:3 w yerrorbars ls 1 t 'DEM mean +- standard error over 3 seeds', \
  'case_00_data.dat' u ($1+0.25):2:5 w yerrorbars pt -1 lc rgb '#999999' t 'fit weight (SE raised to a floor), shifted right', \
  'case_00_curves.dat' u 1:7 w l ls 7 t 'hydrostatic rho g h', \
  'case_00_curves.dat' u 1:2 w l ls 2 t 'Janssen fit', \
  'case_00_curves.dat' u 1:3 w l ls 3 t 'Vanel-Clement fit', \
  'case_00_curves.dat' u 1:4 w l ls 4 t 'jaky k (predicted)', \
  'case_00_curves.dat' u 1:5 w l ls 5 t 'rankine-active k (predicted)', \
  'case_00_curves.dat' u 1:6 w l ls 6 t 'walker k (predicted)'
unset arrow 1
unset arrow 2
set yrange [*:*]
set title 'mu_w = 0.4, d = 2, R/d = 5: breaks down (RMS deviation 14.3% [12.2, 17.4])'
set yrange [0:124.84134]
set xrange [0:125.70539]
unset key
set arrow 1 from 4, graph 0 to 4, graph 1 nohead lc rgb '#aaaaaa' dt 2
set arrow 2 from 123.70539, graph 0 to 123.70539, graph 1 nohead lc rgb '#aaaaaa' dt 2
plot 'case_01_data.dat' u 1:2:3 w yerrorbars ls 1 t 'DEM mean +- standard error over 3 seeds', \
  'case_01_data.dat' u ($1+0.25):2:5 w yerrorbars pt -1 lc rgb '#999999' t 'fit weight (SE raised to a floor), shifted right', \
  'case_01_curves.dat' u 1:7 w l ls 7 t 'hydrostatic rho g h', \
  'case_01_curves.dat' u 1:2 w l ls 2 t 'Janssen fit', \
  'case_01_curves.dat' u 1:3 w l ls 3 t 'Vanel-Clement fit', \
  'case_01_curves.dat' u 1:4 w l ls 4 t 'jaky k (predicted)', \
  'case_01_curves.dat' u 1:5 w l ls 5 t 'rankine-active k (predicted)', \
  'case_01_curves.dat' u 1:6 w l ls 6 t 'walker k (predicted)'
unset arrow 1
unset arrow 2
set yrange [*:*]
set title 'mu_w = 0.6, d = 2, R/d = 5: breaks down (RMS deviation 14.3% [12.2, 17.4])'
set yrange [0:124.81849]
set xrange [0:125.70539]
unset key
set arrow 1 from 4, graph 0 to 4, graph 1 nohead lc rgb '#aaaaaa' dt 2
set arrow 2 from 123.70539, graph 0 to 123.70539, graph 1 nohead lc rgb '#aaaaaa' dt 2
plot 'case_02_data.dat' u 1:2:3 w yerrorbars ls 1 t 'DEM mean +- standard error over 3 seeds', \
  'case_02_data.dat' u ($1+0.25):2:5 w yerrorbars pt -1 lc rgb '#999999' t 'fit weight (SE raised to a floor), shifted right', \
  'case_02_curves.dat' u 1:6 w l ls 7 t 'hydrostatic rho g h', \
  'case_02_curves.dat' u 1:2 w l ls 2 t 'Janssen fit', \
  'case_02_curves.dat' u 1:3 w l ls 3 t 'Vanel-Clement fit', \
  'case_02_curves.dat' u 1:4 w l ls 4 t 'jaky k (predicted)', \
  'case_02_curves.dat' u 1:5 w l ls 5 t 'rankine-active k (predicted)'
unset arrow 1
unset arrow 2
set yrange [*:*]
set title 'mu_w = 0.8, d = 2, R/d = 5: breaks down (RMS deviation 14.3% [12.2, 17.4])'
set yrange [0:124.81849]
set xrange [0:125.70539]
unset key
set arrow 1 from 4, graph 0 to 4, graph 1 nohead lc rgb '#aaaaaa' dt 2
set arrow 2 from 123.70539, graph 0 to 123.70539, graph 1 nohead lc rgb '#aaaaaa' dt 2
plot 'case_03_data.dat' u 1:2:3 w yerrorbars ls 1 t 'DEM mean +- standard error over 3 seeds', \
  'case_03_data.dat' u ($1+0.25):2:5 w yerrorbars pt -1 lc rgb '#999999' t 'fit weight (SE raised to a floor), shifted right', \
  'case_03_curves.dat' u 1:6 w l ls 7 t 'hydrostatic rho g h', \
  'case_03_curves.dat' u 1:2 w l ls 2 t 'Janssen fit', \
  'case_03_curves.dat' u 1:3 w l ls 3 t 'Vanel-Clement fit', \
  'case_03_curves.dat' u 1:4 w l ls 4 t 'jaky k (predicted)', \
  'case_03_curves.dat' u 1:5 w l ls 5 t 'rankine-active k (predicted)'
unset arrow 1
unset arrow 2
set yrange [*:*]
set title 'mu_w = 1, d = 2, R/d = 5: breaks down (RMS deviation 14.3% [12.2, 17.4])'
set yrange [0:124.8185]
set xrange [0:125.70539]
unset key
set arrow 1 from 4, graph 0 to 4, graph 1 nohead lc rgb '#aaaaaa' dt 2
set arrow 2 from 123.70539, graph 0 to 123.70539, graph 1 nohead lc rgb '#aaaaaa' dt 2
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
unset multiplot
