// Dynamic amplification of the midspan deflection of a pinned-pinned beam under a force (and a
// mass) crossing at constant speed, from the validation series (no flextrack library code).
// DAF = max_t |w(L/2, t)| / (P L^3 / (48 EI)), max over the crossing and one fundamental period after.
// The one-mode column is the classical curve (max ~ 1.74 near alpha ~ 0.6, undamped); the
// converged column sums 60 terms. The moving-mass column (mu = 0.5, gravity, 16 modes) shows the
// inertia of the vehicle.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "series/series.hpp"

namespace fs = flextrack::validation::series;

int main() {
  fs::PinnedBeam b;
  b.length = 20.0;
  b.EI = 1.0e9;
  b.rho = 5000.0;
  b.zeta = 0.0;
  const double L = b.length, g = 9.81;
  const double P = 1.0e5;  // force magnitude, downward
  const double w_static = P * L * L * L / (48 * b.EI);
  const double T1 = 2 * std::numbers::pi / b.omega(1);
  std::printf("# pinned-pinned beam, L = %g m, EI = %g N m^2, rho = %g kg/m, zeta = %g; DAF of midspan deflection\n",
              L, b.EI, b.rho, b.zeta);
  std::printf("# alpha   DAF(1 mode)  DAF(60 terms)  DAF(mass mu=0.5, 16 modes)\n");
  for (int i = 1; i <= 10; ++i) {
    const double alpha = 0.1 * i;
    const double v = b.speedForAlpha(alpha);
    const double t_end = L / v + T1;
    const int n_t = 4001;
    Eigen::VectorXd t(n_t);
    for (int k = 0; k < n_t; ++k) t[k] = t_end * k / (n_t - 1);
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.5 * L);
    const double one = fs::movingForceDeflection(b, -P, v, x, t, 1).cwiseAbs().maxCoeff() / w_static;
    const double many = fs::movingForceDeflection(b, -P, v, x, t, 60).cwiseAbs().maxCoeff() / w_static;
    fs::MovingMassOptions o;
    o.n_modes = 16;
    o.speed = v;
    const double m = P / g;
    fs::PinnedBeam bm = b;
    bm.rho = m / (0.5 * L);  // mu = m / (rho L) = 0.5 with the same load
    bm.EI = b.EI * bm.rho / b.rho;  // keep omega_1 (and so alpha) unchanged
    const double w_static_m = P * L * L * L / (48 * bm.EI);
    const fs::MovingMassResult r = fs::simulatePinnedMovingMasses(bm, {fs::Wheel::withGravity(m, g, 0.0)}, o, t, x);
    const double mass = r.deflection.cwiseAbs().maxCoeff() / w_static_m;
    std::printf("%5.2f   %10.5f   %12.5f   %12.5f\n", alpha, one, many, mass);
  }
  // Peak of the one-mode and converged curves, alpha scanned in steps of 0.005 over [0.5, 0.75].
  double best1 = 0, a1 = 0, bestN = 0, aN = 0;
  for (double alpha = 0.5; alpha <= 0.75 + 1e-12; alpha += 0.005) {
    const double v = b.speedForAlpha(alpha);
    const int n_t = 4001;
    Eigen::VectorXd t(n_t);
    for (int k = 0; k < n_t; ++k) t[k] = (L / v + T1) * k / (n_t - 1);
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.5 * L);
    const double one = fs::movingForceDeflection(b, -P, v, x, t, 1).cwiseAbs().maxCoeff() / w_static;
    const double many = fs::movingForceDeflection(b, -P, v, x, t, 60).cwiseAbs().maxCoeff() / w_static;
    if (one > best1) best1 = one, a1 = alpha;
    if (many > bestN) bestN = many, aN = alpha;
  }
  std::printf("# peak: one mode %.5f at alpha = %.3f; 60 terms %.5f at alpha = %.3f\n", best1, a1, bestN, aN);
  return 0;
}
