set terminal pngcairo noenhanced size 1000,650
set output "midspan_acc_m_s_2_peak.png"
set grid
set key top left box opaque
set xlabel "motion.speed [km/h]"
set ylabel "midspan acc [m/s^2] peak"
set title "hslm_bridge_15m_forces_study.json: midspan acc [m/s^2] peak"
plot "midspan_acc_m_s_2_peak.dat" index 0 using 1:2 with linespoints pt 7 ps 0.6 title "midspan acc [m/s^2] peak", \
     3.5 with lines lw 2 dt 2 lc rgb "red" title "EN 1990 A2.4.4.2.1: 3.5 m/s^2 (ballasted)"
