#pragma once
/// @file
/// Private header: the implicit collocation Runge-Kutta integrator (Gauss-Legendre, Radau IIA)
/// behind makeIntegrator().

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <complex>
#include <string>
#include <vector>

#include "integrators/collocation_tableau.hpp"
#include "flextrack/integrators/integrator.hpp"
#include "linalg/woodbury.hpp"

namespace flextrack::detail {

/// Fixed-step s-stage collocation Runge-Kutta method for M(t) a + C(t) v + K(t) d = F(t), in
/// Nystrom form with the stage accelerations A_j as unknowns (docs/theory.md, "Collocation
/// integrators"):
///   V_i = v0 + h sum_j a_ij A_j,   D_i = d0 + h c_i v0 + h^2 sum_j (a^2)_ij A_j,
///   M_i A_i + C_i V_i + K_i D_i = F_i   (M_i = M(t0 + c_i h), ...),
///   v1 = v0 + h sum_j b_j A_j,     d1 = d0 + h v0 + h^2 sum_j (b^T a)_j A_j.
/// This is the collocation method applied to y' = [v; a] with the stage values eliminated, so
/// it keeps the order (Gauss 2s, Radau IIA 2s - 1) and the A-stability (Gauss: |R| = 1 on the
/// imaginary axis, no numerical damping; Radau IIA: L-stable) of the first-order method.
///
/// The stage equations are linear; they are solved by a simplified Newton iteration on the
/// true residuals with a frozen iteration matrix I (x) Mf + h a (x) Cf + h^2 a^2 (x) Kf, where
/// Mf = sum_i b_i M_i (and Cf, Kf alike) are the step's averages. With a = T Lambda T^-1 that
/// matrix is block diagonal in W = (T^-1 (x) I) A: s systems Mf + h lambda_k Cf + h^2 lambda_k^2 Kf
/// of size n, one real LU per real eigenvalue and one complex LU per conjugate pair (Hairer &
/// Wanner, Solving ODEs II, Section IV.8, the RADAU5 implementation). The factors are kept for
/// the next steps: they are refreshed only when the step changes (two sets are kept, so that the
/// short steps that end on a switch point do not evict the regular one) or when the iteration
/// contracted by less than kRefreshContraction per iteration (the coefficients moved). The
/// iteration stops when the predicted remaining change of the stages' velocities and
/// displacements is below 1e-13 of the largest seen in the run (round-off).
///
/// advanceTo(t) splits [t(), t] into equal steps no longer than dt (so one advance uses one
/// step size); a step whose iteration does not converge even with fresh factors is taken as two
/// halves (recursively, at most 8 times; counted in IntegratorStats::rejected).
///
/// Low-rank path: when the system has a LowRankForm of rank r <= n / 3 (Eq. 62 in modal
/// coordinates: r = n_c + m2) and IntegratorOptions::low_rank is set, the stages are evaluated
/// in that form, the residuals cost O(n r) (diagonals times the stages plus L (Y_M A + Y_C V +
/// Y_K D)), and the iteration matrices are those of the stage nearest the step's middle,
/// diag(dM + x dC + x^2 dK) + L (Y_M + x Y_C + x^2 Y_K), solved by Woodbury (woodbury.hpp):
/// O(n r^2) to factor, O(n r) to solve, where the dense path spends O(n^3) and O(n^2). The
/// residuals are the true ones either way, so the converged stages are the same to the
/// iteration's tolerance; only the iteration matrix differs (one stage's instead of the
/// b-average, an O(h) difference that the simplified Newton iteration absorbs).
///
/// a() is the acceleration from the equation of motion at t(). Gauss: one extra evaluation and
/// an LDLT of M at the end of each advanceTo and of each step handed to a StepListener (Gauss
/// has no node at the step's end). Radau IIA: its last stage, whose node is the step's end
/// and whose stage equation is the equation of motion there (stiffly accurate), solved to the
/// iteration's tolerance; after initialize() and reset() the equation of motion. Every buffer
/// is sized in initialize(): a step does not allocate.
class CollocationIntegrator final : public Integrator {
 public:
  /// @param family Gauss or Radau IIA; @param stages 1..5; @param dt the largest step [s] > 0.
  CollocationIntegrator(CollocationFamily family, int stages, double dt, bool low_rank = true);
  /// true after initialize() when the steps use the system's LowRankForm.
  bool lowRankPath() const { return lr_; }

  void initialize(SecondOrderSystem& system, double t0, const Eigen::VectorXd& d0,
                  const Eigen::VectorXd& v0) override;
  StepStatus advanceTo(double t_target) override;
  void reset(const Eigen::VectorXd& d, const Eigen::VectorXd& v) override;
  double t() const override { return t_; }
  const Eigen::VectorXd& d() const override { return d_; }
  const Eigen::VectorXd& v() const override { return v_; }
  const Eigen::VectorXd& a() const override { return a_; }
  const IntegratorStats& stats() const override { return stats_; }
  int interiorStages() const override { return stages_valid_ ? interior_ : 0; }
  double interiorStage(int i, Eigen::VectorXd& d, Eigen::VectorXd& v, Eigen::VectorXd& a) const override;
  std::string describe() const override;

