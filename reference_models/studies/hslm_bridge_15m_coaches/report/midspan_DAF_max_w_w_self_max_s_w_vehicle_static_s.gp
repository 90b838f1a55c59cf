set terminal pngcairo noenhanced size 1000,650
set output "midspan_DAF_max_w_w_self_max_s_w_vehicle_static_s.png"
set grid
set key top left box opaque
set xlabel "motion.speed [km/h]"
set ylabel "midspan: DAF max|w - w_self| / max_s|w_vehicle,static(s)|"
set title "hslm_bridge_15m_coaches_study.json: midspan: DAF max|w - w_self| / max_s|w_vehicle,static(s)|"
plot "midspan_DAF_max_w_w_self_max_s_w_vehicle_static_s.dat" index 0 using 1:2 with linespoints pt 7 ps 0.6 title "midspan: DAF max|w - w_self| / max_s|w_vehicle,static(s)|"
