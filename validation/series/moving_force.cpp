#include "series/moving_force.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace flextrack::validation::series {

namespace {

void require(bool ok, const std::string& what, double got) {
  if (!ok) throw std::invalid_argument(what + ", got " + std::to_string(got));
}

/// sin(u)/u, with its Taylor series where the quotient would lose digits.
double sinc(double u) {
  if (std::abs(u) < 1e-4) return 1.0 - u * u / 6.0;  // next term u^4/120 < 1e-18
  return std::sin(u) / u;
}

/// Forced phase, 0 <= t <= t_exit.
ModalState forced(double w, double zeta, double W, double t) {
  ModalState s;
  if (zeta == 0.0) {
    if (W == w) {
      // Resonance limit: q = (sin wt - wt cos wt) / (2 w^2), q' = t sin(wt) / 2.
      s.q = (std::sin(w * t) - w * t * std::cos(w * t)) / (2.0 * w * w);
      s.q_dot = 0.5 * t * std::sin(w * t);
      return s;
    }
    // q = (sin Wt - (W/w) sin wt) / (w^2 - W^2). Write sin Wt - sin wt = 2 cos((W+w)t/2) sin((W-w)t/2)
    // and (1 - W/w) sin wt = (w - W) sin(wt)/w; divide by (w - W)(w + W):
    //   q = [ sin(wt)/w - t cos((W+w)t/2) sinc((W-w)t/2) ] / (W + w).
    // q' = W (cos Wt - cos wt) / (w^2 - W^2) with cos Wt - cos wt = -2 sin((W+w)t/2) sin((W-w)t/2):
    //   q' = W t sin((W+w)t/2) sinc((W-w)t/2) / (W + w).
    const double sp = 0.5 * (W + w) * t;
    const double sc = sinc(0.5 * (W - w) * t);
    s.q = (std::sin(w * t) / w - t * std::cos(sp) * sc) / (W + w);
    s.q_dot = W * t * std::sin(sp) * sc / (W + w);
    return s;
  }
  // Steady state q_p = A sin Wt + B cos Wt:  (w^2 - W^2) A - 2 zeta w W B = 1, 2 zeta w W A + (w^2 - W^2) B = 0.
  const double d = w * w - W * W;
  const double e = 2.0 * zeta * w * W;
  const double D = d * d + e * e;
  const double A = d / D;
  const double B = -e / D;
  // Homogeneous exp(-zeta w t)(C1 cos wd t + C2 sin wd t): q(0) = 0 -> C1 = -B;
  // q'(0) = 0 -> A W - zeta w C1 + wd C2 = 0.
  const double wd = w * std::sqrt(1.0 - zeta * zeta);
  const double C1 = -B;
  const double C2 = (zeta * w * C1 - A * W) / wd;
  const double ex = std::exp(-zeta * w * t);
  const double cd = std::cos(wd * t), sd = std::sin(wd * t);
  const double cW = std::cos(W * t), sW = std::sin(W * t);
  s.q = A * sW + B * cW + ex * (C1 * cd + C2 * sd);
  s.q_dot = A * W * cW - B * W * sW + ex * ((-zeta * w * C1 + wd * C2) * cd + (-zeta * w * C2 - wd * C1) * sd);
  return s;
}

}  // namespace

ModalState movingForceModalResponse(double omega, double zeta, double Omega, double t_exit, double t) {
  require(std::isfinite(omega) && omega > 0, "movingForceModalResponse: expected omega > 0", omega);
  require(zeta >= 0 && zeta < 1, "movingForceModalResponse: expected 0 <= zeta < 1", zeta);
  require(std::isfinite(Omega) && Omega >= 0, "movingForceModalResponse: expected Omega >= 0", Omega);
  require(std::isfinite(t_exit) && t_exit >= 0, "movingForceModalResponse: expected t_exit >= 0", t_exit);
  require(std::isfinite(t) && t >= 0, "movingForceModalResponse: expected t >= 0", t);
  if (t <= t_exit) return forced(omega, zeta, Omega, t);
  // Free vibration from the exit state (q_e, v_e), tau = t - t_exit:
  //   q = exp(-zeta w tau) [ q_e cos wd tau + (v_e + zeta w q_e)/wd sin wd tau ].
  const ModalState e = forced(omega, zeta, Omega, t_exit);
  const double tau = t - t_exit;
  const double wd = omega * std::sqrt(1.0 - zeta * zeta);
  const double ex = std::exp(-zeta * omega * tau);
  const double b = (e.q_dot + zeta * omega * e.q) / wd;
  const double c = std::cos(wd * tau), s = std::sin(wd * tau);
  ModalState out;
  out.q = ex * (e.q * c + b * s);
  // d/dtau: ex [ (-zeta w q_e + wd b) cos + (-zeta w b - wd q_e) sin ], and -zeta w q_e + wd b = v_e.
  out.q_dot = ex * (e.q_dot * c + (-zeta * omega * b - wd * e.q) * s);
  return out;
}

Eigen::MatrixXd movingForceDeflection(const PinnedBeam& beam, double P, double v,
                                      const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& t, int n_modes) {
  beam.validate();
  const double L = beam.length;
  require(std::isfinite(P), "movingForceDeflection: expected a finite force P", P);
  require(std::isfinite(v) && v > 0, "movingForceDeflection: expected a speed v > 0", v);
  require(n_modes >= 1, "movingForceDeflection: expected n_modes >= 1", n_modes);
  for (Eigen::Index j = 0; j < x.size(); ++j)
    require(x[j] >= 0 && x[j] <= L, "movingForceDeflection: expected x[" + std::to_string(j) + "] in [0, L]", x[j]);
  for (Eigen::Index i = 0; i < t.size(); ++i)
    require(std::isfinite(t[i]) && t[i] >= 0, "movingForceDeflection: expected t[" + std::to_string(i) + "] >= 0", t[i]);

  const double pi = std::numbers::pi;
  const double t_exit = L / v;
  const double amp = 2.0 * P / (beam.rho * L);
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(t.size(), x.size());
  // Highest mode first: the small terms are summed before the large ones.
  for (int n = n_modes; n >= 1; --n) {
    const double omega = beam.omega(n);
    const double Omega = n * pi * v / L;
    Eigen::RowVectorXd shape(x.size());
    for (Eigen::Index j = 0; j < x.size(); ++j) shape[j] = std::sin(n * pi * x[j] / L);
    for (Eigen::Index i = 0; i < t.size(); ++i)
      w.row(i) += (amp * movingForceModalResponse(omega, beam.zeta, Omega, t_exit, t[i]).q) * shape;
  }
  return w;
}

}  // namespace flextrack::validation::series