  /// Contraction per iteration above which the factors are refreshed before the next step.
  static constexpr double kRefreshContraction = 0.3;
  /// Iterations allowed per step before it counts as not converging.
  static constexpr int kMaxIterations = 30;
  /// Halvings of a step whose iteration does not converge (IntegratorStats::rejected counts them).
  static constexpr int kMaxHalvings = 8;

 private:
  /// The factorized iteration matrices for one step size.
  struct Factors {
    double h = 0;
    bool valid = false;
    bool stale = false;  // the last step with these factors contracted too slowly
    long used = 0;       // step counter at the last use (least recently used is replaced)
    std::vector<Eigen::PartialPivLU<Eigen::MatrixXd>> real;     // per real eigenvalue
    std::vector<Eigen::PartialPivLU<Eigen::MatrixXcd>> complex;  // per conjugate pair
    std::vector<WoodburyFactor<double>> real_lr;                  // the same, low-rank path
    std::vector<WoodburyFactor<std::complex<double>>> complex_lr;
  };
  enum class Outcome { Converged, Slow, Failed };

  bool step(double h, double t_next);
  /// step() to t_next, or two halves of it (recursively) when its iteration does not converge.
  bool stepOrHalve(double t_next, int depth);
  /// The factors for step h: a kept set when one matches, else the least recently used set
  /// refactorized from the stage matrices of the current step.
  Factors& factorsFor(double h, bool& refactored);
  void factorize(Factors& f, double h);
  void factorizeLowRank(Factors& f, double h);
  /// The system at the step's stages (dense matrices or low-rank forms).
  void evaluateStages(double h, double t_next);
  void residualLowRank(int i);
  /// The simplified Newton iteration from the guess in A_; sets contraction_.
  Outcome iterate(Factors& f, double h);
  void residualAndStages(double h);
  /// V_ and D_ from A_ and the step's start (d_, v_).
  void stageStates(double h);
  void initialGuess(double h);
  /// a_ from the equation of motion at t_ (evaluate + LDLT of M). false when not finite.
  bool eomAcceleration();
  /// a_ at the end of the step just taken: Radau IIA's last stage acceleration, else
  /// eomAcceleration().
  bool endAcceleration();
  void requireInitialized(const char* what) const;

  CollocationTableau tab_;
  double dt_;
  bool allow_lr_ = true;
  bool lr_ = false;           // the low-rank path is in use
  int r_ = 0;                 // its rank
  int mid_ = 0;               // the stage whose form builds the iteration matrices
  std::vector<LowRankForm> forms_;  // per stage (low-rank path)
  LowRankForm form_t_;        // at t() for a()
  WoodburyFactor<double> wb_M_;  // M at t() (low-rank a())
  Eigen::VectorXd zr_;        // r scratch
  Eigen::VectorXd dk_;        // n scratch: a diagonal of an iteration matrix
  Eigen::VectorXcd dkc_;
  Eigen::MatrixXd Yk_;        // r x n scratch
  Eigen::MatrixXcd Ykc_;
  SecondOrderSystem* system_ = nullptr;
  int n_ = 0;
  double t_ = 0;
  Eigen::VectorXd d_, v_, a_, d_new_, v_new_;
  // Stage matrices at t0 + c_i h, and F (n x s).
  std::vector<Eigen::MatrixXd> Ms_, Cs_, Ks_;
  Eigen::MatrixXd Fs_;
  // Stage unknowns and work (n x s): accelerations, velocities, displacements, residuals.
  Eigen::MatrixXd A_, V_, D_, R_, dA_, A_guess_, A_prev_;
  int interior_ = 0;           // stages with c_i < 1 (those before the step's end)
  bool stages_valid_ = false;  // V_, D_, A_ are the last accepted step's stages
  double step_t0_ = 0;         // that step's start
  double h_prev_ = 0;
  bool have_prev_ = false;
  double t_target_ = 0;   // the current advance's target (its inner steps go to the listener)
  bool stopped_ = false;  // the listener ended the current advance
  // Iteration matrices.
  Eigen::MatrixXd Mf_, Cf_, Kf_, P_;
  Eigen::MatrixXcd Pc_;
  Eigen::VectorXd g_, w_;
  Eigen::VectorXcd gc_, wc_;
  Factors factors_[2];
  double contraction_ = 0;
  // Largest |v| and |d| of the stages so far, and the largest load per unit mass |F_j| / M_jj
  // of the stages so far: the scales of the iteration's stopping test (iterate).
  double v_scale_ = 0, d_scale_ = 0, a_scale_ = 0;
  Eigen::MatrixXd M_, C_, K_;  // for a() (Gauss)
  Eigen::VectorXd F_, rhs_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_M_;
  IntegratorStats stats_;
};

}  // namespace flextrack::detail
