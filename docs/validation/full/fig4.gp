set terminal pngcairo size 1000,700 noenhanced font ',10'
set output 'fig4.png'
set datafile separator ','
set key autotitle columnhead
set multiplot layout 2,2 title 'Fig. 4: free-free truss tips, TOTAL lateral displacement w/l (rigid-body motion included)'
set xlabel 'tau = v t / l'
set ylabel 'w / l'
set key bottom left
set title '(a) right tip, alpha = 0.2'
plot 'fig4_alpha0.2_mu0.csv' u 1:3 w l t 'mu=0 (1e-10)', 'fig4_alpha0.2_mu0.1.csv' u 1:3 w l t 'mu=0.1', 'fig4_alpha0.2_mu0.5.csv' u 1:3 w l t 'mu=0.5', 'fig4_alpha0.2_mu1.csv' u 1:3 w l t 'mu=1'
set title '(b) left tip, alpha = 0.2'
plot 'fig4_alpha0.2_mu0.csv' u 1:2 w l t 'mu=0 (1e-10)', 'fig4_alpha0.2_mu0.1.csv' u 1:2 w l t 'mu=0.1', 'fig4_alpha0.2_mu0.5.csv' u 1:2 w l t 'mu=0.5', 'fig4_alpha0.2_mu1.csv' u 1:2 w l t 'mu=1'
set title '(c) left tip, alpha = 0.4'
plot 'fig4_alpha0.4_mu0.csv' u 1:2 w l t 'mu=0 (1e-10)', 'fig4_alpha0.4_mu0.1.csv' u 1:2 w l t 'mu=0.1', 'fig4_alpha0.4_mu0.5.csv' u 1:2 w l t 'mu=0.5', 'fig4_alpha0.4_mu1.csv' u 1:2 w l t 'mu=1'
set title '(d) right tip, alpha = 0.4'
plot 'fig4_alpha0.4_mu0.csv' u 1:3 w l t 'mu=0 (1e-10)', 'fig4_alpha0.4_mu0.1.csv' u 1:3 w l t 'mu=0.1', 'fig4_alpha0.4_mu0.5.csv' u 1:3 w l t 'mu=0.5', 'fig4_alpha0.4_mu1.csv' u 1:3 w l t 'mu=1'
unset multiplot
