# fig2-t0-spectrum: shellbd plot spectrum paper_t0-spectrum.csv (data beside this script)
# rerun with: gnuplot <this file>; the figures go to *.part

reset
set terminal pngcairo size 1250,600 noenhanced font ',11'
set output 'fig2-t0-spectrum.png.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set logscale xy
set xlabel 'n'
set ylabel 'f_n (a)'
set key outside right
set title 'Zero-tension Fourier amplitudes f_n(0) (Eq. 9)'
plot 'fig2-t0-spectrum.dat' index 0 using 1:2 with linespoints pt 7 ps 0.6 lc 1 dt 2 title 'paper N=250 built', \
     'fig2-t0-spectrum.dat' index 1 using 1:2 with linespoints pt 7 ps 0.6 lc 1 dt 1 title 'paper N=250 steady state F=0', \
     'fig2-t0-spectrum.dat' index 2 using 1:2 with linespoints pt 7 ps 0.6 lc 2 dt 2 title 'paper N=500 built', \
     'fig2-t0-spectrum.dat' index 3 using 1:2 with linespoints pt 7 ps 0.6 lc 2 dt 1 title 'paper N=500 steady state F=0', \
     'fig2-t0-spectrum.dat' index 4 using 1:2 with linespoints pt 7 ps 0.6 lc 3 dt 2 title 'paper N=1000 built', \
     'fig2-t0-spectrum.dat' index 5 using 1:2 with linespoints pt 7 ps 0.6 lc 3 dt 1 title 'paper N=1000 steady state F=0', \
     'fig2-t0-spectrum.dat' index 6 using 1:2 with linespoints pt 7 ps 0.6 lc 4 dt 2 title 'paper N=2000 built', \
     'fig2-t0-spectrum.dat' index 7 using 1:2 with linespoints pt 7 ps 0.6 lc 4 dt 1 title 'paper N=2000 steady state F=0', \
     'fig2-t0-spectrum.dat' index 8 using 1:2 with linespoints pt 7 ps 0.6 lc 5 dt 2 title 'authors-code N=250 built', \
     'fig2-t0-spectrum.dat' index 9 using 1:2 with linespoints pt 7 ps 0.6 lc 5 dt 1 title 'authors-code N=250 steady state F=0', \
     'fig2-t0-spectrum.dat' index 10 using 1:2 with linespoints pt 7 ps 0.6 lc 6 dt 2 title 'authors-code N=500 built', \
     'fig2-t0-spectrum.dat' index 11 using 1:2 with linespoints pt 7 ps 0.6 lc 6 dt 1 title 'authors-code N=500 steady state F=0', \
     'fig2-t0-spectrum.dat' index 12 using 1:2 with linespoints pt 7 ps 0.6 lc 7 dt 2 title 'authors-code N=1000 built', \
     'fig2-t0-spectrum.dat' index 13 using 1:2 with linespoints pt 7 ps 0.6 lc 7 dt 1 title 'authors-code N=1000 steady state F=0', \
     0.04189337201/x with lines dt 3 lw 2 lc rgb 'black' title 'paper: n^-1, drawn through the last steady state (n = 2..8)'
unset multiplot
set output

reset
set terminal svg size 1250,600 noenhanced font ',11'
set output 'fig2-t0-spectrum.svg.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set logscale xy
set xlabel 'n'
set ylabel 'f_n (a)'
set key outside right
set title 'Zero-tension Fourier amplitudes f_n(0) (Eq. 9)'
plot 'fig2-t0-spectrum.dat' index 0 using 1:2 with linespoints pt 7 ps 0.6 lc 1 dt 2 title 'paper N=250 built', \
     'fig2-t0-spectrum.dat' index 1 using 1:2 with linespoints pt 7 ps 0.6 lc 1 dt 1 title 'paper N=250 steady state F=0', \
     'fig2-t0-spectrum.dat' index 2 using 1:2 with linespoints pt 7 ps 0.6 lc 2 dt 2 title 'paper N=500 built', \
     'fig2-t0-spectrum.dat' index 3 using 1:2 with linespoints pt 7 ps 0.6 lc 2 dt 1 title 'paper N=500 steady state F=0', \
     'fig2-t0-spectrum.dat' index 4 using 1:2 with linespoints pt 7 ps 0.6 lc 3 dt 2 title 'paper N=1000 built', \
     'fig2-t0-spectrum.dat' index 5 using 1:2 with linespoints pt 7 ps 0.6 lc 3 dt 1 title 'paper N=1000 steady state F=0', \
     'fig2-t0-spectrum.dat' index 6 using 1:2 with linespoints pt 7 ps 0.6 lc 4 dt 2 title 'paper N=2000 built', \
     'fig2-t0-spectrum.dat' index 7 using 1:2 with linespoints pt 7 ps 0.6 lc 4 dt 1 title 'paper N=2000 steady state F=0', \
     'fig2-t0-spectrum.dat' index 8 using 1:2 with linespoints pt 7 ps 0.6 lc 5 dt 2 title 'authors-code N=250 built', \
     'fig2-t0-spectrum.dat' index 9 using 1:2 with linespoints pt 7 ps 0.6 lc 5 dt 1 title 'authors-code N=250 steady state F=0', \
     'fig2-t0-spectrum.dat' index 10 using 1:2 with linespoints pt 7 ps 0.6 lc 6 dt 2 title 'authors-code N=500 built', \
     'fig2-t0-spectrum.dat' index 11 using 1:2 with linespoints pt 7 ps 0.6 lc 6 dt 1 title 'authors-code N=500 steady state F=0', \
     'fig2-t0-spectrum.dat' index 12 using 1:2 with linespoints pt 7 ps 0.6 lc 7 dt 2 title 'authors-code N=1000 built', \
     'fig2-t0-spectrum.dat' index 13 using 1:2 with linespoints pt 7 ps 0.6 lc 7 dt 1 title 'authors-code N=1000 steady state F=0', \
     0.04189337201/x with lines dt 3 lw 2 lc rgb 'black' title 'paper: n^-1, drawn through the last steady state (n = 2..8)'
unset multiplot
set output
