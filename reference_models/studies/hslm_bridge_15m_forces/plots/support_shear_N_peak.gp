set terminal pngcairo noenhanced size 1000,650
set output "support_shear_N_peak.png"
set grid
set key top left box opaque
set xlabel "motion.speed [km/h]"
set ylabel "support shear [N] peak"
set title "hslm_bridge_15m_forces_study.json: support shear [N] peak"
plot "support_shear_N_peak.dat" index 0 using 1:2 with linespoints pt 7 ps 0.6 title "support shear [N] peak"
