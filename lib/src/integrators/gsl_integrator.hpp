#pragma once
/// @file
/// Private header: adaptive integration with GSL gsl_odeiv2 behind makeIntegrator().

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <gsl/gsl_odeiv2.h>
#include <string>

#include "flextrack/integrators/integrator.hpp"

namespace flextrack::detail {

/// Adaptive integration of M(t) a + C(t) v + K(t) d = F(t) as the first-order system
///   y = [d; v],  f(t, y) = [v; M^-1 (F - C v - K d)]
/// with GSL's gsl_odeiv2 (GSL Reference Manual, "Ordinary Differential Equations").
///
/// - Runge-Kutta: gsl_odeiv2_step_rkf45, the embedded Runge-Kutta-Fehlberg (4, 5) pair
///   (Fehlberg 1969); the step is controlled on the local error estimate, order 4 error control.
/// - Runge-Kutta order 8: gsl_odeiv2_step_rk8pd, the embedded Prince-Dormand 8(9) pair
///   (Prince & Dormand, "High order embedded Runge-Kutta formulae", J. Comput. Appl. Math. 7
///   (1981) 67-75; 13 stages). For the smooth reduced ODE between switch points at tight
///   tolerances: the error falls as h^8, so 100x tighter costs only 100^(1/8) = 1.8x the steps.
/// - BDF: gsl_odeiv2_step_msbdf, the variable-coefficient linear multistep backward
///   differentiation formulas of orders 1 to 5 (Byrne & Hindmarsh 1975, as in CVODE), for stiff
///   systems. It uses the analytic Jacobian df/dy = [[0, I], [-M^-1 K, -M^-1 C]] and df/dt by a
///   central difference in t: (f(t+dt, y) - f(t-dt, y)) / (2 dt) with
///   dt = eps^(1/3) max(1, |t|), which balances the O(dt^2) truncation against the
///   O(eps/dt) round-off (two extra evaluations per Jacobian).
///
/// Error control: rkf45, gsl_odeiv2_control_y_new(atol, rtol): the local error estimate of
/// every component of y must stay below atol + rtol |y_i|. msbdf, gsl_odeiv2_control_scaled_new:
/// below atol s_i + rtol |y_i| with s_i = 1 on the displacements and s_i = omega_j on the
/// velocities, omega_j^2 = K_jj / M_jj at t0 (rigid coordinates: the lowest omega): a velocity
/// error omega_j atol is the displacement error atol of that coordinate, so a stiff coordinate
/// whose displacement stays below atol does not set the step. The first trial step is dt.
/// max_steps bounds the accepted steps per advanceTo call. GSL's abort-on-error handler is
/// switched off (gsl_set_error_handler_off) at construction: every failure is returned as a
/// StepStatus.
///
/// M, C, K, F, the LDLT of M and every work vector are members sized at initialize(), so the
/// right-hand side and Jacobian callbacks do not allocate.
class GslIntegrator final : public Integrator {
 public:
  enum class Method { Rkf45, Rk8pd, Msbdf };
  /// @param method the gsl_odeiv2 stepper.
  /// @param dt first trial step [s], > 0.
  /// @param rtol, atol tolerances of the y-error control, > 0.
  /// @param max_steps accepted steps allowed per advanceTo call, > 0.
  GslIntegrator(Method method, double dt, double rtol, double atol, long max_steps);
  ~GslIntegrator() override;
  GslIntegrator(const GslIntegrator&) = delete;
  GslIntegrator& operator=(const GslIntegrator&) = delete;

  void initialize(SecondOrderSystem& system, double t0, const Eigen::VectorXd& d0,
                  const Eigen::VectorXd& v0) override;
  StepStatus advanceTo(double t_target) override;
  void reset(const Eigen::VectorXd& d, const Eigen::VectorXd& v) override;
  double t() const override { return t_; }
  const Eigen::VectorXd& d() const override { return d_; }
  const Eigen::VectorXd& v() const override { return v_; }
  const Eigen::VectorXd& a() const override { return a_; }
  const IntegratorStats& stats() const override { return stats_; }
  std::string describe() const override;

 private:
  static int rhsCallback(double t, const double y[], double f[], void* params);
  static int jacobianCallback(double t, const double y[], double* dfdy, double dfdt[],
                              void* params);
  /// f <- [v; M^-1 (F - C v - K d)] at (t, y); fills M_, C_, K_, F_ and the LDLT of M.
  /// Returns GSL_SUCCESS, or GSL_EBADFUNC when M is not positive definite or f is not finite.
  int rhs(double t, const double* y, double* f);
  int jacobian(double t, const double* y, double* dfdy, double* dfdt);
  /// y_, d_, v_ from the state; a_ from the equation of motion at t_.
  void syncAcceleration();
  void freeDriver();
  /// A new GSL driver (msbdf: the error scales from M_, K_, which must hold the system at t_).
  void allocateDriver();
  void requireInitialized(const char* what) const;

  Method method_;
  bool bdf_;  // method_ == Msbdf
  double dt_, rtol_, atol_;
  long max_steps_;

  SecondOrderSystem* system_ = nullptr;
  int n_ = 0;
  double t_ = 0;
  double h_ = 0;  // the step GSL suggests for the next call
  Eigen::VectorXd d_, v_, a_;
  Eigen::VectorXd y_, y_good_, f_, f_plus_, f_minus_;
  Eigen::MatrixXd M_, C_, K_, MinvK_, MinvC_;
  Eigen::VectorXd scale_abs_;  // msbdf: per-component scale of atol (copied by GSL)
  Eigen::VectorXd F_, rhs_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_M_;
  IntegratorStats stats_;

  gsl_odeiv2_system sys_{};
  gsl_odeiv2_driver* driver_ = nullptr;
};

}  // namespace flextrack::detail
