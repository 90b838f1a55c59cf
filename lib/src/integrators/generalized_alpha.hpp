#pragma once
/// @file
/// Private header: the generalized-alpha / Newmark integrator behind makeIntegrator().

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <string>

#include "flextrack/integrators/integrator.hpp"
#include "linalg/small_dense.hpp"

namespace flextrack::detail {

/// The four parameters of the generalized-alpha family (Newmark when alpha_m = alpha_f = 0).
struct AlphaParameters {
  double alpha_m = 0;
  double alpha_f = 0;
  double beta = 0.25;
  double gamma = 0.5;
};

/// Chung & Hulbert (1993): the optimal high-frequency dissipation alpha_m = (2 rho - 1)/(rho + 1),
/// alpha_f = rho/(rho + 1), with the second-order condition gamma = 1/2 - alpha_m + alpha_f and
/// beta = (1 - alpha_m + alpha_f)^2 / 4.
/// @param rho_inf spectral radius at h omega -> infinity, in [0, 1] (not checked here).
AlphaParameters chungHulbertParameters(double rho_inf);

/// Generalized-alpha method of Chung & Hulbert, "A time integration algorithm for structural
/// dynamics with improved numerical dissipation: the generalized-alpha method", J. Appl. Mech.
/// 60 (1993) 371-375, for the linear time-varying system M(t) a + C(t) v + K(t) d = F(t).
///
/// Time-varying matrices enter in the force-interpolated form
///   (1-alpha_m) (M a)_{n+1} + alpha_m (M a)_n
///     + (1-alpha_f) (C v + K d - F)_{n+1} + alpha_f (C v + K d - F)_n = 0
/// with the Newmark updates
///   d_{n+1} = d_n + h v_n + h^2 ((1/2 - beta) a_n + beta a_{n+1}),
///   v_{n+1} = v_n + h ((1 - gamma) a_n + gamma a_{n+1}),
/// where a_n is the algorithmic acceleration. (M a)_n and the n-level residual
/// R_n = (C v + K d - F)_n are kept from the previous step, so one step evaluates the system
/// once, at t_{n+1}, and factorizes one n x n matrix (partial-pivoting LU, since C need not be
/// symmetric).
///
/// Order: second in d and v for constant M when gamma = 1/2 - alpha_m + alpha_f (LTI analysis
/// of the paper; time-varying C, K, F keep the order because all of them are interpolated at
/// t_{n+1-alpha_f}). With a time-varying M and alpha_m != alpha_f the product (M a) is
/// interpolated at t_{n+1-alpha_m} while the rest is at t_{n+1-alpha_f}, which is a
/// first-order inconsistency of size (alpha_m - alpha_f) h M'(t) a. rho_inf = 1 gives
/// alpha_m = alpha_f = 1/2 and is the trapezoidal rule (energy-conserving for undamped LTI
/// systems); alpha_m = alpha_f = 0 with (beta, gamma) is Newmark's method, second order only
/// for gamma = 1/2.
///
/// a() is the acceleration from the equation of motion at t() (M a = F - C v - K d solved with
/// an LDLT of M), not the algorithmic a_n, which differs from it when alpha_m != alpha_f.
///
/// Acceleration form (IntegratorOptions::alpha_acceleration_form), from M. Arnold and
/// O. Bruls, "Convergence of the generalized-alpha scheme for constrained mechanical systems",
/// Multibody Syst. Dyn. 18 (2007) 185-202: the equation of motion holds at t_{n+1}
///   M_{n+1} q''_{n+1} + C_{n+1} v_{n+1} + K_{n+1} d_{n+1} = F_{n+1}
/// for the physical acceleration q'', and the algorithmic acceleration follows from
///   (1-alpha_m) a_{n+1} + alpha_m a_n = (1-alpha_f) q''_{n+1} + alpha_f q''_n
/// with the same Newmark updates. For constant M it is the force-interpolated scheme
/// multiplied by M^-1 (the same d, v sequence); for a time-varying M it stays second order.
/// Here a() is q''_{n+1} itself. One evaluation and one LU per step in both forms.
class GeneralizedAlphaIntegrator final : public Integrator {
 public:
  /// @param dt step [s], > 0 (checked by makeIntegrator).
  /// @param parameters alpha_m, alpha_f, beta, gamma.
  /// @param acceleration_form the Arnold-Bruls form instead of the force-interpolated one.
  /// @param description text returned by describe().
  /// @param reuse keep M, C, K and the factorizations while the system's matrix version stays
  ///   (IntegratorOptions::reuse_factorizations).
  /// @param structured use the system's StructuredSolve in the acceleration form when it has
  ///   one (IntegratorOptions::structured_solve).
  GeneralizedAlphaIntegrator(double dt, const AlphaParameters& parameters, bool acceleration_form,
                             std::string description, bool reuse = true, bool structured = true);

