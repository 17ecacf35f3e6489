# fig1bcd-t0-authors-code: shellbd plot scaling paper_t0-fits-authors-code.csv (data beside this script)
# rerun with: gnuplot <this file>; the figures go to *.part

reset
set terminal pngcairo size 1500,520 noenhanced font ',11'
set output 'fig1bcd-t0-authors-code.png.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set multiplot layout 1,3
set logscale xy
set xlabel 'R (a)'
set key top left
set title 'B: crossover lengths'
set ylabel 'l1, l2 (a)'
plot 'fig1bcd-t0-authors-code.dat' using 1:2:3 with yerrorbars pt 7 lc 1 title 'l1', 0.8610229607*x**(-0.1036567776) with lines lw 2 title 'R^(-0.104 +- 0.484)', 0.1374413709*x**(1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(1), drawn through ours', \
     'fig1bcd-t0-authors-code.dat' using 1:4:5 with yerrorbars pt 5 lc 2 title 'l2', 1.687194366*x**(0.04367788712) with lines lw 2 title 'R^(0.044 +- 0.550)', 0.3428657268*x**(1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(1), drawn through ours'
set key top right
set title 'C: k1/(sigma sqrt(kbond)) (Eq. 6)'
set ylabel 'k1/(sigma sqrt(kbond))'
plot 'fig1bcd-t0-authors-code.dat' using 1:6:7 with yerrorbars pt 7 lc 3 title 'fits', 0.6868578636*x**(-1.807918004) with lines lw 2 title 'R^(-1.808 +- 0.018)', 0.1863583763*x**(-1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(-1), drawn through ours'
set title 'D: k2/kbond (Eq. 7)'
set ylabel 'k2/kbond'
plot 'fig1bcd-t0-authors-code.dat' using 1:8:9 with yerrorbars pt 7 lc 4 title 'fits', 2.322047436*x**(-1.305331484) with lines lw 2 title 'R^(-1.305 +- 0.129)', 0.4227620189*x**(-0.25) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(-0.25), drawn through ours'
unset multiplot
set output

reset
set terminal svg size 1500,520 noenhanced font ',11'
set output 'fig1bcd-t0-authors-code.svg.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set multiplot layout 1,3
set logscale xy
set xlabel 'R (a)'
set key top left
set title 'B: crossover lengths'
set ylabel 'l1, l2 (a)'
plot 'fig1bcd-t0-authors-code.dat' using 1:2:3 with yerrorbars pt 7 lc 1 title 'l1', 0.8610229607*x**(-0.1036567776) with lines lw 2 title 'R^(-0.104 +- 0.484)', 0.1374413709*x**(1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(1), drawn through ours', \
     'fig1bcd-t0-authors-code.dat' using 1:4:5 with yerrorbars pt 5 lc 2 title 'l2', 1.687194366*x**(0.04367788712) with lines lw 2 title 'R^(0.044 +- 0.550)', 0.3428657268*x**(1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(1), drawn through ours'
set key top right
set title 'C: k1/(sigma sqrt(kbond)) (Eq. 6)'
set ylabel 'k1/(sigma sqrt(kbond))'
plot 'fig1bcd-t0-authors-code.dat' using 1:6:7 with yerrorbars pt 7 lc 3 title 'fits', 0.6868578636*x**(-1.807918004) with lines lw 2 title 'R^(-1.808 +- 0.018)', 0.1863583763*x**(-1) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(-1), drawn through ours'
set title 'D: k2/kbond (Eq. 7)'
set ylabel 'k2/kbond'
plot 'fig1bcd-t0-authors-code.dat' using 1:8:9 with yerrorbars pt 7 lc 4 title 'fits', 2.322047436*x**(-1.305331484) with lines lw 2 title 'R^(-1.305 +- 0.129)', 0.4227620189*x**(-0.25) with lines dt 2 lw 1.5 lc rgb 'black' title 'paper: R^(-0.25), drawn through ours'
unset multiplot
set output
