# fig1bcd-t0: shellbd plot scaling paper_t0-fits-paper.csv (data beside this script)
# rerun with: gnuplot <this file>; the figures go to *.part

reset
set terminal pngcairo size 1500,520 noenhanced font ',11'
set output 'fig1bcd-t0.png.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set multiplot layout 1,3
set logscale xy
set xlabel 'R (a)'
set key top left
set title 'B: crossover lengths'
set ylabel 'l1, l2 (a)'
plot 'fig1bcd-t0.dat' using 1:2:3 with yerrorbars pt 7 lc 1 title 'l1', 2.048628704*x**(-0.5507629626) with lines lw 2 title 'R^(-0.551 +- 0.968)', 0.1573785298*x**(1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(1), drawn through ours', \
     'fig1bcd-t0.dat' using 1:4:5 with yerrorbars pt 5 lc 2 title 'l2', 3.855595943*x**(-0.4161503262) with lines lw 2 title 'R^(-0.416 +- 0.758)', 0.3784944653*x**(1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(1), drawn through ours'
set key top right
set title 'C: k1/(sigma sqrt(kbond)) (Eq. 6)'
set ylabel 'k1/(sigma sqrt(kbond))'
plot 'fig1bcd-t0.dat' using 1:6:7 with yerrorbars pt 7 lc 3 title 'fits', 0.5390172023*x**(-1.509404659) with lines lw 2 title 'R^(-1.509 +- 0.680)', 0.215196309*x**(-1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(-1), drawn through ours'
set title 'D: k2/kbond (Eq. 7)'
set ylabel 'k2/kbond'
plot 'fig1bcd-t0.dat' using 1:8:9 with yerrorbars pt 7 lc 4 title 'fits', 2.741589835*x**(-1.372594965) with lines lw 2 title 'R^(-1.373 +- 0.185)', 0.4474029377*x**(-0.25) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(-0.25), drawn through ours'
unset multiplot
set output

reset
set terminal svg size 1500,520 noenhanced font ',11'
set output 'fig1bcd-t0.svg.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set multiplot layout 1,3
set logscale xy
set xlabel 'R (a)'
set key top left
set title 'B: crossover lengths'
set ylabel 'l1, l2 (a)'
plot 'fig1bcd-t0.dat' using 1:2:3 with yerrorbars pt 7 lc 1 title 'l1', 2.048628704*x**(-0.5507629626) with lines lw 2 title 'R^(-0.551 +- 0.968)', 0.1573785298*x**(1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(1), drawn through ours', \
     'fig1bcd-t0.dat' using 1:4:5 with yerrorbars pt 5 lc 2 title 'l2', 3.855595943*x**(-0.4161503262) with lines lw 2 title 'R^(-0.416 +- 0.758)', 0.3784944653*x**(1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(1), drawn through ours'
set key top right
set title 'C: k1/(sigma sqrt(kbond)) (Eq. 6)'
set ylabel 'k1/(sigma sqrt(kbond))'
plot 'fig1bcd-t0.dat' using 1:6:7 with yerrorbars pt 7 lc 3 title 'fits', 0.5390172023*x**(-1.509404659) with lines lw 2 title 'R^(-1.509 +- 0.680)', 0.215196309*x**(-1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(-1), drawn through ours'
set title 'D: k2/kbond (Eq. 7)'
set ylabel 'k2/kbond'
plot 'fig1bcd-t0.dat' using 1:8:9 with yerrorbars pt 7 lc 4 title 'fits', 2.741589835*x**(-1.372594965) with lines lw 2 title 'R^(-1.373 +- 0.185)', 0.4474029377*x**(-0.25) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(-0.25), drawn through ours'
unset multiplot
set output
