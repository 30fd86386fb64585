# mapp.png: run `gnuplot mapp.gp` in this directory
set terminal pngcairo noenhanced font 'sans,10' size 900,650
set output 'mapp.png'
set style line 1 lc rgb '#000000' pt 7 ps 0.8
set style line 2 lc rgb '#d62728' lw 2
set style line 3 lc rgb '#1f77b4' lw 2 dt 2
set style line 4 lc rgb '#2ca02c' lw 1.5 dt 3
set style line 5 lc rgb '#9467bd' lw 1.5 dt 4
set style line 6 lc rgb '#ff7f0e' lw 1.5 dt 5
set style line 7 lc rgb '#7f7f7f' lw 1 dt 1
set grid lc rgb '#dddddd'
set key top left box opaque
set title 'apparent mass against filling mass: column profile (dots +- SE over seeds), floor load (triangles), Janssen fit (lines)'
set xlabel 'filling mass M_fill (m, mass of a d = 1 bead)'
set ylabel 'apparent mass M_app (m)'
set key top left font ',8'
plot x w l ls 7 t 'hydrostatic M_app = M_fill', \
  'mapp_00.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 0.5 lc 1 t 'mu_w 0.2, d 2', 'mapp_00.dat' index 1 u 1:2 w l lw 1.5 lc 1 notitle, 'mapp_00.dat' index 2 u 1:2:3 w yerrorbars pt 9 ps 1.5 lc 1 notitle, \
  'mapp_01.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 0.5 lc 2 t 'mu_w 0.4, d 2', 'mapp_01.dat' index 1 u 1:2 w l lw 1.5 lc 2 notitle, 'mapp_01.dat' index 2 u 1:2:3 w yerrorbars pt 9 ps 1.5 lc 2 notitle, \
  'mapp_02.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 0.5 lc 3 t 'mu_w 0.6, d 2', 'mapp_02.dat' index 1 u 1:2 w l lw 1.5 lc 3 notitle, 'mapp_02.dat' index 2 u 1:2:3 w yerrorbars pt 9 ps 1.5 lc 3 notitle, \
  'mapp_03.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 0.5 lc 4 t 'mu_w 0.8, d 2', 'mapp_03.dat' index 1 u 1:2 w l lw 1.5 lc 4 notitle, 'mapp_03.dat' index 2 u 1:2:3 w yerrorbars pt 9 ps 1.5 lc 4 notitle, \
  'mapp_04.dat' index 0 u 1:2:3 w yerrorbars pt 7 ps 0.5 lc 5 t 'mu_w 1, d 2', 'mapp_04.dat' index 1 u 1:2 w l lw 1.5 lc 5 notitle, 'mapp_04.dat' index 2 u 1:2:3 w yerrorbars pt 9 ps 1.5 lc 5 notitle
