# fig4d-authors-code: shellbd plot buckling authors-code-filled.csv authors-code-empty.csv (data beside this script)
# rerun with: gnuplot <this file>; the figures go to *.part

reset
set terminal pngcairo size 2100,600 noenhanced font ',11'
set output 'fig4d-authors-code.png.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set multiplot layout 1,3
set xlabel 'tension F (f0)'
set title 'B: transverse strain'
set ylabel 'dL_perp / L'
set key bottom left
plot 'fig4d-authors-code.dat' index 0 using 1:2:3 with yerrorlines pt 7 lc 1 title 'authors-code-filled', \
     'fig4d-authors-code.dat' index 1 using 1:2:3 with yerrorlines pt 7 lc 2 title 'authors-code-empty'
set title 'D: normalised Fourier modes (Eq. 8), authors-code-filled'
set ylabel 'F_n = f_n(F) / (L_perp(F) f_n(0))  (1/a)'
set key outside right top
set yrange [-0.07430016231:1.752158251]
plot 'fig4d-authors-code-modes.dat' index 0 using 1:2:3 with yerrorlines pt 7 ps 0.6 lc rgb '#d62728' title 'n = 0', \
     'fig4d-authors-code-modes.dat' index 0 using 1:6:7 with yerrorlines pt 7 ps 0.6 lc rgb '#ff7f0e' title 'n = 2', \
     'fig4d-authors-code-modes.dat' index 0 using 1:8:9 with yerrorlines pt 7 ps 0.6 lc rgb '#e5c100' title 'n = 3', \
     'fig4d-authors-code-modes.dat' index 0 using 1:10:11 with yerrorlines pt 7 ps 0.6 lc rgb '#7fd34e' title 'n = 4', \
     'fig4d-authors-code-modes.dat' index 0 using 1:12:13 with yerrorlines pt 7 ps 0.6 lc rgb '#1a7f37' title 'n = 5', \
     'fig4d-authors-code-modes.dat' index 0 using 1:14:15 with yerrorlines pt 7 ps 0.6 lc rgb '#17becf' title 'n = 6', \
     'fig4d-authors-code-modes.dat' index 0 using 1:16:17 with yerrorlines pt 7 ps 0.6 lc rgb '#1f4fd6' title 'n = 7', \
     'fig4d-authors-code-modes.dat' index 0 using 1:18:19 with yerrorlines pt 7 ps 0.6 lc rgb '#8e44ad' title 'n = 8'
set title 'D: normalised Fourier modes (Eq. 8), authors-code-empty'
set ylabel 'F_n = f_n(F) / (L_perp(F) f_n(0))  (1/a)'
set key outside right top
set yrange [-0.07430016231:1.752158251]
plot 'fig4d-authors-code-modes.dat' index 1 using 1:2:3 with yerrorlines pt 7 ps 0.6 lc rgb '#d62728' title 'n = 0', \
     'fig4d-authors-code-modes.dat' index 1 using 1:6:7 with yerrorlines pt 7 ps 0.6 lc rgb '#ff7f0e' title 'n = 2', \
     'fig4d-authors-code-modes.dat' index 1 using 1:8:9 with yerrorlines pt 7 ps 0.6 lc rgb '#e5c100' title 'n = 3', \
     'fig4d-authors-code-modes.dat' index 1 using 1:10:11 with yerrorlines pt 7 ps 0.6 lc rgb '#7fd34e' title 'n = 4', \
     'fig4d-authors-code-modes.dat' index 1 using 1:12:13 with yerrorlines pt 7 ps 0.6 lc rgb '#1a7f37' title 'n = 5', \
     'fig4d-authors-code-modes.dat' index 1 using 1:14:15 with yerrorlines pt 7 ps 0.6 lc rgb '#17becf' title 'n = 6', \
     'fig4d-authors-code-modes.dat' index 1 using 1:16:17 with yerrorlines pt 7 ps 0.6 lc rgb '#1f4fd6' title 'n = 7', \
     'fig4d-authors-code-modes.dat' index 1 using 1:18:19 with yerrorlines pt 7 ps 0.6 lc rgb '#8e44ad' title 'n = 8'
