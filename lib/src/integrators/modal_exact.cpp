#include "integrators/modal_exact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "integrators/integrator_detail.hpp"

namespace flextrack::detail {

namespace {
constexpr double kEps = std::numeric_limits<double>::epsilon();
}  // namespace

/// The cubic through g0..g3 at u = 0, 1, 2, 3 (Newton's forward differences), as coefficients
/// of u^0..u^3 in a[0..3].
void cubicThrough(double g0, double g1, double g2, double g3, double a[4]) {
  const double d1 = g1 - g0, d2 = g2 - 2 * g1 + g0, d3 = g3 - 3 * g2 + 3 * g1 - g0;
  // g0 + d1 u + d2 u(u-1)/2 + d3 u(u-1)(u-2)/6, expanded in powers of u.
  a[0] = g0;
  a[1] = d1 - d2 / 2 + d3 / 3;
  a[2] = d2 / 2 - d3 / 2;
  a[3] = d3 / 6;
}

/// One mode m q'' + c q' + k q = f(tau), f = sum F_j (tau/h)^j (j <= 3), from (q, w) at tau = 0
/// to tau = h, in place. Where omega h <= 1: the Taylor series of the solution in scaled terms
/// Q_j = q^(j)(0) h^j / j!, from the equation differentiated j times,
///   Q_{j+2} = (h^2/m F_j - (omega h)^2 Q_j) / ((j+1)(j+2)) - (c h/m) Q_{j+1} / (j+2),
/// summed to round-off (terms fall as (omega h)^j / j!). Elsewhere the closed form: the cubic
/// particular solution p(tau) and the free damped oscillation that matches q(0), q'(0).
void modeStep(double m, double c, double k, double h, const double F[4], double& q, double& w) {
  const double omega = std::sqrt(k / m);
  if (omega * h <= 1.0) {
    const double A = c * h / m, Bk = k * h * h / m, Fm = h * h / m;
    double Q0 = q, Q1 = w * h;
    double sum = Q0 + Q1, dsum = Q1;  // q(h) = sum Q_j, h q'(h) = sum j Q_j
    for (int j = 0; j < 60; ++j) {
      const double Fj = j < 4 ? F[j] : 0.0;
      const double Q2 = (Fm * Fj - Bk * Q0) / ((j + 1.0) * (j + 2.0)) - A * Q1 / (j + 2.0);
      sum += Q2;
      dsum += (j + 2.0) * Q2;
      Q0 = Q1;
      Q1 = Q2;
      if (j >= 3 && std::abs(Q0) + std::abs(Q1) <= kEps * 1e-3 * (std::abs(sum) + std::abs(dsum))) break;
    }
    q = sum;
    w = dsum / h;
    return;
  }
  // f(tau) = f0 + f1 tau + f2 tau^2 + f3 tau^3.
  const double f3 = F[3] / (h * h * h), f2 = F[2] / (h * h), f1 = F[1] / h, f0 = F[0];
  const double p3 = f3 / k;
  const double p2 = (f2 - 3 * c * p3) / k;
  const double p1 = (f1 - 2 * c * p2 - 6 * m * p3) / k;
  const double p0 = (f0 - c * p1 - 2 * m * p2) / k;
  const double sigma = c / (2 * m), wd = std::sqrt(omega * omega - sigma * sigma);
  const double y0 = q - p0, y1 = w - p1;  // the free part at tau = 0
  const double e = std::exp(-sigma * h), cs = std::cos(wd * h), sn = std::sin(wd * h);
  const double y = e * (y0 * cs + (y1 + sigma * y0) / wd * sn);
  const double yd = e * (y1 * cs - (sigma * y1 + omega * omega * y0) / wd * sn);
  q = p0 + h * (p1 + h * (p2 + h * p3)) + y;
  w = p1 + h * (2 * p2 + h * 3 * p3) + yd;
}

ModalExactIntegrator::ModalExactIntegrator(double dt) : dt_(dt) {}

std::string ModalExactIntegrator::describe() const {
  return "modal_exact (uncoupled modes, load cubic in t in each step, exact to round-off) dt_max=" +
         formatDouble(dt_);
}

void ModalExactIntegrator::initialize(SecondOrderSystem& system, double t0, const Eigen::VectorXd& d0,
                                      const Eigen::VectorXd& v0) {
  const int n = system.size();
  if (n <= 0) throw std::invalid_argument("ModalExactIntegrator::initialize: system size must be > 0");
  checkState(n, d0, v0, "ModalExactIntegrator::initialize");
  system_ = nullptr;
  n_ = n;
  t_ = t0;
  for (Eigen::MatrixXd* A : {&M_, &C_, &K_}) A->setZero(n, n);
  Fs_.setZero(n, 5);
  F_.setZero(n);
  stats_ = IntegratorStats{};
  version_ = system.evaluateVersioned(t0, M_, C_, K_, F_, -1);
  ++stats_.evaluations;
  if (version_ < 0)
    throw std::invalid_argument("modal_exact: the system's M, C, K change along the run (a vehicle with inertia "
                                "or coupled wheels): the exact integrator needs constant matrices (moving forces)");
  auto offDiagonal = [n](const Eigen::MatrixXd& X) {
    double r = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (i != j) r = std::max(r, std::abs(X(i, j)));
    return r;
  };
  if (offDiagonal(M_) != 0 || offDiagonal(C_) != 0 || offDiagonal(K_) != 0)
    throw std::invalid_argument("modal_exact: M, C, K are not diagonal (damping that couples the modes, or vehicle "
                                "coordinates): the exact integrator needs uncoupled modes");
  m_ = M_.diagonal();
  c_ = C_.diagonal();
  k_ = K_.diagonal();
  for (int i = 0; i < n; ++i) {
    const bool ok = m_(i) > 0 && k_(i) > 0 && c_(i) >= 0 && c_(i) * c_(i) < 4 * m_(i) * k_(i);
    if (!ok)
      throw std::invalid_argument("modal_exact: mode " + std::to_string(i) + " has m = " + formatDouble(m_(i)) +
                                  ", c = " + formatDouble(c_(i)) + ", k = " + formatDouble(k_(i)) +
                                  ": the exact integrator needs m > 0, k > 0 (no rigid-body mode) and a damping "
                                  "ratio 0 <= zeta < 1");
  }
  d_ = d0;
  v_ = v0;
  a_.setZero(n);
  system_ = &system;
  accelerationFromLoad();
}

void ModalExactIntegrator::accelerationFromLoad() {
  a_ = (F_ - c_.cwiseProduct(v_) - k_.cwiseProduct(d_)).cwiseQuotient(m_);
}

void ModalExactIntegrator::reset(const Eigen::VectorXd& d, const Eigen::VectorXd& v) {
  if (system_ == nullptr) throw std::logic_error("ModalExactIntegrator::reset: called before initialize()");
  checkState(n_, d, v, "ModalExactIntegrator::reset");
  d_ = d;
  v_ = v;
  // The load at t_ on the side the system now evaluates (after a switch point: the one ahead).
  if (!load(t_, F_)) throw std::invalid_argument("modal_exact: " + message_);
  accelerationFromLoad();
}

bool ModalExactIntegrator::load(double t, Eigen::Ref<Eigen::VectorXd> f) {
  const long v = system_->evaluateVersioned(t, M_, C_, K_, f, version_);
  ++stats_.load_evaluations;
  if (v != version_ || !f.allFinite()) {
    message_ = "the system's matrices changed or its load is not finite at t = " + formatDouble(t) + " s";
    return false;
  }
  return true;
}

bool ModalExactIntegrator::step(double t_next) {
  const double h = t_next - t_;
  Fs_.col(0) = F_;
  const double frac[4] = {1.0 / 3.0, 2.0 / 3.0, 1.0, 0.5};
  for (int j = 0; j < 4; ++j)
    if (!load(j == 2 ? t_next : t_ + frac[j] * h, Fs_.col(j + 1))) return false;
  const double scale = Fs_.cwiseAbs().maxCoeff();  // the load's round-off is relative to its largest entry
  for (int i = 0; i < n_; ++i) {
    double a[4];
    cubicThrough(Fs_(i, 0), Fs_(i, 1), Fs_(i, 2), Fs_(i, 3), a);
    // The load at h/2 (u = 3/2) must be this cubic: a load that is not one (a motion that is not
    // at constant speed, a time-varying load, a step across a switch point) is refused. The
    // samples are the shape functions at s(t) times constant weights, summed over the wheels:
    // their round-off is a few ulp of the largest entry of the step's load, far below 1e-9 of it.
    const double mid = a[0] + 1.5 * (a[1] + 1.5 * (a[2] + 1.5 * a[3]));
    if (std::abs(mid - Fs_(i, 4)) > 1e-9 * scale) {
      message_ = "modal_exact: the load of mode " + std::to_string(i) + " is not a cubic polynomial in t on [" +
                 formatDouble(t_) + ", " + formatDouble(t_next) + "] s (at the middle: " + formatDouble(Fs_(i, 4)) +
                 ", the cubic through the step's ends and thirds: " + formatDouble(mid) + ")";
      return false;
    }
  }
  for (int i = 0; i < n_; ++i) {  // every mode's load checked: the state changes now
    double a[4];
    cubicThrough(Fs_(i, 0), Fs_(i, 1), Fs_(i, 2), Fs_(i, 3), a);
    // In powers of tau / h: u = 3 tau / h, so F_j = a_j 3^j.
    const double F[4] = {a[0], 3 * a[1], 9 * a[2], 27 * a[3]};
    modeStep(m_(i), c_(i), k_(i), h, F, d_(i), v_(i));
  }
  F_ = Fs_.col(3);
  stats_.countStep(t_next - t_);
  t_ = t_next;
  accelerationFromLoad();
  return d_.allFinite() && v_.allFinite();
}

StepStatus ModalExactIntegrator::advanceTo(double t_target) {
  if (system_ == nullptr) throw std::logic_error("ModalExactIntegrator::advanceTo: called before initialize()");
  checkTarget(t_, t_target, "ModalExactIntegrator::advanceTo");
  if (t_target == t_) return {};
  const double t_start = t_;
  const double n_steps = std::max(1.0, std::ceil((t_target - t_start) / dt_ - kSliverFraction));
  for (double k = 1; k <= n_steps; ++k) {
    const double t_next = k == n_steps ? t_target : t_start + k * dt_;
    if (!step(t_next)) return {false, message_};
    if (k < n_steps && listening() && !stepTaken())
      return {false, "modal_exact: the step listener ended the advance at t=" + formatDouble(t_), true};
  }
  return {};
}

}  // namespace flextrack::detail
