# fig3.png: run `gnuplot fig3.gp` in this directory
set terminal pngcairo noenhanced font 'sans,10' size 900,640
set output 'fig3.png'
set grid lc rgb '#dddddd'
set title 'Fig. 3: apparent mass by batch filling (paper scale); dashed: Janssen fit'
set xlabel 'filling mass M_fill (mass of a d = 1 bead)'
set ylabel 'apparent mass M_app (mass of a d = 1 bead)'
set key top left box opaque
plot 'curves.dat' index 0 u 1:2:3 w yerrorlines lc 1 pt 7 t 'mu_w = 0.2', 'curves.dat' index 1 u 1:2 w l lc 1 dt 2 notitle, \
  'curves.dat' index 2 u 1:2:3 w yerrorlines lc 2 pt 7 t 'mu_w = 0.4', 'curves.dat' index 3 u 1:2 w l lc 2 dt 2 notitle, \
  'curves.dat' index 4 u 1:2:3 w yerrorlines lc 3 pt 7 t 'mu_w = 0.6', 'curves.dat' index 5 u 1:2 w l lc 3 dt 2 notitle, \
  'curves.dat' index 6 u 1:2:3 w yerrorlines lc 4 pt 7 t 'mu_w = 0.8', 'curves.dat' index 7 u 1:2 w l lc 4 dt 2 notitle, \
  'curves.dat' index 8 u 1:2:3 w yerrorlines lc 5 pt 7 t 'mu_w = 1', 'curves.dat' index 9 u 1:2 w l lc 5 dt 2 notitle, \
  x w l lc rgb '#888888' dt 3 t 'hydrostatic M_app = M_fill'
