set terminal pngcairo noenhanced size 1000,650
set output "reaction_left_N_peak.png"
set grid
set key top left box opaque
set xlabel "motion.speed [km/h]"
set ylabel "reaction left [N] peak"
set title "hslm_bridge_15m_coaches_study.json: reaction left [N] peak"
plot "reaction_left_N_peak.dat" index 0 using 1:2 with linespoints pt 7 ps 0.6 title "reaction left [N] peak"
