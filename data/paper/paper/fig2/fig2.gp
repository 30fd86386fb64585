# fig2.png: run `gnuplot fig2.gp` in this directory
set terminal pngcairo noenhanced font 'sans,10' size 900,640
set output 'fig2.png'
set grid lc rgb '#dddddd'
set title 'Fig. 2: apparent mass by batch filling (paper scale); dashed: Janssen fit'
set xlabel 'filling mass M_fill (mass of a d = 1 bead)'
set ylabel 'apparent mass M_app (mass of a d = 1 bead)'
set key top left box opaque
plot 'curves.dat' index 0 u 1:2:3 w yerrorlines lc 1 pt 7 t 'd = 3', 'curves.dat' index 1 u 1:2 w l lc 1 dt 2 notitle, \
  'curves.dat' index 2 u 1:2:3 w yerrorlines lc 2 pt 7 t 'd = 4', 'curves.dat' index 3 u 1:2 w l lc 2 dt 2 notitle, \
  x w l lc rgb '#888888' dt 3 t 'hydrostatic M_app = M_fill'