unset multiplot
set output

reset
set terminal svg size 2100,600 noenhanced font ',11'
set output 'fig4d-authors-code.svg.part'
set encoding utf8
set grid lc rgb '#dddddd'
set key top left box opaque
set multiplot layout 1,3
set xlabel 'tension F (f0)'
set title 'B: transverse strain'
set ylabel 'dL_perp / L'
set key bottom left
plot 'fig4d-authors-code.dat' index 0 using 1:2:3 with yerrorlines pt 7 lc 1 title 'authors-code-filled', \
     'fig4d-authors-code.dat' index 1 using 1:2:3 with yerrorlines pt 7 lc 2 title 'authors-code-empty'
set title 'D: normalised Fourier modes (Eq. 8), authors-code-filled'
set ylabel 'F_n = f_n(F) / (L_perp(F) f_n(0))  (1/a)'
set key outside right top
set yrange [-0.07430016231:1.752158251]
plot 'fig4d-authors-code-modes.dat' index 0 using 1:2:3 with yerrorlines pt 7 ps 0.6 lc rgb '#d62728' title 'n = 0', \
     'fig4d-authors-code-modes.dat' index 0 using 1:6:7 with yerrorlines pt 7 ps 0.6 lc rgb '#ff7f0e' title 'n = 2', \
     'fig4d-authors-code-modes.dat' index 0 using 1:8:9 with yerrorlines pt 7 ps 0.6 lc rgb '#e5c100' title 'n = 3', \
     'fig4d-authors-code-modes.dat' index 0 using 1:10:11 with yerrorlines pt 7 ps 0.6 lc rgb '#7fd34e' title 'n = 4', \
     'fig4d-authors-code-modes.dat' index 0 using 1:12:13 with yerrorlines pt 7 ps 0.6 lc rgb '#1a7f37' title 'n = 5', \
     'fig4d-authors-code-modes.dat' index 0 using 1:14:15 with yerrorlines pt 7 ps 0.6 lc rgb '#17becf' title 'n = 6', \
     'fig4d-authors-code-modes.dat' index 0 using 1:16:17 with yerrorlines pt 7 ps 0.6 lc rgb '#1f4fd6' title 'n = 7', \
     'fig4d-authors-code-modes.dat' index 0 using 1:18:19 with yerrorlines pt 7 ps 0.6 lc rgb '#8e44ad' title 'n = 8'
set title 'D: normalised Fourier modes (Eq. 8), authors-code-empty'
set ylabel 'F_n = f_n(F) / (L_perp(F) f_n(0))  (1/a)'
set key outside right top
set yrange [-0.07430016231:1.752158251]
plot 'fig4d-authors-code-modes.dat' index 1 using 1:2:3 with yerrorlines pt 7 ps 0.6 lc rgb '#d62728' title 'n = 0', \
     'fig4d-authors-code-modes.dat' index 1 using 1:6:7 with yerrorlines pt 7 ps 0.6 lc rgb '#ff7f0e' title 'n = 2', \
     'fig4d-authors-code-modes.dat' index 1 using 1:8:9 with yerrorlines pt 7 ps 0.6 lc rgb '#e5c100' title 'n = 3', \
     'fig4d-authors-code-modes.dat' index 1 using 1:10:11 with yerrorlines pt 7 ps 0.6 lc rgb '#7fd34e' title 'n = 4', \
     'fig4d-authors-code-modes.dat' index 1 using 1:12:13 with yerrorlines pt 7 ps 0.6 lc rgb '#1a7f37' title 'n = 5', \
     'fig4d-authors-code-modes.dat' index 1 using 1:14:15 with yerrorlines pt 7 ps 0.6 lc rgb '#17becf' title 'n = 6', \
     'fig4d-authors-code-modes.dat' index 1 using 1:16:17 with yerrorlines pt 7 ps 0.6 lc rgb '#1f4fd6' title 'n = 7', \
     'fig4d-authors-code-modes.dat' index 1 using 1:18:19 with yerrorlines pt 7 ps 0.6 lc rgb '#8e44ad' title 'n = 8'
unset multiplot
set output
