set terminal pngcairo noenhanced size 1000,650
set output "midspan_moment_DAF_max_Q_Q_self_max_s_Q_vehicle_static_s.png"
set grid
set key top left box opaque
set xlabel "motion.speed [km/h]"
set ylabel "midspan moment: DAF max|Q - Q_self| / max_s|Q_vehicle,static(s)|"
set title "hslm_bridge_15m_coaches_study.json: midspan moment: DAF max|Q - Q_self| / max_s|Q_vehicle,static(s)|"
plot "midspan_moment_DAF_max_Q_Q_self_max_s_Q_vehicle_static_s.dat" index 0 using 1:2 with linespoints pt 7 ps 0.6 title "midspan moment: DAF max|Q - Q_self| / max_s|Q_vehicle,static(s)|"
