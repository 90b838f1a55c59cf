set terminal pngcairo size 1000,700 noenhanced font ',10'
set output 'fig5.png'
set datafile separator ','
set key autotitle columnhead
set multiplot layout 2,2 title 'Fig. 5: truss (reduced model) against the equivalent free-free beam (series), mu = 0.5'
set xlabel 'tau = v t / l'
set ylabel 'w / l'
set key bottom left
set title 'alpha = 0.2, total'
plot 'fig5_alpha0.2.csv' u 1:2 w l t 'truss left', 'fig5_alpha0.2.csv' u 1:3 w l dt 2 t 'beam left', 'fig5_alpha0.2.csv' u 1:4 w l t 'truss right', 'fig5_alpha0.2.csv' u 1:5 w l dt 2 t 'beam right'
set title 'alpha = 0.2, elastic part'
plot 'fig5_alpha0.2.csv' u 1:6 w l t 'truss left', 'fig5_alpha0.2.csv' u 1:7 w l dt 2 t 'beam left', 'fig5_alpha0.2.csv' u 1:8 w l t 'truss right', 'fig5_alpha0.2.csv' u 1:9 w l dt 2 t 'beam right'
set title 'alpha = 0.4, total'
plot 'fig5_alpha0.4.csv' u 1:2 w l t 'truss left', 'fig5_alpha0.4.csv' u 1:3 w l dt 2 t 'beam left', 'fig5_alpha0.4.csv' u 1:4 w l t 'truss right', 'fig5_alpha0.4.csv' u 1:5 w l dt 2 t 'beam right'
set title 'alpha = 0.4, elastic part'
plot 'fig5_alpha0.4.csv' u 1:6 w l t 'truss left', 'fig5_alpha0.4.csv' u 1:7 w l dt 2 t 'beam left', 'fig5_alpha0.4.csv' u 1:8 w l t 'truss right', 'fig5_alpha0.4.csv' u 1:9 w l dt 2 t 'beam right'
unset multiplot
