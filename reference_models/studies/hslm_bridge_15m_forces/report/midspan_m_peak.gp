set terminal pngcairo noenhanced size 1000,650
set output "midspan_m_peak.png"
set grid
set key top left box opaque
set xlabel "motion.speed [km/h]"
set ylabel "midspan [m] peak"
set title "hslm_bridge_15m_forces_study.json: midspan [m] peak"
plot "midspan_m_peak.dat" index 0 using 1:2 with linespoints pt 7 ps 0.6 title "midspan [m] peak"
