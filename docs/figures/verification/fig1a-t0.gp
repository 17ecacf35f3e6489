# fig1a-t0: shellbd plot curve paper_t0-curve-paper.csv (data beside this script)
# rerun with: gnuplot <this file>; the figures go to *.part

reset
set terminal pngcairo size 900,650 noenhanced font ',11'
set output 'fig1a-t0.png.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set xlabel 'tension F (f0)'
set ylabel 'strain dL/L'
set title 'T = 0 tension-strain relations with Eq. 3 fits (Fig. 1A), paper preset'
plot 'fig1a-t0.dat' index 0 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 1 title 'N=250 R=3.53553 kbond=100 kT=0 paper', \
     'fig1a-t0-fit.dat' index 0 using 1:2 with lines lw 2 lc 1 notitle, \
     'fig1a-t0.dat' index 1 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 2 title 'N=500 R=5 kbond=100 kT=0 paper', \
     'fig1a-t0-fit.dat' index 1 using 1:2 with lines lw 2 lc 2 notitle, \
     'fig1a-t0.dat' index 2 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 3 title 'N=1000 R=7.07107 kbond=100 kT=0 paper', \
     'fig1a-t0-fit.dat' index 2 using 1:2 with lines lw 2 lc 3 notitle, \
     'fig1a-t0.dat' index 3 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 4 title 'N=2000 R=10 kbond=100 kT=0 paper'
unset multiplot
set output

reset
set terminal svg size 900,650 noenhanced font ',11'
set output 'fig1a-t0.svg.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set xlabel 'tension F (f0)'
set ylabel 'strain dL/L'
set title 'T = 0 tension-strain relations with Eq. 3 fits (Fig. 1A), paper preset'
plot 'fig1a-t0.dat' index 0 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 1 title 'N=250 R=3.53553 kbond=100 kT=0 paper', \
     'fig1a-t0-fit.dat' index 0 using 1:2 with lines lw 2 lc 1 notitle, \
     'fig1a-t0.dat' index 1 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 2 title 'N=500 R=5 kbond=100 kT=0 paper', \
     'fig1a-t0-fit.dat' index 1 using 1:2 with lines lw 2 lc 2 notitle, \
     'fig1a-t0.dat' index 2 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 3 title 'N=1000 R=7.07107 kbond=100 kT=0 paper', \
     'fig1a-t0-fit.dat' index 2 using 1:2 with lines lw 2 lc 3 notitle, \
     'fig1a-t0.dat' index 3 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 4 title 'N=2000 R=10 kbond=100 kT=0 paper'
unset multiplot
set output
