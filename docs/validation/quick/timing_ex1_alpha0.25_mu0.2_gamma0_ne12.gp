set terminal pngcairo size 1000,700 noenhanced font ',10'
set output 'timing_ex1_alpha0.25_mu0.2_gamma0_ne12.png'
set datafile separator ','
set key autotitle columnhead
set logscale xy
set xlabel 'median CPU time [s]'
set ylabel 'max deflection error / peak (vs Simbody acc 1e-08)'
set title 'error against run time: ex1_alpha0.25_mu0.2_gamma0_ne12'
set key top right
f='timing_ex1_alpha0.25_mu0.2_gamma0_ne12.csv'
plot f u ($1==0?$2:1/0):3 t 'reduced (m1, gen-alpha steps)' w p pt 7, f u ($1==3?$2:1/0):3 t 'reduced (m1, rk8pd tolerance)' w p pt 13 ps 1.5, f u ($1==4?$2:1/0):3 t 'reduced (all modes, Gauss collocation steps)' w p pt 11 ps 1.5, f u ($1==1?$2:1/0):3 t 'Simbody full order (accuracy)' w p pt 5 ps 1.5, f u ($1==2?$2:1/0):3 t 'series (N modes)' w p pt 9 ps 1.5
