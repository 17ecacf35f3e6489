# fig1bcd: shellbd plot scaling fits-paper.csv (data beside this script)
# rerun with: gnuplot <this file>; the figures go to *.part

reset
set terminal pngcairo size 1500,520 noenhanced font ',11'
set output 'fig1bcd.png.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set multiplot layout 1,3
set logscale xy
set xlabel 'R (a)'
set key top left
set title 'B: crossover lengths'
set ylabel 'l1, l2 (a)'
plot 'fig1bcd.dat' using 1:2:3 with yerrorbars pt 7 lc 1 title 'l1', 0.1126043153*x**(1.691591988) with lines lw 2 title 'R^(1.692 +- 1.203)', 0.2092338869*x**(1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(1), drawn through ours', \
     'fig1bcd.dat' using 1:4:5 with yerrorbars pt 5 lc 2 title 'l2', 0.2441269566*x**(1.749820528) with lines lw 2 title 'R^(1.750 +- 0.856)', 0.5302055778*x**(1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(1), drawn through ours'
set key top right
set title 'C: k1/(sigma sqrt(kbond)) (Eq. 6)'
set ylabel 'k1/(sigma sqrt(kbond))'
plot 'fig1bcd.dat' using 1:6:7 with yerrorbars pt 7 lc 3 title 'fits', 0.1701753315*x**(-0.5786169083) with lines lw 2 title 'R^(-0.579 +- 1.097)', 0.20128854*x**(-1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(-1), drawn through ours'
set title 'D: k2/kbond (Eq. 7)'
set ylabel 'k2/kbond'
plot 'fig1bcd.dat' using 1:8:9 with yerrorbars pt 7 lc 4 title 'fits', 1.032672274*x**(-0.6079823283) with lines lw 2 title 'R^(-0.608 +- 0.293)', 0.7093667055*x**(-0.25) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(-0.25), drawn through ours'
unset multiplot
set output

reset
set terminal svg size 1500,520 noenhanced font ',11'
set output 'fig1bcd.svg.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set multiplot layout 1,3
set logscale xy
set xlabel 'R (a)'
set key top left
set title 'B: crossover lengths'
set ylabel 'l1, l2 (a)'
plot 'fig1bcd.dat' using 1:2:3 with yerrorbars pt 7 lc 1 title 'l1', 0.1126043153*x**(1.691591988) with lines lw 2 title 'R^(1.692 +- 1.203)', 0.2092338869*x**(1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(1), drawn through ours', \
     'fig1bcd.dat' using 1:4:5 with yerrorbars pt 5 lc 2 title 'l2', 0.2441269566*x**(1.749820528) with lines lw 2 title 'R^(1.750 +- 0.856)', 0.5302055778*x**(1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(1), drawn through ours'
set key top right
set title 'C: k1/(sigma sqrt(kbond)) (Eq. 6)'
set ylabel 'k1/(sigma sqrt(kbond))'
plot 'fig1bcd.dat' using 1:6:7 with yerrorbars pt 7 lc 3 title 'fits', 0.1701753315*x**(-0.5786169083) with lines lw 2 title 'R^(-0.579 +- 1.097)', 0.20128854*x**(-1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(-1), drawn through ours'
set title 'D: k2/kbond (Eq. 7)'
set ylabel 'k2/kbond'
plot 'fig1bcd.dat' using 1:8:9 with yerrorbars pt 7 lc 4 title 'fits', 1.032672274*x**(-0.6079823283) with lines lw 2 title 'R^(-0.608 +- 0.293)', 0.7093667055*x**(-0.25) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(-0.25), drawn through ours'
unset multiplot
set output
