set terminal pngcairo size 1000,700 noenhanced font ',10'
set output 'coach_train_history.png'
set datafile separator ','
set key autotitle columnhead
set xlabel 't [s]'
set ylabel 'midspan deck acceleration, modes to 54 Hz [m/s^2]'
set grid
plot 'coach_train_history.csv' u 1:2 w l t 'moving forces', '' u 1:3 w l t 'moving masses', '' u 1:4 w l t 'rigid coaches', '' u 1:5 w l lw 2 t 'sprung coaches'