  void initialize(SecondOrderSystem& system, double t0, const Eigen::VectorXd& d0,
                  const Eigen::VectorXd& v0) override;
  StepStatus advanceTo(double t_target) override;
  void reset(const Eigen::VectorXd& d, const Eigen::VectorXd& v) override;
  double t() const override { return t_; }
  const Eigen::VectorXd& d() const override { return d_; }
  const Eigen::VectorXd& v() const override { return v_; }
  const Eigen::VectorXd& a() const override { return a_eom_; }
  const IntegratorStats& stats() const override { return stats_; }
  /// The description, with the system's structured solve when the integrator uses it.
  std::string describe() const override;

 private:
  /// One step of size h from t_ to t_next; on success the n-level buffers hold the new state.
  /// Returns false (state untouched) when the new state is not finite.
  bool step(double h, double t_next);
  /// The force-interpolated step (see the class comment); fills the (n+1) candidates.
  void stepForceForm(double h);
  /// The Arnold-Bruls step; fills the (n+1) candidates and qdd_new_.
  void stepAccelerationForm(double h);
  /// M_, C_, K_, F_ at t: the matrices only when the system's version differs from the one held
  /// (every call without reuse). Counts an evaluation or a load evaluation.
  void evaluateAt(double t);
  /// A kept LU of S = cm M + a C + b K: the matrix version and the coefficients it was made for.
  struct LuSlot {
    SmallLU lu;
    long version = -1;
    double cm = 0, a = 0, b = 0;
  };
  /// x = S^-1 rhs_ for S = cm M_ + a C_ + b K_, the coefficients of a step of length h: with a
  /// kept LU where the matrices' version allows (see the .cpp), else a new factorization.
  void solveIteration(double h, double cm, double a, double b, Eigen::VectorXd& x);
  /// x = S^-1 rhs_ by the kept LU of a nearby S and iterative refinement; false when it does not
  /// reach the backward error of a direct solve in kRefinements corrections.
  bool refine(const LuSlot& slot, double cm, double a, double b, Eigen::VectorXd& x);
  /// x = S^-1 rhs_ by the system's StructuredSolve (see the .cpp for the grid steps).
  void solveStructured(bool regular, double cm, double a, double b, Eigen::VectorXd& x);
  /// A step within kNearStep dt of dt uses the grid step's LU (refined): the round-off of
  /// t_{n+1} - t_n is a few ulp of t, 1e-12 dt and less for runs of up to 1e3 s.
  static constexpr double kNearStep = 1e-9;
  static constexpr int kRefinements = 3;
  /// Evaluate the system at t_ and set a_alg_, (M a)_n, R_n, a_eom_ from the current d_, v_.
  void restartAtCurrentState();
  /// a_eom_ <- M^-1 (F - C v - K d) with the matrices in M_, C_, K_, F_ (which must be at t_).
  /// Returns false (a_eom_ set to NaN) when M is not positive definite or a is not finite.
  bool computeEomAcceleration();
  void requireInitialized(const char* what) const;

  double dt_;
  AlphaParameters p_;
  bool acceleration_form_;
  std::string description_;

  SecondOrderSystem* system_ = nullptr;
  int n_ = 0;
  double t_ = 0;
  // n-level state. a_eom_ is the physical acceleration q''_n (in the acceleration form it is
  // part of the method's state).
  Eigen::VectorXd d_, v_, a_alg_, Ma_, R_, a_eom_;
  // (n+1)-level candidates, swapped in on success.
  Eigen::VectorXd d_new_, v_new_, a_new_, Ma_new_, R_new_;
  // Work vectors.
  Eigen::VectorXd d_pred_, v_pred_, rhs_;
  // Acceleration form: the known part of a_{n+1} and the new physical acceleration.
  Eigen::VectorXd a_known_, qdd_new_;
  // System at the last evaluation time.
  Eigen::MatrixXd M_, C_, K_, S_;
  Eigen::VectorXd F_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_M_;
  // Reuse: the version of M_, C_, K_ (-1: none kept), the kept LUs (0: the grid step, 1: the
  // last other step), the version of the LDLT of M (with its pivot check) and of the norms.
  bool reuse_;
  long version_ = -1, ldlt_version_ = -1, norms_version_ = -1;
  bool ldlt_ok_ = false;
  LuSlot lu_slot_[2];
  double norm_M_ = 0, norm_C_ = 0, norm_K_ = 0;  // infinity norms of M_, C_, K_
  Eigen::VectorXd res_, dx_;  // refinement residual and correction
  // The structured solve: the system's (null: the dense matrices), and per slot of it (0: the
  // grid step, 1: another step, 2: M) the coefficients factorized and the matrices' version.
  bool structured_;
  StructuredSolve* ss_ = nullptr;
  struct SsSlot {
    bool have = false;
    double cm = 0, a = 0, b = 0;
    long version = -1;
  };
  SsSlot ss_slot_[StructuredSolve::kSlots];
  Eigen::VectorXd mul_;  // a product of the structured solve
  IntegratorStats stats_;
};

}  // namespace flextrack::detail
