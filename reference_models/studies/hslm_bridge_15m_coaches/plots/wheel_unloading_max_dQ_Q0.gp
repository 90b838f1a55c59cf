set terminal pngcairo noenhanced size 1000,650
set output "wheel_unloading_max_dQ_Q0.png"
set grid
set key top left box opaque
set xlabel "motion.speed [km/h]"
set ylabel "wheel unloading: max dQ/Q0"
set title "hslm_bridge_15m_coaches_study.json: wheel unloading: max dQ/Q0"
plot "wheel_unloading_max_dQ_Q0.dat" index 0 using 1:2 with linespoints pt 7 ps 0.6 title "wheel unloading: max dQ/Q0"
