#include "integrators/generalized_alpha.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "integrators/integrator_detail.hpp"

namespace flextrack::detail {

AlphaParameters chungHulbertParameters(double rho_inf) {
  AlphaParameters p;
  p.alpha_m = (2 * rho_inf - 1) / (rho_inf + 1);  // optimal high-frequency dissipation
  p.alpha_f = rho_inf / (rho_inf + 1);            // for the given rho_inf
  p.gamma = 0.5 - p.alpha_m + p.alpha_f;          // second-order accuracy
  p.beta = 0.25 * (1 - p.alpha_m + p.alpha_f) * (1 - p.alpha_m + p.alpha_f);  // unconditional stability, merged principal roots at infinity
  return p;
}

GeneralizedAlphaIntegrator::GeneralizedAlphaIntegrator(double dt, const AlphaParameters& parameters,
                                                       bool acceleration_form,
                                                       std::string description, bool reuse, bool structured)
    : dt_(dt),
      p_(parameters),
      acceleration_form_(acceleration_form),
      description_(std::move(description)),
      reuse_(reuse),
      structured_(structured) {}

std::string GeneralizedAlphaIntegrator::describe() const {
  return ss_ != nullptr ? description_ + ", " + ss_->describe() : description_;
}

void GeneralizedAlphaIntegrator::requireInitialized(const char* what) const {
  if (system_ == nullptr) {
    throw std::logic_error(std::string("GeneralizedAlphaIntegrator::") + what +
                           ": called before initialize()");
  }
}

void GeneralizedAlphaIntegrator::initialize(SecondOrderSystem& system, double t0,
                                            const Eigen::VectorXd& d0,
                                            const Eigen::VectorXd& v0) {
  const int n = system.size();
  if (n <= 0) {
    throw std::invalid_argument("GeneralizedAlphaIntegrator::initialize: system size must be > 0, got " +
                                std::to_string(n));
  }
  if (!std::isfinite(t0)) {
    throw std::invalid_argument("GeneralizedAlphaIntegrator::initialize: t0 must be finite, got " +
                                formatDouble(t0));
  }
  checkState(n, d0, v0, "GeneralizedAlphaIntegrator::initialize");
  system_ = nullptr;  // not usable until the initial acceleration exists
  SecondOrderSystem* const bound = &system;
  n_ = n;
  t_ = t0;
  // Size every buffer once; step() only reuses them.
  for (Eigen::VectorXd* x : {&d_, &v_, &a_alg_, &Ma_, &R_, &a_eom_, &d_new_, &v_new_, &a_new_,
                             &Ma_new_, &R_new_, &d_pred_, &v_pred_, &rhs_, &a_known_, &qdd_new_, &F_}) {
    x->setZero(n);
  }
  for (Eigen::MatrixXd* A : {&M_, &C_, &K_, &S_}) A->setZero(n, n);
  res_.setZero(n);
  dx_.setZero(n);
  mul_.setZero(n);
  // The structured solve replaces the dense matrices in the acceleration form (the force
  // form needs (M a)_n, which the dense M gives).
  ss_ = structured_ && acceleration_form_ ? system.structuredSolve() : nullptr;
  for (SsSlot& slot : ss_slot_) slot = SsSlot{};
  for (LuSlot& slot : lu_slot_) slot = LuSlot{SmallLU(n)};
  ldlt_M_ = Eigen::LDLT<Eigen::MatrixXd>(n);
  version_ = ldlt_version_ = norms_version_ = -1;
  stats_ = IntegratorStats{};
  d_ = d0;
  v_ = v0;
  system_ = bound;
  try {
    restartAtCurrentState();
  } catch (...) {
    system_ = nullptr;
    throw;
  }
}

void GeneralizedAlphaIntegrator::reset(const Eigen::VectorXd& d, const Eigen::VectorXd& v) {
  requireInitialized("reset");
  checkState(n_, d, v, "GeneralizedAlphaIntegrator::reset");
  // Keep the old state in the candidate buffers: a reset that cannot form an acceleration
  // (M(t) not positive definite) throws and leaves d, v, a as they were. restartAtCurrentState
  // throws before it touches the method's history (a_alg_, Ma_, R_).
  d_new_ = d_;
  v_new_ = v_;
  a_new_ = a_eom_;
  d_ = d;
  v_ = v;
  try {
    restartAtCurrentState();
  } catch (...) {
    d_.swap(d_new_);
    v_.swap(v_new_);
    a_eom_.swap(a_new_);
    throw;
  }
}

void GeneralizedAlphaIntegrator::evaluateAt(double t) {
  if (ss_ != nullptr) {
    const long held = version_;
    version_ = ss_->evaluate(t, F_);
    if (!reuse_) version_ = -1;
    if (version_ >= 0 && version_ == held) ++stats_.load_evaluations;
    else ++stats_.evaluations;
    return;
  }
  if (!reuse_) {
    system_->evaluate(t, M_, C_, K_, F_);
    ++stats_.evaluations;
    return;
  }
  const long held = version_;
  version_ = system_->evaluateVersioned(t, M_, C_, K_, F_, held);
  if (version_ >= 0 && version_ == held) ++stats_.load_evaluations;
  else ++stats_.evaluations;
}

// S x = rhs_ for S = cm M_ + a C_ + b K_ (cm, a, b: the scheme's coefficients of the step).
// With the matrices' version unchanged, the kept LU of the step that had these coefficients is
// used: the same bits as factorizing S again. The grid steps' h differ from dt by the round-off
// of t_{n+1} - t_n, so their S differs from the kept one by a relative few ulp: the kept LU
// then solves with iterative refinement, x <- x + S_kept^-1 (rhs - S x), to the backward error
// of a direct solve (convergence checked; else S is factorized). A step of another length
// (the shortened step before an event) is kept in a second slot.
void GeneralizedAlphaIntegrator::solveIteration(double h, double cm, double a, double b, Eigen::VectorXd& x) {
  const bool regular = std::abs(h - dt_) <= kNearStep * dt_;
  if (ss_ != nullptr) {
    solveStructured(regular, cm, a, b, x);
    return;
  }
  LuSlot& slot = regular ? lu_slot_[0] : lu_slot_[1];
  if (version_ >= 0 && slot.version == version_) {
    if (slot.cm == cm && slot.a == a && slot.b == b) {
      x = slot.lu.solve(rhs_);
      return;
    }
    if (regular && refine(slot, cm, a, b, x)) return;
  }
  S_ = cm * M_ + a * C_ + b * K_;
  slot.lu.factor(S_);
  ++stats_.factorizations;
  slot.version = version_;
  slot.cm = cm;
  slot.a = a;
  slot.b = b;
  x = slot.lu.solve(rhs_);
}

// The structured solve of S x = rhs_ (StructuredSolve). A grid step factors S at the
// coefficients of the run's first grid step, whatever the round-off of its own h (a few ulp
// of t), so that the system's constant blocks are factorized once per run; one correction
// x <- x + S_kept^-1 (rhs - S x) with the step's own S then leaves an error of
// ||S_kept^-1 (S - S_kept)||^2 relative: S - S_kept = delta_a C + delta_b K with
// |delta_a / a|, |delta_b / b| <= 2 kNearStep (+ round-off), and ||S_kept^-1 (a C + b K)|| <= 1
// in the energy norm for M, C, K symmetric positive semi-definite, so below (4e-9)^2 = 1.6e-17,
// under the round-off of the solve itself. Other steps (the shortened step before an event)
// and the acceleration of the equation of motion factor at their own coefficients.
void GeneralizedAlphaIntegrator::solveStructured(bool regular, double cm, double a, double b, Eigen::VectorXd& x) {
  const int index = regular ? 0 : 1;
  SsSlot& slot = ss_slot_[index];
  const bool same = slot.cm == cm && slot.a == a && slot.b == b;
  if (!slot.have || (!regular && !same)) {
    slot.have = true;
    slot.cm = cm;
    slot.a = a;
    slot.b = b;
    slot.version = -1;
  }
  if (version_ < 0 || slot.version != version_) {
    ss_->factor(index, slot.cm, slot.a, slot.b);
    ++stats_.factorizations;
    slot.version = version_;
  }
  ss_->solve(index, rhs_, x);
  if (slot.cm == cm && slot.a == a && slot.b == b) return;
  ss_->multiply(cm, x, a, x, b, x, mul_);  // r = rhs - S x
  res_ = rhs_ - mul_;
  ss_->solve(index, res_, dx_);
  x += dx_;
}

bool GeneralizedAlphaIntegrator::refine(const LuSlot& slot, double cm, double a, double b, Eigen::VectorXd& x) {
  if (norms_version_ != version_) {
    auto infNorm = [](const Eigen::MatrixXd& X) {  // max row sum of |X|, without a temporary
      double r = 0;
      for (Eigen::Index i = 0; i < X.rows(); ++i) {
        double row = 0;
        for (Eigen::Index j = 0; j < X.cols(); ++j) row += std::abs(X(i, j));
        r = std::max(r, row);
      }
      return r;
    };
    norm_M_ = infNorm(M_);
    norm_C_ = infNorm(C_);
    norm_K_ = infNorm(K_);
    norms_version_ = version_;
  }
  const double norm_S = std::abs(cm) * norm_M_ + std::abs(a) * norm_C_ + std::abs(b) * norm_K_;
  const double eps = std::numeric_limits<double>::epsilon();
  x = slot.lu.solve(rhs_);
  for (int it = 0; it < kRefinements; ++it) {
    res_ = rhs_;  // r = rhs - S x, S = cm M + a C + b K
    res_.noalias() -= (cm * M_) * x;
    res_.noalias() -= (a * C_) * x;
    res_.noalias() -= (b * K_) * x;
    // The backward error a direct LU solve reaches (n eps |S| |x|, with the residual's own
    // rounding of the same size and the right-hand side's).
    const double tol = 4 * n_ * eps * (norm_S * x.lpNorm<Eigen::Infinity>() + rhs_.lpNorm<Eigen::Infinity>());
    if (res_.lpNorm<Eigen::Infinity>() <= tol) return true;
    dx_ = slot.lu.solve(res_);
    x += dx_;
  }
  return false;
}

bool GeneralizedAlphaIntegrator::computeEomAcceleration() {
  if (ss_ != nullptr) {
    SsSlot& slot = ss_slot_[2];  // M itself: cm = 1, a = b = 0
    if (version_ < 0 || slot.version != version_) {
      ldlt_ok_ = ss_->factor(2, 1.0, 0.0, 0.0);
      ++stats_.factorizations;
      slot.version = version_;
    }
    if (!ldlt_ok_) {
      a_eom_.setConstant(std::numeric_limits<double>::quiet_NaN());
      return false;
    }
    ss_->multiply(0.0, v_, 1.0, v_, 1.0, d_, mul_);
    rhs_ = F_ - mul_;
    ss_->solve(2, rhs_, a_eom_);  // a = M^-1 (F - C v - K d)
    return a_eom_.allFinite();
  }
  if (version_ < 0 || ldlt_version_ != version_) {
    ldlt_M_.compute(M_);
    ++stats_.factorizations;
    // Eigen's LDLT solves singular systems by a pseudo-inverse of D; M must be positive
    // definite, so every pivot must be > 0.
    ldlt_ok_ = ldlt_M_.info() == Eigen::Success && (ldlt_M_.vectorD().array() > 0).all();
    ldlt_version_ = version_;
  }
  if (!ldlt_ok_) {
    a_eom_.setConstant(std::numeric_limits<double>::quiet_NaN());
    return false;
  }
  rhs_ = F_;
  rhs_.noalias() -= C_ * v_;
  rhs_.noalias() -= K_ * d_;
  a_eom_ = ldlt_M_.solve(rhs_);  // a = M^-1 (F - C v - K d)
  return a_eom_.allFinite();
}

void GeneralizedAlphaIntegrator::restartAtCurrentState() {
  evaluateAt(t_);
  if (!computeEomAcceleration()) {
    throw std::invalid_argument("GeneralizedAlphaIntegrator: the initial acceleration at t=" +
                                formatDouble(t_) +
                                " is not finite (expected M symmetric positive definite and "
                                "finite M, C, K, F)");
  }
  // A consistent start: the algorithmic acceleration equals the physical one, and
  // (M a)_0 + R_0 = 0 holds to round-off.
  a_alg_ = a_eom_;
  if (ss_ != nullptr) return;   // the acceleration form: no (M a)_n, R_n
  Ma_.noalias() = M_ * a_alg_;  // (M a)_n
  R_ = -F_;
  R_.noalias() += C_ * v_;      // R_n = C v_n + K d_n - F_n
  R_.noalias() += K_ * d_;
}

void GeneralizedAlphaIntegrator::stepForceForm(double h) {
  const double am = p_.alpha_m, af = p_.alpha_f, beta = p_.beta, gamma = p_.gamma;
  d_pred_ = d_ + h * v_ + (h * h * (0.5 - beta)) * a_alg_;  // d~ = d_n + h v_n + h^2 (1/2-beta) a_n
  v_pred_ = v_ + (h * (1 - gamma)) * a_alg_;                // v~ = v_n + h (1-gamma) a_n

  // S = (1-alpha_m) M_{n+1} + (1-alpha_f) (gamma h C_{n+1} + beta h^2 K_{n+1})

  // rhs = -alpha_m (M a)_n - alpha_f R_n - (1-alpha_f) (C v~ + K d~ - F)_{n+1}
  rhs_ = (-am) * Ma_ - af * R_ + (1 - af) * F_;
  rhs_.noalias() -= ((1 - af) * C_) * v_pred_;
  rhs_.noalias() -= ((1 - af) * K_) * d_pred_;

  solveIteration(h, 1 - am, (1 - af) * gamma * h, (1 - af) * beta * h * h, a_new_);  // S a_{n+1} = rhs
  d_new_ = d_pred_ + (beta * h * h) * a_new_;  // d_{n+1} = d~ + beta h^2 a_{n+1}
  v_new_ = v_pred_ + (gamma * h) * a_new_;     // v_{n+1} = v~ + gamma h a_{n+1}
}

void GeneralizedAlphaIntegrator::stepAccelerationForm(double h) {
  const double am = p_.alpha_m, af = p_.alpha_f, beta = p_.beta, gamma = p_.gamma;
  const double c = (1 - af) / (1 - am);  // a_{n+1} = a_known + c q''_{n+1}
  a_known_ = (af / (1 - am)) * a_eom_ - (am / (1 - am)) * a_alg_;  // (alpha_f q''_n - alpha_m a_n)/(1-alpha_m)
  // d^ = d_n + h v_n + h^2 ((1/2-beta) a_n + beta a_known), v^ = v_n + h ((1-gamma) a_n + gamma a_known)
  d_pred_ = d_ + h * v_ + (h * h * (0.5 - beta)) * a_alg_ + (h * h * beta) * a_known_;
  v_pred_ = v_ + (h * (1 - gamma)) * a_alg_ + (h * gamma) * a_known_;

  // S = M_{n+1} + c (gamma h C_{n+1} + beta h^2 K_{n+1})
  if (ss_ != nullptr) {
    ss_->multiply(0.0, v_pred_, 1.0, v_pred_, 1.0, d_pred_, mul_);
    rhs_ = F_ - mul_;  // rhs = F_{n+1} - C_{n+1} v^ - K_{n+1} d^
  } else {
    rhs_ = F_;  // rhs = F_{n+1} - C_{n+1} v^ - K_{n+1} d^
    rhs_.noalias() -= C_ * v_pred_;
    rhs_.noalias() -= K_ * d_pred_;
  }

  solveIteration(h, 1.0, c * gamma * h, c * beta * h * h, qdd_new_);  // S q''_{n+1} = rhs
  d_new_ = d_pred_ + (c * beta * h * h) * qdd_new_;  // d_{n+1} = d^ + c beta h^2 q''_{n+1}
  v_new_ = v_pred_ + (c * gamma * h) * qdd_new_;     // v_{n+1} = v^ + c gamma h q''_{n+1}
  a_new_ = a_known_ + c * qdd_new_;                  // a_{n+1} = a_known + c q''_{n+1}
}

bool GeneralizedAlphaIntegrator::step(double h, double t_next) {
  evaluateAt(t_next);  // M, C, K, F at t_{n+1}
  if (acceleration_form_) {
    stepAccelerationForm(h);
    if (!qdd_new_.allFinite()) return false;
  } else {
    stepForceForm(h);
  }
  if (!d_new_.allFinite() || !v_new_.allFinite() || !a_new_.allFinite()) return false;

  if (acceleration_form_) {
    a_eom_.swap(qdd_new_);
  } else {
    Ma_new_.noalias() = M_ * a_new_;  // (M a)_{n+1}
    R_new_ = -F_;                     // R_{n+1} = C v_{n+1} + K d_{n+1} - F_{n+1}
    R_new_.noalias() += C_ * v_new_;
    R_new_.noalias() += K_ * d_new_;
    Ma_.swap(Ma_new_);
    R_.swap(R_new_);
  }
  // Swapping Eigen vectors swaps their data pointers: no copy, no allocation.
  d_.swap(d_new_);
  v_.swap(v_new_);
  a_alg_.swap(a_new_);
  stats_.countStep(t_next - t_);
  t_ = t_next;
  return true;
}

StepStatus GeneralizedAlphaIntegrator::advanceTo(double t_target) {
  requireInitialized("advanceTo");
  checkTarget(t_, t_target, "GeneralizedAlphaIntegrator::advanceTo");
  if (t_target == t_) return {};
  // Step k ends at t_start + k dt (not at an accumulated sum of dt, which drifts by an ulp
  // of t per step); the last one is shortened to land on t_target. A remainder below 1e-9 dt
  // is merged into the previous step rather than taken as a sliver step.
  const double t_start = t_;
  const double span = t_target - t_start;
  const double n_steps = std::max(1.0, std::ceil(span / dt_ - kSliverFraction));
  bool stepped = false;
  for (double k = 1; k <= n_steps; ++k) {
    const double t_next = k == n_steps ? t_target : t_start + k * dt_;
    const double h = t_next - t_;
    if (!step(h, t_next)) {
      StepStatus status{false, "generalized-alpha: non-finite state at t=" + formatDouble(t_next) +
                                   ", step " + std::to_string(stats_.steps + 1) +
                                   " (h=" + formatDouble(h) + " from t=" + formatDouble(t_) +
                                   "); the state is left at the last good step. Likely cause: "
                                   "non-finite M, C, K or F from the system, or a singular "
                                   "effective matrix"};
      if (!acceleration_form_) {
        // M_, C_, K_, F_ hold the failed time; a() must be at the last good t_. (In the
        // acceleration form a_eom_ is still q''_n.)
        evaluateAt(t_);
        computeEomAcceleration();
      }
      return status;
    }
    stepped = true;
    if (k < n_steps && listening()) {
      // The step's a() for the listener (the acceleration form has it: q''_{n+1} from the
      // equation of motion; M_, C_, K_, F_ are at t_ from the step).
      if (!acceleration_form_ && !computeEomAcceleration())
        return {false, "generalized-alpha: at t=" + formatDouble(t_) + " the acceleration a() is not finite"};
      if (!stepTaken()) return {false, "generalized-alpha: the step listener ended the advance at t=" + formatDouble(t_), true};
    }
  }
  // M_, C_, K_, F_ were evaluated at t_ by the last step. The acceleration form has q''
  // already, from the equation of motion at t_.
  if (stepped && !acceleration_form_ && !computeEomAcceleration()) {
    return {false, "generalized-alpha: at t=" + formatDouble(t_) +
                       " M is not symmetric positive definite or M, C, K, F are not finite: the "
                       "acceleration a() is undefined (set to NaN)"};
  }
  return {};
}

}  // namespace flextrack::detail
