#pragma once
/// @file
/// Time integration of a linear time-varying second-order system
///   M(t) a + C(t) v + K(t) d = F(t),
/// which is the form of the reduced equation (62) once s(t) is prescribed.

#include <Eigen/Core>
#include <algorithm>
#include <memory>
#include <string>

namespace flextrack {

/// A system's matrices as a diagonal plus a low-rank part with one left factor L:
///   X(t) = diag(dX(t)) + L(t) Y_X(t)   for X = M, C, K   (L: n x r, Y_X: r x n, r << n).
/// Eq. (62) has this form in the structure's modal coordinates (the modes diagonalise the
/// structure, the wheels couple them through the n_c rows of B(s)): the integrators that can
/// use it (collocation) then spend O(n r) a stage instead of O(n^2), and O(n r^2) instead of
/// O(n^3) a factorization (Woodbury). The dense matrices are diag(dX) + L Y_X.
struct LowRankForm {
  Eigen::VectorXd dM, dC, dK;  ///< n: the diagonals
  Eigen::MatrixXd L;           ///< n x r: the shared left factor
  Eigen::MatrixXd YM, YC, YK;  ///< r x n
  Eigen::VectorXd F;           ///< n: the load
  /// Size every member (zeros).
  void resize(int n, int r);
};

/// A system's own solver for its iteration matrices S = cm M + a C + b K, for systems whose
/// structure makes that cheaper than a dense LU of n x n matrices (Eq. (62) of a train:
/// docs/theory.md, "Structured solve of the step"). The matrices are those of the last
/// evaluate(); every call must not allocate.
class StructuredSolve {
 public:
  virtual ~StructuredSolve() = default;
  /// Number of factorization slots (factor, solve).
  static constexpr int kSlots = 3;
  /// F (n) at time t, and the system's matrices at t kept inside: returns their version as
  /// SecondOrderSystem::evaluateVersioned does (the same version >= 0: the same matrices).
  virtual long evaluate(double t, Eigen::Ref<Eigen::VectorXd> F) = 0;
  /// y = cm M a + cc C v + ck K d with the matrices of the last evaluate (all n).
  virtual void multiply(double cm, const Eigen::VectorXd& a, double cc, const Eigen::VectorXd& v, double ck,
                        const Eigen::VectorXd& d, Eigen::VectorXd& y) = 0;
  /// Factor cm M + a C + b K of the last evaluate into `slot` (0 <= slot < kSlots); false when
  /// it is singular or not finite.
  virtual bool factor(int slot, double cm, double a, double b) = 0;
  /// x = S^-1 rhs by the factor in `slot` (NaN after a failed factor).
  virtual void solve(int slot, const Eigen::VectorXd& rhs, Eigen::VectorXd& x) = 0;
  /// What the solver exploits, for describe() ("arrow-structured: ...").
  virtual std::string describe() const = 0;
};

/// The system being integrated. evaluate() must not allocate (it runs per step).
class SecondOrderSystem {
 public:
  virtual ~SecondOrderSystem() = default;
  /// Number of generalized coordinates n.
  virtual int size() const = 0;
  /// Fill M, C, K (n x n) and F (n) at time t [s]. M is symmetric positive definite.
  virtual void evaluate(double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C,
                        Eigen::Ref<Eigen::MatrixXd> K, Eigen::Ref<Eigen::VectorXd> F) = 0;
  /// evaluate() for a caller that holds the M, C, K of an earlier call: returns the version of
  /// the matrices at t and fills F always, but M, C, K only when the version is negative or
  /// differs from `held`. Two calls that return the same version >= 0 give the same M, C, K
  /// (the system checks what makes them equal; nothing is assumed from the kind of run), so a
  /// caller may keep their factorizations. The default evaluates everything and returns -1
  /// (unknown: a new matrix every call). Must not allocate.
  virtual long evaluateVersioned(double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C,
                                 Eigen::Ref<Eigen::MatrixXd> K, Eigen::Ref<Eigen::VectorXd> F, long held) {
    static_cast<void>(held);
    evaluate(t, M, C, K, F);
    return -1;
  }
  /// The rank r of the system's LowRankForm, or -1 when it has none (the default). Constant
  /// over a run.
  virtual int lowRank() const { return -1; }
  /// Fill `form` (sized by the caller: form.resize(size(), lowRank())) at time t; the same
  /// system as evaluate(t) gives, to round-off. Must not allocate. The default throws
  /// std::logic_error (a system with lowRank() >= 0 overrides it).
  virtual void evaluateLowRank(double t, LowRankForm& form);
  /// The system's StructuredSolve, or null when it has none (the default): the generalized-
  /// alpha integrators then factorize the dense matrices of evaluate().
  virtual StructuredSolve* structuredSolve() { return nullptr; }
};

/// Outcome of one advance: ok, or why not (the caller stops and reports; the state is the
/// last good one).
struct StepStatus {
  bool ok = true;
  std::string message;  ///< empty when ok
  bool stopped = false;  ///< not ok because the StepListener ended the advance (not a failure)
};

class Integrator;

/// Receives the steps an integrator takes inside one advanceTo (Integrator::setStepListener):
/// how a caller sees every step of an adaptive or collocation method, not only the times it
/// asks for.
class StepListener {
 public:
  virtual ~StepListener() = default;
  /// After an accepted step that ends before the advance's target, with t(), d(), v() and a()
  /// (from the equation of motion) of `integrator` at the step's end. Return false to end the
  /// advance there (advanceTo then returns a status with `stopped` set, the state at that
  /// step). Called per step: must not allocate.
  virtual bool stepTaken(const Integrator& integrator) = 0;
};

/// Counters reported in summary.json.
struct IntegratorStats {
  long steps = 0;            ///< accepted steps
  long rejected = 0;         ///< rejected steps (adaptive only)
  long evaluations = 0;      ///< evaluations of M, C, K (calls of SecondOrderSystem::evaluate)
  long factorizations = 0;   ///< dense LU/LDLT factorizations
  /// Calls that evaluated F only, the system's M, C, K unchanged (evaluateVersioned).
  long load_evaluations = 0;
  long iterations = 0;       ///< stage-equation iterations (collocation: simplified Newton)
  double h_min = 0;          ///< shortest accepted step [s] (0 before the first)
  double h_max = 0;          ///< longest accepted step [s]: the step that limits the accuracy
  /// An accepted step of length h.
  void countStep(double h) {
    h_min = steps == 0 ? h : std::min(h_min, h);
    h_max = std::max(h_max, h);
    ++steps;
  }
};

/// RungeKutta: GSL rkf45; RungeKutta8: GSL rk8pd (Prince-Dormand 8(9), for tight tolerances on
/// the smooth reduced ODE); Bdf: GSL msbdf; Gauss, Radau: fixed-step implicit collocation
/// Runge-Kutta (Gauss-Legendre, order 2s, A-stable; Radau IIA, order 2s-1, L-stable) with
/// IntegratorOptions::stages stages: high order at any step, whatever the highest mode kept.
/// ModalExact: exact for constant diagonal M, C, K (uncoupled modes, moving forces) under a load
/// that is a cubic polynomial in t within each step (moving forces at constant speed between
/// switch points); dt is the longest step.
enum class IntegratorKind { GeneralizedAlpha, Newmark, RungeKutta, Bdf, RungeKutta8, Gauss, Radau, ModalExact };

/// Options for makeIntegrator. Fixed-step methods use dt; adaptive ones use rtol/atol and dt as
/// the initial step: Runge-Kutta (both orders), |err_i| <= atol + rtol |y_i| on y = [d; v]; BDF, the same
/// with atol omega_j on the velocity of coordinate j (omega_j^2 = K_jj / M_jj), so that atol is
/// a displacement tolerance in every coordinate.
struct IntegratorOptions {
  IntegratorKind kind = IntegratorKind::GeneralizedAlpha;
  double dt = 1e-3;          ///< step [s] (fixed) or first trial step (adaptive)
  double rho_inf = 0.9;      ///< generalized-alpha spectral radius at infinity, in [0, 1]
  double beta = 0.25;        ///< Newmark beta
  double gamma = 0.5;        ///< Newmark gamma
  double rtol = 1e-8;        ///< adaptive relative tolerance
  double atol = 1e-10;       ///< adaptive absolute tolerance
  long max_steps = 100000000;  ///< adaptive: per advanceTo call
  int stages = 3;            ///< Gauss / Radau: stages s in 1..5 (order 2s / 2s-1)
  /// Gauss / Radau: use the system's LowRankForm when it has one of rank r <= n / 3 (else the
  /// dense matrices). false: always the dense ones (the reference the low-rank path is tested
  /// against).
  bool low_rank = true;
  /// Generalized-alpha/Newmark with a time-varying M. false: the force-interpolated form
  /// (1-alpha_m)(M a)_{n+1} + alpha_m (M a)_n + (1-alpha_f) R_{n+1} + alpha_f R_n = 0, which is
  /// only first order when M varies and alpha_m != alpha_f. true: the form of Arnold & Bruls
  /// (2007), equation of motion at t_{n+1} and interpolated accelerations, second order also
  /// for a time-varying M. Both are the same method when M is constant.
  bool alpha_acceleration_form = true;  // M0(s) varies along the track: second order needs this form
  /// Generalized-alpha/Newmark: keep M, C, K and their factorizations while the system reports
  /// the same matrix version (SecondOrderSystem::evaluateVersioned), one factorization of the
  /// iteration matrix per version and step size. false: evaluate and factorize every step (the
  /// reference the reuse is tested against; the same history to the bit).
  bool reuse_factorizations = true;
  /// Generalized-alpha/Newmark in the acceleration form: use the system's StructuredSolve when
  /// it has one (SecondOrderSystem::structuredSolve) instead of dense n x n matrices. false:
  /// always the dense ones (the reference the structured path is tested against).
  bool structured_solve = true;
};

/// A time stepper for SecondOrderSystem. Usage: initialize, then advanceTo(t_out) for
/// increasing output times; reset() after an impulsive velocity update.
class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Bind the system and the initial state; computes the initial acceleration from the
  /// equation of motion. @throws std::invalid_argument on size mismatch or non-finite values.
  virtual void initialize(SecondOrderSystem& system, double t0, const Eigen::VectorXd& d0,
                          const Eigen::VectorXd& v0) = 0;
  /// Advance to exactly t_target (> t()). Fixed-step methods take steps of dt, the last one
  /// shortened to land on t_target. On failure the state is left at the last good step.
  virtual StepStatus advanceTo(double t_target) = 0;
  /// Replace the state at the current time (after an impulse), recompute the acceleration.
  virtual void reset(const Eigen::VectorXd& d, const Eigen::VectorXd& v) = 0;
  virtual double t() const = 0;
  virtual const Eigen::VectorXd& d() const = 0;
  virtual const Eigen::VectorXd& v() const = 0;
  /// Acceleration satisfying the equation of motion at t() (not the method's internal a).
  virtual const Eigen::VectorXd& a() const = 0;
  virtual const IntegratorStats& stats() const = 0;
  /// Method name with its parameters, for summaries ("generalized-alpha rho_inf=0.9").
  virtual std::string describe() const = 0;
  /// The stages of the last accepted step that lie before its end (collocation: the s stages,
  /// or s - 1 for Radau IIA, whose last stage is the step's end); 0 for the other methods, and
  /// after initialize() or reset() until the next step.
  virtual int interiorStages() const { return 0; }
  /// Interior stage i of the last step: its time [s], and its state into d, v, a (sized by the
  /// caller, n): the stage's acceleration satisfies the equation of motion at the stage's
  /// displacement and velocity (to the stage iteration's tolerance). Must not allocate.
  /// @throws std::out_of_range unless 0 <= i < interiorStages().
  virtual double interiorStage(int i, Eigen::VectorXd& d, Eigen::VectorXd& v, Eigen::VectorXd& a) const;
  /// Hand every accepted step of advanceTo that ends before its target to `listener` (null:
  /// none, the default). The step that lands on the target is not handed over: the caller has
  /// it when advanceTo returns. With a listener each such step also computes a() (one more
  /// evaluation and factorization of M a step where the method does not have it anyway).
  void setStepListener(StepListener* listener) { listener_ = listener; }

 protected:
  bool listening() const { return listener_ != nullptr; }
  /// The listener's verdict on the step just taken (a() already at its end).
  bool stepTaken() { return listener_ == nullptr || listener_->stepTaken(*this); }

 private:
  StepListener* listener_ = nullptr;
};

/// @throws std::invalid_argument on out-of-range options (dt <= 0, rho_inf outside [0,1], ...).
std::unique_ptr<Integrator> makeIntegrator(const IntegratorOptions& options);

}  // namespace flextrack
