set terminal pngcairo noenhanced size 1000,650
set output "comfort_max_car_body_vertical_acceleration_m_s_2.png"
set grid
set key top left box opaque
set xlabel "motion.speed [km/h]"
set ylabel "comfort: max car-body vertical acceleration [m/s^2]"
set title "hslm_bridge_15m_coaches_study.json: comfort: max car-body vertical acceleration [m/s^2]"
plot "comfort_max_car_body_vertical_acceleration_m_s_2.dat" index 0 using 1:2 with linespoints pt 7 ps 0.6 title "comfort: max car-body vertical acceleration [m/s^2]", \
     1 with lines lw 2 dt 2 lc rgb "red" title "EN 1990 A2.4.4.3: 1.0 m/s^2 (very good)"
