// The energy balance of the event-driven moving-force walk (moving_force_energy.hpp).

#include "simulation/moving_force_energy.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace flextrack::detail {

bool movingForceEnergyExact(const ReducedModel& model) {
  const Eigen::MatrixXd& D1 = model.D1();
  const Eigen::MatrixXd off = D1 - Eigen::MatrixXd(D1.diagonal().asDiagonal());
  return model.m2() == 0 && model.DccP().isZero(0.0) && off.isZero(0.0);
}

MovingForceEnergy::MovingForceEnergy(const ReducedModel& model, const Eigen::VectorXd& F0, const Eigen::VectorXd& w,
                                     const Eigen::VectorXd& m, const Eigen::VectorXd& c, const Eigen::VectorXd& k,
                                     double omega_max, double s_dot)
    : m1_(model.m1()), m_(m), c_(c), k_(k), sd_(s_dot) {
  f1_ = model.f1();
  P01_ = F0.head(m1_) - f1_;  // F0 = f1 + P0_1 on the structure's rows
  const Eigen::VectorXd& p = model.pdir();
  w_p_ = w.dot(p);
  g_p_ = model.f2c().dot(p);
  l_p_ = (w - model.f2c()).dot(p);
  // Gauss-Legendre with 5 nodes on pieces of at most a quarter of the highest mode's half
  // period (the peak finder's pieces): the powers are quadratic in the state, so their highest
  // frequency is 2 omega_max, and the rule's error on a piece of length l is
  // l^11 (5!)^4 / (11 (10!)^3) max |P^(10)| <= 3.9e-13 (2 omega l)^10 omega l P_amp, with
  // omega l = pi/4 and P_amp <= omega E: 2.8e-11 E a piece, some 1e-7 E over a few thousand
  // pieces: the balance closes to that plus round-off (docs/theory.md).
  piece_ = omega_max > 0 ? std::numbers::pi / (4 * omega_max) : 0.0;
  W_ = Cubic::Zero(m1_, 4);
  Ag_ = Cubic::Zero(m1_, 4);
  d_.setZero(m.size());
  v_.setZero(m.size());
  a_.setZero(m.size());
}

void MovingForceEnergy::segment(const Cubic& G, const Cubic& Ag, double h) {
  h_ = h;
  W_ = G.topRows(m1_);
  W_.col(0) -= f1_ + P01_;  // B^T w: the load less its constant part
  Ag_ = Ag;
}

void MovingForceEnergy::powers(double tau, const Eigen::VectorXd& d, const Eigen::VectorXd& v, double& drive,
                               double& load, double& damp) const {
  const double u = tau / h_;
  double wt_d = 0, al_v = 0, alt_d = 0, cv2 = 0, p01_v = 0;
  for (int i = 0; i < m1_; ++i) {
    const double W = W_(i, 0) + u * (W_(i, 1) + u * (W_(i, 2) + u * W_(i, 3)));
    const double Wt = (W_(i, 1) + u * (2 * W_(i, 2) + u * 3 * W_(i, 3))) / h_;
    const double A = Ag_(i, 0) + u * (Ag_(i, 1) + u * (Ag_(i, 2) + u * Ag_(i, 3)));
    const double At = (Ag_(i, 1) + u * (2 * Ag_(i, 2) + u * 3 * Ag_(i, 3))) / h_;
    wt_d += Wt * d(i);
    al_v += (W - A) * v(i);
    alt_d += (Wt - At) * d(i);
    p01_v += P01_(i) * v(i);
    cv2 += c_(i) * v(i) * v(i);
  }
  drive = -sd_ * w_p_ - wt_d;
  load = p01_v + al_v + alt_d + sd_ * l_p_;
  damp = cv2;
}

void MovingForceEnergy::integrate(const ModalSegment& seg, double tau_a, double tau_b, double& drive, double& load,
                                  double& damp) {
  if (!(tau_b > tau_a)) return;
  // The 5-point Gauss-Legendre rule on [-1, 1].
  static constexpr double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                  0.9061798459386640};
  static constexpr double wq[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                   0.2369268850561891};
  const double span = tau_b - tau_a;
  const int pieces = piece_ > 0 ? std::max(1, static_cast<int>(std::ceil(span / piece_))) : 1;
  const double l = span / pieces;
  for (int p = 0; p < pieces; ++p) {
    const double mid = tau_a + (p + 0.5) * l;
    for (int q = 0; q < 5; ++q) {
      seg.at(mid + 0.5 * l * x[q], d_, v_, a_, nullptr);
      double Pd = 0, Pl = 0, Pc = 0;
      powers(mid + 0.5 * l * x[q], d_, v_, Pd, Pl, Pc);
      drive += 0.5 * l * wq[q] * Pd;
      load += 0.5 * l * wq[q] * Pl;
      damp += 0.5 * l * wq[q] * Pc;
    }
  }
}

void MovingForceEnergy::energies(double tau, double s, const Eigen::VectorXd& d, const Eigen::VectorXd& v,
                                 Recovered& rec) const {
  const double u = tau / h_;
  double kin = 0, strain = 0, lin = 0;
  for (int i = 0; i < m1_; ++i) {
    const double A = Ag_(i, 0) + u * (Ag_(i, 1) + u * (Ag_(i, 2) + u * Ag_(i, 3)));
    kin += 0.5 * m_(i) * v(i) * v(i);
    strain += 0.5 * k_(i) * d(i) * d(i);
    lin += (f1_(i) + A) * d(i);
  }
  rec.kinetic = kin;
  rec.potential = strain - lin - s * g_p_;
  rec.vibration = kin + strain;
  powers(tau, d, v, rec.drive_power, rec.load_power, rec.damping_power);
}

}  // namespace flextrack::detail
