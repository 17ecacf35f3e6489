# fig4b-authors-code: shellbd plot curve authors-code-filled.csv authors-code-empty.csv (data beside this script)
# rerun with: gnuplot <this file>; the figures go to *.part

reset
set terminal pngcairo size 900,650 noenhanced font ',11'
set output 'fig4b-authors-code.png.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set xlabel 'tension F (f0)'
set ylabel 'strain dL/L'
set title 'Tension-strain relations with Eq. 3 fits'
plot 'fig4b-authors-code.dat' index 0 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 1 title 'authors-code-filled', \
     'fig4b-authors-code-fit.dat' index 0 using 1:2 with lines lw 2 lc 1 notitle, \
     'fig4b-authors-code.dat' index 1 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 2 title 'authors-code-empty', \
     'fig4b-authors-code-fit.dat' index 1 using 1:2 with lines lw 2 lc 2 notitle
unset multiplot
set output

reset
set terminal svg size 900,650 noenhanced font ',11'
set output 'fig4b-authors-code.svg.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set xlabel 'tension F (f0)'
set ylabel 'strain dL/L'
set title 'Tension-strain relations with Eq. 3 fits'
plot 'fig4b-authors-code.dat' index 0 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 1 title 'authors-code-filled', \
     'fig4b-authors-code-fit.dat' index 0 using 1:2 with lines lw 2 lc 1 notitle, \
     'fig4b-authors-code.dat' index 1 using 1:2:3 with yerrorbars pt 7 ps 0.8 lc 2 title 'authors-code-empty', \
     'fig4b-authors-code-fit.dat' index 1 using 1:2 with lines lw 2 lc 2 notitle
unset multiplot
set output
