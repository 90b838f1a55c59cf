# flextrack envelope plot: envelope.csv
set terminal pngcairo size 1000,1550 noenhanced
set output "plots/envelope.png.tmp"
set datafile separator ','
set grid
set key outside right
set multiplot layout 4,1 title "hslm_bridge_15m_forces_study.json: envelope along the deck over all cases"
set xlabel 's = position along the rail [m]'
set ylabel "displacement [m]"
plot "envelope.csv" every ::1 using 1:2 with linespoints pt 7 ps 0.4 lw 2 title "max", \
     "envelope.csv" every ::1 using 1:5 with linespoints pt 7 ps 0.4 lw 2 title "min"
set xlabel 's = position along the rail [m]'
set ylabel "acceleration [m/s^2]"
plot "envelope.csv" every ::1 using 1:8 with linespoints pt 7 ps 0.4 lw 2 title "max", \
     "envelope.csv" every ::1 using 1:11 with linespoints pt 7 ps 0.4 lw 2 title "min"
set xlabel 's = position along the rail [m]'
set ylabel "bending_moment [N m]"
plot "envelope.csv" every ::1 using 1:14 with linespoints pt 7 ps 0.4 lw 2 title "max", \
     "envelope.csv" every ::1 using 1:17 with linespoints pt 7 ps 0.4 lw 2 title "min"
set xlabel 's = position along the rail [m]'
set ylabel "shear_force [N]"
plot "envelope.csv" every ::1 using 1:20 with linespoints pt 7 ps 0.4 lw 2 title "max", \
     "envelope.csv" every ::1 using 1:23 with linespoints pt 7 ps 0.4 lw 2 title "min"
unset multiplot
set output
