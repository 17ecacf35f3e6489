# fig2c: shellbd plot curve kT-paper.csv (data beside this script)
# rerun with: gnuplot <this file>; the figures go to *.part

reset
set terminal pngcairo size 900,650 noenhanced font ',11'
set output 'fig2c.png.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set xlabel 'tension F (f0)'
set ylabel 'strain dL/L'
set title 'Tension-strain relations at kT = 0 ... 1 with Eq. 3 fits (Fig. 2C)'
plot 'fig2c.dat' index 0 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 1 title 'N=320 R=4 kbond=100 kT=0 paper up', \
     'fig2c-fit.dat' index 0 using 1:2 with lines lw 2 lc 1 notitle, \
     'fig2c.dat' index 1 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 2 title 'N=320 R=4 kbond=100 kT=0.001 paper up', \
     'fig2c-fit.dat' index 1 using 1:2 with lines lw 2 lc 2 notitle, \
     'fig2c.dat' index 2 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 3 title 'N=320 R=4 kbond=100 kT=0.01 paper up', \
     'fig2c-fit.dat' index 2 using 1:2 with lines lw 2 lc 3 notitle, \
     'fig2c.dat' index 3 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 4 title 'N=320 R=4 kbond=100 kT=0.1 paper up', \
     'fig2c-fit.dat' index 3 using 1:2 with lines lw 2 lc 4 notitle, \
     'fig2c.dat' index 4 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 5 title 'N=320 R=4 kbond=100 kT=1 paper up'
unset multiplot
set output

reset
set terminal svg size 900,650 noenhanced font ',11'
set output 'fig2c.svg.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set xlabel 'tension F (f0)'
set ylabel 'strain dL/L'
set title 'Tension-strain relations at kT = 0 ... 1 with Eq. 3 fits (Fig. 2C)'
plot 'fig2c.dat' index 0 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 1 title 'N=320 R=4 kbond=100 kT=0 paper up', \
     'fig2c-fit.dat' index 0 using 1:2 with lines lw 2 lc 1 notitle, \
     'fig2c.dat' index 1 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 2 title 'N=320 R=4 kbond=100 kT=0.001 paper up', \
     'fig2c-fit.dat' index 1 using 1:2 with lines lw 2 lc 2 notitle, \
     'fig2c.dat' index 2 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 3 title 'N=320 R=4 kbond=100 kT=0.01 paper up', \
     'fig2c-fit.dat' index 2 using 1:2 with lines lw 2 lc 3 notitle, \
     'fig2c.dat' index 3 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 4 title 'N=320 R=4 kbond=100 kT=0.1 paper up', \
     'fig2c-fit.dat' index 3 using 1:2 with lines lw 2 lc 4 notitle, \
     'fig2c.dat' index 4 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 5 title 'N=320 R=4 kbond=100 kT=1 paper up'
unset multiplot
set output
