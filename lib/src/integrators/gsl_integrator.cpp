#include "integrators/gsl_integrator.hpp"

#include <gsl/gsl_errno.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "integrators/integrator_detail.hpp"

namespace flextrack::detail {

namespace {

using RowMajorMap =
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

const char* likelyCause(int status, bool bdf) {
  switch (status) {
    case GSL_EBADFUNC:
      return "the system returned non-finite M, C, K or F, or an M that is not symmetric "
             "positive definite";
    case GSL_EMAXITER:
      return bdf ? "max_steps is too small for this interval and tolerance"
                 : "max_steps is too small for this interval and tolerance, or the system is "
                   "stiff for an explicit method (use the \"bdf\" integrator: \"type\": \"bdf\")";
    case GSL_FAILURE:
    case GSL_ENOPROG:
      return bdf ? "the step size fell to the resolution of t: a discontinuity in the forcing "
                   "(restart at breakpoints) or a tolerance too tight for double precision"
                 : "the step size fell to the resolution of t: a stiff system (use the "
                   "\"bdf\" integrator: \"type\": \"bdf\"), a discontinuity in the forcing (restart at "
                   "breakpoints) or a tolerance too tight for double precision";
    default:
      return "see the GSL status text";
  }
}

}  // namespace

GslIntegrator::GslIntegrator(Method method, double dt, double rtol, double atol, long max_steps)
    : method_(method), bdf_(method == Method::Msbdf), dt_(dt), rtol_(rtol), atol_(atol), max_steps_(max_steps) {
  // GSL's default handler calls abort(); flextrack reports every failure as a status.
  // The handler is process-wide: this leaves it off for the rest of the program.
  gsl_set_error_handler_off();
}

GslIntegrator::~GslIntegrator() { freeDriver(); }

void GslIntegrator::freeDriver() {
  if (driver_ != nullptr) gsl_odeiv2_driver_free(driver_);
  driver_ = nullptr;
}

std::string GslIntegrator::describe() const {
  return std::string(bdf_                       ? "gsl_odeiv2 msbdf (BDF orders 1-5, analytic Jacobian, velocity errors per omega_j)"
                     : method_ == Method::Rk8pd ? "gsl_odeiv2 rk8pd (Runge-Kutta Prince-Dormand 8(9))"
                                                : "gsl_odeiv2 rkf45 (Runge-Kutta-Fehlberg 4(5))") +
         " rtol=" + formatDouble(rtol_) + " atol=" + formatDouble(atol_) +
         " dt0=" + formatDouble(dt_);
}

void GslIntegrator::requireInitialized(const char* what) const {
  if (system_ == nullptr) {
    throw std::logic_error(std::string("GslIntegrator::") + what + ": called before initialize()");
  }
}

void GslIntegrator::allocateDriver() {
  freeDriver();
  const int n = n_;
  if (bdf_) {
    // Error control: |err_i| <= atol s_i + rtol |y_i| with s = 1 on the displacements and
    // s = omega_j on the velocities, omega_j^2 = K_jj / M_jj at t_ (the frequency of
    // coordinate j; exact for uncoupled modal coordinates). A velocity error omega_j x atol is
    // the displacement error atol in that coordinate: a stiff coordinate (omega_j large) whose
    // displacement stays below atol does not set the step, as it would if its velocity had
    // to be resolved to atol (docs/stability.md). Coordinates without stiffness (rigid-body
    // modes) take the lowest omega of the others. M_ and K_ hold the system at t_: the
    // callers evaluated it there just before (syncAcceleration).
    Eigen::VectorXd omega(n);
    double omega_min = std::numeric_limits<double>::infinity(), omega_max = 0;
    for (int j = 0; j < n; ++j) {
      omega(j) = M_(j, j) > 0 && K_(j, j) > 0 ? std::sqrt(K_(j, j) / M_(j, j)) : 0.0;
      omega_max = std::max(omega_max, omega(j));
    }
    for (int j = 0; j < n; ++j)
      if (omega(j) > 1e-8 * omega_max) omega_min = std::min(omega_min, omega(j));
    if (!std::isfinite(omega_min)) omega_min = 1.0;
    scale_abs_ = Eigen::VectorXd::Ones(2 * n);
    for (int j = 0; j < n; ++j) scale_abs_(n + j) = omega(j) > 1e-8 * omega_max ? omega(j) : omega_min;
    driver_ = gsl_odeiv2_driver_alloc_scaled_new(&sys_, gsl_odeiv2_step_msbdf, dt_, atol_, rtol_, 1.0, 0.0,
                                                 scale_abs_.data());
  } else {
    // y-error control: |err_i| <= atol + rtol |y_i|.
    driver_ = gsl_odeiv2_driver_alloc_y_new(
        &sys_, method_ == Method::Rk8pd ? gsl_odeiv2_step_rk8pd : gsl_odeiv2_step_rkf45, dt_, atol_, rtol_);
  }
  if (driver_ == nullptr) {
    throw std::runtime_error("GslIntegrator: gsl_odeiv2 driver allocation failed for dimension " +
                             std::to_string(2 * n));
  }
}

void GslIntegrator::initialize(SecondOrderSystem& system, double t0, const Eigen::VectorXd& d0,
                               const Eigen::VectorXd& v0) {
  const int n = system.size();
  if (n <= 0) {
    throw std::invalid_argument("GslIntegrator::initialize: system size must be > 0, got " +
                                std::to_string(n));
  }
  if (!std::isfinite(t0)) {
    throw std::invalid_argument("GslIntegrator::initialize: t0 must be finite, got " +
                                formatDouble(t0));
  }
  checkState(n, d0, v0, "GslIntegrator::initialize");
  system_ = &system;
  n_ = n;
  t_ = t0;
  h_ = dt_;
  for (Eigen::VectorXd* x : {&d_, &v_, &a_, &F_, &rhs_}) x->setZero(n);
  for (Eigen::VectorXd* x : {&y_, &y_good_, &f_, &f_plus_, &f_minus_}) x->setZero(2 * n);
  for (Eigen::MatrixXd* A : {&M_, &C_, &K_, &MinvK_, &MinvC_}) A->setZero(n, n);
  ldlt_M_ = Eigen::LDLT<Eigen::MatrixXd>(n);
  stats_ = IntegratorStats{};

  freeDriver();
  sys_.function = &GslIntegrator::rhsCallback;
  sys_.jacobian = &GslIntegrator::jacobianCallback;
  sys_.dimension = static_cast<size_t>(2 * n);
  sys_.params = this;
  y_.head(n) = d0;
  y_.tail(n) = v0;
  y_good_ = y_;
  syncAcceleration();
  if (!a_.allFinite()) {
    system_ = nullptr;  // not usable without an initial acceleration
    throw std::invalid_argument("GslIntegrator::initialize: the initial acceleration at t=" +
                                formatDouble(t0) +
                                " is not finite (expected M symmetric positive definite and "
                                "finite M, C, K, F)");
  }
  allocateDriver();  // after syncAcceleration: M_, K_ at t0
}

void GslIntegrator::reset(const Eigen::VectorXd& d, const Eigen::VectorXd& v) {
  requireInitialized("reset");
  checkState(n_, d, v, "GslIntegrator::reset");
  y_.head(n_) = d;
  y_.tail(n_) = v;
  syncAcceleration();
  if (!a_.allFinite()) {
    // M(t) is not positive definite: keep the old state, as GeneralizedAlphaIntegrator does.
    y_ = y_good_;
    syncAcceleration();
    throw std::invalid_argument("GslIntegrator::reset: the acceleration at t=" + formatDouble(t_) +
                                " is not finite (expected M symmetric positive definite and "
                                "finite M, C, K, F)");
  }
  y_good_ = y_;
  // The multistep history (msbdf), the step-size history and msbdf's error scales (the
  // frequencies at the new time) belong to the old state: a new driver, as in initialize().
  allocateDriver();  // M_, K_ at t_ from syncAcceleration above
  h_ = dt_;
}

void GslIntegrator::syncAcceleration() {
  d_ = y_.head(n_);
  v_ = y_.tail(n_);
  if (rhs(t_, y_.data(), f_.data()) == GSL_SUCCESS) {
    a_ = f_.tail(n_);
  } else {
    a_.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
}

int GslIntegrator::rhsCallback(double t, const double y[], double f[], void* params) {
  return static_cast<GslIntegrator*>(params)->rhs(t, y, f);
}

int GslIntegrator::jacobianCallback(double t, const double y[], double* dfdy, double dfdt[],
                                    void* params) {
  return static_cast<GslIntegrator*>(params)->jacobian(t, y, dfdy, dfdt);
}

int GslIntegrator::rhs(double t, const double* y, double* f) {
  const Eigen::Map<const Eigen::VectorXd> d(y, n_), v(y + n_, n_);
  Eigen::Map<Eigen::VectorXd> f_d(f, n_), f_v(f + n_, n_);
  system_->evaluate(t, M_, C_, K_, F_);
  ++stats_.evaluations;
  ldlt_M_.compute(M_);
  ++stats_.factorizations;
  // M must be positive definite: every LDLT pivot > 0 (Eigen would otherwise solve with a
  // pseudo-inverse of D).
  if (ldlt_M_.info() != Eigen::Success || !(ldlt_M_.vectorD().array() > 0).all()) {
    return GSL_EBADFUNC;
  }
  rhs_ = F_;
  rhs_.noalias() -= C_ * v;
  rhs_.noalias() -= K_ * d;
  f_d = v;                      // d' = v
  f_v = ldlt_M_.solve(rhs_);    // v' = M^-1 (F - C v - K d)
  if (!f_v.allFinite()) return GSL_EBADFUNC;
  return GSL_SUCCESS;
}

int GslIntegrator::jacobian(double t, const double* y, double* dfdy, double* dfdt) {
  const int n = n_;
  // df/dt by a central difference; the perturbed times are formed first so that the divisor
  // is the difference actually represented in floating point.
  const double delta = std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(t));
  const double t_plus = t + delta, t_minus = t - delta;
  int status = rhs(t_plus, y, f_plus_.data());
  if (status != GSL_SUCCESS) return status;
  status = rhs(t_minus, y, f_minus_.data());
  if (status != GSL_SUCCESS) return status;
  Eigen::Map<Eigen::VectorXd>(dfdt, 2 * n) = (f_plus_ - f_minus_) / (t_plus - t_minus);

  // The matrices at t itself, last, so that M_, C_, K_ and the LDLT are at t.
  status = rhs(t, y, f_.data());
  if (status != GSL_SUCCESS) return status;
  MinvK_ = ldlt_M_.solve(K_);
  MinvC_ = ldlt_M_.solve(C_);
  RowMajorMap J(dfdy, 2 * n, 2 * n);  // GSL stores df/dy row-major
  J.setZero();
  J.topRightCorner(n, n).setIdentity();  // d(d')/dv = I
  J.bottomLeftCorner(n, n) = -MinvK_;    // d(v')/dd = -M^-1 K
  J.bottomRightCorner(n, n) = -MinvC_;   // d(v')/dv = -M^-1 C
  if (!MinvK_.allFinite() || !MinvC_.allFinite()) return GSL_EBADFUNC;
  return GSL_SUCCESS;
}

StepStatus GslIntegrator::advanceTo(double t_target) {
  requireInitialized("advanceTo");
  checkTarget(t_, t_target, "GslIntegrator::advanceTo");
  const char* method = bdf_ ? "msbdf" : method_ == Method::Rk8pd ? "rk8pd" : "rkf45";
  long steps_this_call = 0;
  bool stepped = false;
  while (t_ < t_target) {
    int status = GSL_SUCCESS;
    const double h_before = h_;
    if (steps_this_call >= max_steps_) {
      status = GSL_EMAXITER;
    } else {
      // A step that would leave a remainder below 1e-9 h is stretched to t_target, which GSL
      // then takes as its final step (landing on t_target exactly).
      const double remaining = t_target - t_;
      if (h_ < remaining && remaining <= h_ * (1 + kSliverFraction)) h_ = 2 * remaining;
      double t = t_;
      const unsigned long failed_before = driver_->e->failed_steps;
      status = gsl_odeiv2_evolve_apply(driver_->e, driver_->c, driver_->s, &sys_, &t, t_target,
                                       &h_, y_.data());
      stats_.rejected += static_cast<long>(driver_->e->failed_steps - failed_before);
      if (status == GSL_SUCCESS && !y_.allFinite()) status = GSL_EBADFUNC;
      if (status == GSL_SUCCESS) {
        stats_.countStep(t - t_);
        t_ = t;
        y_good_ = y_;
        ++steps_this_call;
        stepped = true;
        if (t_ < t_target && listening()) {
          syncAcceleration();  // d_, v_, a_ at the step for the listener
          if (!stepTaken()) return {false, std::string("gsl_odeiv2 ") + method + ": the step listener ended the advance at t=" + formatDouble(t_), true};
        }
        continue;
      }
    }
    // Failure: back to the last accepted state, restart GSL's history from it.
    std::string message = std::string("gsl_odeiv2 ") + method + " failed at t=" +
                          formatDouble(t_) + " on the way to t=" + formatDouble(t_target) +
                          " after " + std::to_string(steps_this_call) + " steps (max_steps=" +
                          std::to_string(max_steps_) + ", last h=" + formatDouble(h_) +
                          "): " + gsl_strerror(status) + ". Likely cause: " +
                          likelyCause(status, bdf_);
    y_ = y_good_;
    h_ = h_before;
    gsl_odeiv2_driver_reset(driver_);
    syncAcceleration();
    return {false, std::move(message)};
  }
  if (stepped) syncAcceleration();
  return {};
}

}  // namespace flextrack::detail
