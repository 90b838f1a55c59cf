# Moving forces against sprung coaches over the 15 m bridge: the two studies' report curves on one
# plot (run from this folder: gnuplot compare.gp). The data are the .dat files the sweeps wrote
# (flextrack sweep ... --report) into hslm_bridge_15m_forces/report and hslm_bridge_15m_coaches/report.
set terminal pngcairo noenhanced size 1000,650
set grid
set key top left box opaque
set xlabel "motion.speed [km/h]"
F = "../../hslm_bridge_15m_forces/report/"
C = "../report/"
set output "midspan_acc_m_s_2_peak.png"
set ylabel "midspan acc [m/s^2] peak"
set title "15 m bridge: deck acceleration at midspan, moving forces against sprung coaches"
plot F."midspan_acc_m_s_2_peak.dat" using 1:2 with linespoints pt 7 ps 0.6 title "moving forces (static axle loads)", \
     C."midspan_acc_m_s_2_peak.dat" using 1:2 with linespoints pt 5 ps 0.6 title "sprung coaches (rail_vehicle)", \
     3.5 with lines lw 2 dt 2 lc rgb "red" title "EN 1990 A2.4.4.2.1: 3.5 m/s^2 (ballasted)"
set output "midspan_m_peak.png"
set ylabel "midspan [m] peak"
set title "15 m bridge: midspan deflection, moving forces against sprung coaches"
plot F."midspan_m_peak.dat" using 1:2 with linespoints pt 7 ps 0.6 title "moving forces (static axle loads)", \
     C."midspan_m_peak.dat" using 1:2 with linespoints pt 5 ps 0.6 title "sprung coaches (rail_vehicle)"
