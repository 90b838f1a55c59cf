set terminal pngcairo noenhanced size 1000,650
set output "midspan_m_peak.png"
set grid
set key top left box opaque
set xlabel "nondimensional.alpha"
set ylabel "midspan [m] peak"
set title "daf_moving_mass.json: midspan [m] peak"
plot "midspan_m_peak.dat" index 0 using 1:2 with linespoints pt 7 ps 0.6 title "nondimensional = {\"mu\":0,\"load_mu\":0.1}", \
     "midspan_m_peak.dat" index 1 using 1:2 with linespoints pt 7 ps 0.6 title "nondimensional = {\"mu\":0.1,\"load_mu\":null}", \
     "midspan_m_peak.dat" index 2 using 1:2 with linespoints pt 7 ps 0.6 title "nondimensional = {\"mu\":0.25,\"load_mu\":null}", \
     "midspan_m_peak.dat" index 3 using 1:2 with linespoints pt 7 ps 0.6 title "nondimensional = {\"mu\":0.5,\"load_mu\":null}", \
     "midspan_m_peak.dat" index 4 using 1:2 with linespoints pt 7 ps 0.6 title "nondimensional = {\"mu\":1.0,\"load_mu\":null}"
