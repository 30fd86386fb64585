# fig4.png: run `gnuplot fig4.gp` in this directory
set terminal pngcairo noenhanced font 'sans,10' size 900,640
set output 'fig4.png'
set grid lc rgb '#dddddd'
set multiplot layout 1,2
set title 'sigma_zz(z) of one column (mu_w = 0.5, d = 2)'
set xlabel 'sigma_zz (m g/d^2)'
set ylabel 'height z (d)'
set palette defined (0 '#1f77b4', 0.5 '#d62728', 1 '#2ca02c')
unset colorbox
set key bottom left font ',8'
plot 'profiles.dat' u 2:1 w l lw 1.5 lc palette frac 0 t 't = 0 (before)', \
  'profiles.dat' u 4:1 w l lw 1.5 lc palette frac 0.142857 t 't = 1 (moving)', \
  'profiles.dat' u 6:1 w l lw 1.5 lc palette frac 0.285714 t 't = 2 (moving)', \
  'profiles.dat' u 8:1 w l lw 1.5 lc palette frac 0.428571 t 't = 3 (moving)', \
  'profiles.dat' u 10:1 w l lw 1.5 lc palette frac 0.571429 t 't = 4 (moving)', \
  'profiles.dat' u 12:1 w l lw 1.5 lc palette frac 0.714286 t 't = 5 (moving)', \
  'profiles.dat' u 23:1 w l lw 1.5 lc palette frac 0.857143 t 't = 10.5 (after)', \
  'profiles.dat' u 32:1 w l lw 1.5 lc palette frac 1 t 't = 15 (after)'
set title 'apparent mass and Coulomb shares against time'
set xlabel 't from the end of settling (tau)'
set ylabel 'M_app / M_fill'
set y2label 'share of contacts at the Coulomb limit'
set y2tics
set ytics nomirror
set key top right
set object 1 rect from 0, graph 0 to 5, graph 1 fc rgb '#eeeeee' behind
plot 'series.dat' u 1:3:4 w yerrorlines lc rgb '#000000' pt 7 t 'M_app/M_fill (all seeds)', 'series.dat' u 1:5 axes x1y2 w lp lc rgb '#d62728' pt 5 t 'wall contacts (seed 1)', 'series.dat' u 1:6 axes x1y2 w lp lc rgb '#1f77b4' pt 9 t 'pair contacts (seed 1)'
unset multiplot
