set terminal pngcairo size 1000,700 noenhanced font ',10'
set output 'fig3.png'
set datafile separator ','
set key autotitle columnhead
set multiplot layout 2,2 title 'Fig. 3: midspan deflection w/l, pinned-pinned beam, self-weight and vehicle'
set xlabel 'tau = v t / l'
set ylabel 'w(l/2) / l'
set key bottom left
set title '(a) mu = 0.2, gamma = 0: two speeds'
plot 'fig3_alpha0.25_mu0.2_gamma0.csv' u 1:2 w l t 'alpha=0.25 mu=0.2 gamma=0', 'fig3_alpha0.5_mu0.2_gamma0.csv' u 1:2 w l t 'alpha=0.5 mu=0.2 gamma=0'
set title '(b) alpha = 0.5, gamma = 0: mass ratio'
plot 'fig3_alpha0.5_mu0_gamma0.csv' u 1:2 w l t 'alpha=0.5 mu=0 gamma=0', 'fig3_alpha0.5_mu0.2_gamma0.csv' u 1:2 w l t 'alpha=0.5 mu=0.2 gamma=0', 'fig3_alpha0.5_mu0.5_gamma0.csv' u 1:2 w l t 'alpha=0.5 mu=0.5 gamma=0'
set title '(c) alpha = 0.25, mu = 0.5: wheel spacing'
plot 'fig3_alpha0.25_mu0.5_gamma0.csv' u 1:2 w l t 'alpha=0.25 mu=0.5 gamma=0', 'fig3_alpha0.25_mu0.5_gamma0.1.csv' u 1:2 w l t 'alpha=0.25 mu=0.5 gamma=0.1', 'fig3_alpha0.25_mu0.5_gamma0.2.csv' u 1:2 w l t 'alpha=0.25 mu=0.5 gamma=0.2'
set title '(d) alpha = 0.5, mu = 0.5: wheel spacing'
plot 'fig3_alpha0.5_mu0.5_gamma0.csv' u 1:2 w l t 'alpha=0.5 mu=0.5 gamma=0', 'fig3_alpha0.5_mu0.5_gamma0.1.csv' u 1:2 w l t 'alpha=0.5 mu=0.5 gamma=0.1', 'fig3_alpha0.5_mu0.5_gamma0.2.csv' u 1:2 w l t 'alpha=0.5 mu=0.5 gamma=0.2'
unset multiplot
