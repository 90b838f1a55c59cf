#pragma once
/// @file
/// Private header: the exact integrator of uncoupled modes under a load that is a cubic
/// polynomial in t within each step, behind makeIntegrator() (IntegratorKind::ModalExact).

#include <Eigen/Core>
#include <string>

#include "flextrack/integrators/integrator.hpp"

namespace flextrack::detail {

/// The cubic through g0..g3 at u = 0, 1, 2, 3 (Newton's forward differences), as coefficients
/// of u^0..u^3 in a[0..3].
void cubicThrough(double g0, double g1, double g2, double g3, double a[4]);

/// One mode m q'' + c q' + k q = f(tau), f = sum_j F[j] (tau/h)^j (j <= 3), 0 <= c^2 < 4 m k,
/// from (q, w = q') at tau = 0 to tau = h > 0, in place: exact to round-off (the closed form
/// of the damped oscillator under a cubic load, or its Taylor series where omega h <= 1).
void modeStep(double m, double c, double k, double h, const double F[4], double& q, double& w);

/// Exact integration of M a + C v + K d = F(t) for constant diagonal M, C, K (the structure's
/// modes under moving forces: every mode an SDOF m q'' + c q' + k q = f(t), 0 <= zeta < 1,
/// omega > 0) and a load that is a cubic polynomial in t within each step. Moving forces at
/// constant speed give such a load between two switch points (an axle entering, leaving or
/// crossing an element boundary: the Hermite shape functions are cubics in s, s linear in t),
/// and the stepper ends every step at those points (docs/theory.md, "The exact moving-force
/// integrator").
///
/// A step of length h: F is sampled at t_n + {0, 1/3, 2/3, 1} h and interpolated by the cubic
/// f(tau) = f0 + f1 tau + f2 tau^2 + f3 tau^3 (exact for a cubic); a fifth sample at t_n + h/2
/// checks that the load is that cubic (else the step fails with a message). The response is
/// q = q_p + q_h with the cubic particular solution q_p (coefficients from k p3 = f3,
/// k p2 + 3 c p3 = f2, k p1 + 2 c p2 + 6 m p3 = f1, k p0 + c p1 + 2 m p2 = f0) and the free
/// damped oscillation q_h that matches q(0), q'(0): exact to round-off at any h, so dt only
/// bounds the step (an advance of the output interval is one step unless dt is shorter).
///
/// initialize() refuses (std::invalid_argument) a system whose matrices are not constant
/// (SecondOrderSystem::evaluateVersioned returns a negative or changing version) or not
/// diagonal, or a mode with zeta >= 1 or omega = 0.
class ModalExactIntegrator final : public Integrator {
 public:
  /// @param dt the longest step [s], > 0.
  explicit ModalExactIntegrator(double dt);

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
  /// The diagonals of M, C, K (after initialize()).
  const Eigen::VectorXd& massDiagonal() const { return m_; }
  const Eigen::VectorXd& dampingDiagonal() const { return c_; }
  const Eigen::VectorXd& stiffnessDiagonal() const { return k_; }

 private:
  /// F at t into `f` (the matrices must keep their version); false when they did not.
  bool load(double t, Eigen::Ref<Eigen::VectorXd> f);
  /// One exact step to t_next; false (state untouched, message_ set) when the load is not a
  /// cubic in the step or not finite.
  bool step(double t_next);
  /// a_ = M^-1 (F - C v - K d) with F_ at t_.
  void accelerationFromLoad();

  double dt_;
  SecondOrderSystem* system_ = nullptr;
  int n_ = 0;
  double t_ = 0;
  long version_ = -1;
  Eigen::VectorXd d_, v_, a_;
  Eigen::VectorXd m_, c_, k_;  ///< the diagonals of M, C, K
  Eigen::MatrixXd M_, C_, K_;  ///< scratch for the system's matrices
  Eigen::MatrixXd Fs_;         ///< n x 5: F at tau = 0, h/3, 2h/3, h, h/2
  Eigen::VectorXd F_;          ///< F at t_
  std::string message_;
  IntegratorStats stats_;
};

}  // namespace flextrack::detail
