// The collocation Runge-Kutta integrator (collocation.hpp).

#include "integrators/collocation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/max_abs.hpp"
#include "integrators/integrator_detail.hpp"

namespace flextrack::detail {

namespace {

using cd = std::complex<double>;

// Relative change of the stages, in displacement units over the step, below which the
// iteration has nothing left to do: a few ulps (the stages' own rounding is eps).
constexpr double kRoundOff = 4 * std::numeric_limits<double>::epsilon();
// Stop when the predicted remaining change kappa / (1 - kappa) |dA| is below this (relative):
// 500 eps, so that even 1e5 steps accumulate less than 1e-8 of the scales.
constexpr double kIterationTol = 1e-13;
// A step whose changes stagnate (kappa >= 0.9) below this relative size is at its round-off
// floor (cancellation in F - K D of stiff quasi-static coordinates: h dA ~ eps D / (h lambda^2)
// beside v ~ omega_1 D, 1e-12 for h omega_1 = 1e-4): accepted.
constexpr double kStagnationFloor = 1e-11;
// Kept factors are reused for a step within this relative difference of theirs: the iteration
// matrix is then off by 2e-3 relative, which costs a contraction of about 2e-3 per iteration.
constexpr double kSameStep = 1e-3;

}  // namespace

CollocationIntegrator::CollocationIntegrator(CollocationFamily family, int stages, double dt, bool low_rank)
    : tab_(makeCollocationTableau(family, stages)), dt_(dt), allow_lr_(low_rank) {}

std::string CollocationIntegrator::describe() const {
  const bool gauss = tab_.family == CollocationFamily::Gauss;
  return std::string(gauss ? "Gauss-Legendre" : "Radau IIA") + " collocation s=" + std::to_string(tab_.s) +
         " (order " + std::to_string(tab_.order()) + (gauss ? ", A-stable, symplectic" : ", L-stable") +
         ") dt=" + formatDouble(dt_) + (lr_ ? ", low-rank r=" + std::to_string(r_) : std::string());
}

void CollocationIntegrator::requireInitialized(const char* what) const {
  if (system_ == nullptr)
    throw std::logic_error(std::string("CollocationIntegrator::") + what + ": called before initialize()");
}

void CollocationIntegrator::initialize(SecondOrderSystem& system, double t0, const Eigen::VectorXd& d0,
                                       const Eigen::VectorXd& v0) {
  const int n = system.size();
  if (n <= 0)
    throw std::invalid_argument("CollocationIntegrator::initialize: system size must be > 0, got " + std::to_string(n));
  if (!std::isfinite(t0))
    throw std::invalid_argument("CollocationIntegrator::initialize: t0 must be finite, got " + formatDouble(t0));
  checkState(n, d0, v0, "CollocationIntegrator::initialize");
  system_ = nullptr;
  n_ = n;
  t_ = t0;
  const int s = tab_.s;
  // The low-rank path when the system has the form and it is low enough to pay (r <= n / 3:
  // then the O(n r^2) factor is below a ninth of the dense O(n^3)).
  const int r = system.lowRank();
  lr_ = allow_lr_ && r >= 0 && 3 * r <= n;
  r_ = lr_ ? r : 0;
  mid_ = 0;
  for (int i = 1; i < s; ++i)
    if (std::abs(tab_.c[i] - 0.5) < std::abs(tab_.c[mid_] - 0.5)) mid_ = i;
  for (Eigen::VectorXd* x : {&d_, &v_, &a_, &d_new_, &v_new_, &g_, &w_, &F_, &rhs_, &dk_}) x->setZero(n);
  const int nd = lr_ ? 0 : n;  // the dense matrices' size (none on the low-rank path)
  for (std::vector<Eigen::MatrixXd>* X : {&Ms_, &Cs_, &Ks_}) X->assign(lr_ ? 0 : s, Eigen::MatrixXd::Zero(nd, nd));
  for (Eigen::MatrixXd* X : {&Fs_, &A_, &V_, &D_, &R_, &dA_, &A_guess_, &A_prev_}) X->setZero(n, s);
  for (Eigen::MatrixXd* X : {&Mf_, &Cf_, &Kf_, &P_, &M_, &C_, &K_}) X->setZero(nd, nd);
  Pc_.setZero(nd, nd);
  gc_.setZero(n);
  wc_.setZero(n);
  dkc_.setZero(n);
  zr_.setZero(r_);
  Yk_.setZero(r_, n);
  Ykc_.setZero(r_, n);
  forms_.assign(lr_ ? s : 0, LowRankForm{});
  for (LowRankForm& f : forms_) f.resize(n, r_);
  form_t_ = LowRankForm{};
  if (lr_) form_t_.resize(n, r_);
  wb_M_.resize(lr_ ? n : 0, r_);
  int n_real = 0, n_complex = 0;
  for (int k : tab_.solved) (tab_.partner[k] == k ? n_real : n_complex)++;
  for (Factors& f : factors_) {
    f = Factors{};
    f.real.assign(lr_ ? 0 : n_real, Eigen::PartialPivLU<Eigen::MatrixXd>(n));
    f.complex.assign(lr_ ? 0 : n_complex, Eigen::PartialPivLU<Eigen::MatrixXcd>(n));
    f.real_lr.assign(lr_ ? n_real : 0, WoodburyFactor<double>{});
    f.complex_lr.assign(lr_ ? n_complex : 0, WoodburyFactor<cd>{});
    for (auto& w : f.real_lr) w.resize(n, r_);
    for (auto& w : f.complex_lr) w.resize(n, r_);
  }
  ldlt_M_ = Eigen::LDLT<Eigen::MatrixXd>(nd);
  stats_ = IntegratorStats{};
  have_prev_ = false;
  stages_valid_ = false;
  interior_ = 0;
  for (int i = 0; i < s; ++i) interior_ += tab_.c[i] < 1.0 ? 1 : 0;
  d_ = d0;
  v_ = v0;
  d_scale_ = d0.cwiseAbs().maxCoeff();
  v_scale_ = v0.cwiseAbs().maxCoeff();
  a_scale_ = 0;  // from the first step's stages on
  system_ = &system;
  if (!eomAcceleration()) {
    system_ = nullptr;
    throw std::invalid_argument("CollocationIntegrator: the initial acceleration at t=" + formatDouble(t0) +
                                " is not finite (expected M symmetric positive definite and finite M, C, K, F)");
  }
}

void CollocationIntegrator::reset(const Eigen::VectorXd& d, const Eigen::VectorXd& v) {
  requireInitialized("reset");
  checkState(n_, d, v, "CollocationIntegrator::reset");
  d_new_ = d_, v_new_ = v_, rhs_ = a_;
  d_ = d, v_ = v;
  if (!eomAcceleration()) {
    d_.swap(d_new_), v_.swap(v_new_), a_.swap(rhs_);
    throw std::invalid_argument("CollocationIntegrator::reset: the acceleration at t=" + formatDouble(t_) +
                                " is not finite (expected M symmetric positive definite)");
  }
  // A restart: the run from here is the one a fresh integrator started at (t, d, v) makes (the
  // last step's stages are no guess across a jump; the factors and the iteration's scales are
  // rebuilt from the new state).
  have_prev_ = false;
  stages_valid_ = false;
  for (Factors& f : factors_) f.valid = false, f.used = 0;
  d_scale_ = d_.cwiseAbs().maxCoeff();
  v_scale_ = v_.cwiseAbs().maxCoeff();
  a_scale_ = 0;
}

bool CollocationIntegrator::eomAcceleration() {
  if (lr_) {
    // M a = F - C v - K d with M = diag(dM) + L Y_M by Woodbury; M is positive definite only if
    // det M = prod(dM) det(I + Y_M D^-1 L) > 0 (the dense path's LDLT test, in its weaker form).
    LowRankForm& f = form_t_;
    system_->evaluateLowRank(t_, f);
    ++stats_.evaluations;
    ++stats_.factorizations;
    if (!(f.dM.array() > 0).all() || !wb_M_.factor(f.dM, f.L, f.YM) || !(wb_M_.capacitanceDeterminant() > 0)) {
      a_.setConstant(std::numeric_limits<double>::quiet_NaN());
      return false;
    }
    rhs_ = f.F - f.dC.cwiseProduct(v_) - f.dK.cwiseProduct(d_);
    zr_.noalias() = f.YC * v_;
    zr_.noalias() += f.YK * d_;
    rhs_.noalias() -= f.L * zr_;
    wb_M_.solveInPlace(rhs_);
    a_ = rhs_;
    return a_.allFinite();
  }
  system_->evaluate(t_, M_, C_, K_, F_);
  ++stats_.evaluations;
  ldlt_M_.compute(M_);
  ++stats_.factorizations;
  if (ldlt_M_.info() != Eigen::Success || !(ldlt_M_.vectorD().array() > 0).all()) {
    a_.setConstant(std::numeric_limits<double>::quiet_NaN());
    return false;
  }
  rhs_ = F_;
  rhs_.noalias() -= C_ * v_;
  rhs_.noalias() -= K_ * d_;
  a_ = ldlt_M_.solve(rhs_);
  return a_.allFinite();
}

bool CollocationIntegrator::endAcceleration() {
  // Radau IIA is stiffly accurate (a_sj = b_j, c_s = 1): its last stage is the step's end,
  // V_s = v1 and D_s = d1 (a2_sj = (b^T a)_j), and M(t1) A_s + C(t1) v1 + K(t1) d1 = F(t1) is
  // its stage equation, solved to the iteration's tolerance. A_s is the step end's acceleration
  // without another evaluation and factorization of M. Gauss has no node at the step's end.
  if (stages_valid_ && tab_.family == CollocationFamily::Radau && tab_.c[tab_.s - 1] == 1.0) {
    a_ = A_.col(tab_.s - 1);
    return a_.allFinite();
  }
  return eomAcceleration();
}

void CollocationIntegrator::factorizeLowRank(Factors& f, double h) {
  // The mid stage's diag(dM + x dC + x^2 dK) + L (Y_M + x Y_C + x^2 Y_K) for each eigenvalue
  // x = h lambda_k of the collocation matrix.
  // A singular factor (WoodburyFactor::factor false) is not acted on here: its solves give a
  // change that does not converge or is not finite, and the step is halved or fails.
  const LowRankForm& m = forms_[mid_];
  int r = 0, c = 0;
  for (int k : tab_.solved) {
    const cd hl = h * tab_.lambda[k];
    if (tab_.partner[k] == k) {
      const double x = hl.real();
      dk_ = m.dM + x * m.dC + (x * x) * m.dK;
      Yk_ = m.YM + x * m.YC + (x * x) * m.YK;
      f.real_lr[r++].factor(dk_, m.L, Yk_);
    } else {
      dkc_ = m.dM.cast<cd>() + hl * m.dC.cast<cd>() + (hl * hl) * m.dK.cast<cd>();
      Ykc_ = m.YM.cast<cd>() + hl * m.YC.cast<cd>() + (hl * hl) * m.YK.cast<cd>();
      f.complex_lr[c++].factor(dkc_, m.L, Ykc_);
    }
    ++stats_.factorizations;
  }
  f.h = h;
  f.valid = true;
  f.stale = false;
}

void CollocationIntegrator::factorize(Factors& f, double h) {
  if (lr_) {
    factorizeLowRank(f, h);
    return;
  }
  // The frozen matrices: the b-weighted averages of the stage matrices (sum b = 1).
  Mf_ = tab_.b[0] * Ms_[0];
  Cf_ = tab_.b[0] * Cs_[0];
  Kf_ = tab_.b[0] * Ks_[0];
  for (int i = 1; i < tab_.s; ++i) {
    Mf_ += tab_.b[i] * Ms_[i];
    Cf_ += tab_.b[i] * Cs_[i];
    Kf_ += tab_.b[i] * Ks_[i];
  }
  int r = 0, c = 0;
  for (int k : tab_.solved) {
    const cd hl = h * tab_.lambda[k];
    if (tab_.partner[k] == k) {
      const double x = hl.real();
      P_ = Mf_ + x * Cf_ + (x * x) * Kf_;
      f.real[r++].compute(P_);
    } else {
      Pc_ = Mf_.cast<cd>() + hl * Cf_.cast<cd>() + (hl * hl) * Kf_.cast<cd>();
      f.complex[c++].compute(Pc_);
    }
    ++stats_.factorizations;
  }
  f.h = h;
  f.valid = true;
  f.stale = false;
}

CollocationIntegrator::Factors& CollocationIntegrator::factorsFor(double h, bool& refactored) {
  refactored = false;
  for (Factors& f : factors_)
    if (f.valid && !f.stale && std::abs(f.h - h) <= kSameStep * h) {
      f.used = stats_.steps + 1;
      return f;
    }
  // A matching stale set is replaced in place; else the least recently used one.
  Factors* target = nullptr;
  for (Factors& f : factors_)
    if (f.valid && std::abs(f.h - h) <= kSameStep * h) target = &f;
  if (!target) target = factors_[0].used <= factors_[1].used ? &factors_[0] : &factors_[1];
  factorize(*target, h);
  target->used = stats_.steps + 1;
  refactored = true;
  return *target;
}

void CollocationIntegrator::stageStates(double h) {
  // V_i = v0 + h sum_j a_ij A_j, D_i = d0 + h c_i v0 + h^2 sum_j (a^2)_ij A_j.
  const int s = tab_.s;
  for (int i = 0; i < s; ++i) {
    V_.col(i) = v_;
    D_.col(i) = d_ + (h * tab_.c[i]) * v_;
    for (int j = 0; j < s; ++j) {
      V_.col(i) += (h * tab_.a(i, j)) * A_.col(j);
      D_.col(i) += (h * h * tab_.a2(i, j)) * A_.col(j);
    }
  }
}

double CollocationIntegrator::interiorStage(int i, Eigen::VectorXd& d, Eigen::VectorXd& v, Eigen::VectorXd& a) const {
  if (i < 0 || i >= interiorStages())
    throw std::out_of_range("CollocationIntegrator::interiorStage: stage " + std::to_string(i) + " of " +
                            std::to_string(interiorStages()));
  d = D_.col(i);
  v = V_.col(i);
  a = A_.col(i);
  return step_t0_ + tab_.c[i] * h_prev_;
}

void CollocationIntegrator::residualAndStages(double h) {
  // The stages and the residual R_i = F_i - M_i A_i - C_i V_i - K_i D_i.
  stageStates(h);
  for (int i = 0; i < tab_.s; ++i) {
    if (lr_) {
      residualLowRank(i);
      continue;
    }
    R_.col(i) = Fs_.col(i);
    R_.col(i).noalias() -= Ms_[i] * A_.col(i);
    R_.col(i).noalias() -= Cs_[i] * V_.col(i);
    R_.col(i).noalias() -= Ks_[i] * D_.col(i);
  }
}

void CollocationIntegrator::residualLowRank(int i) {
  // R_i = F_i - dM A_i - dC V_i - dK D_i - L_i (Y_M A_i + Y_C V_i + Y_K D_i): O(n r).
  const LowRankForm& f = forms_[i];
  R_.col(i) = f.F - f.dM.cwiseProduct(A_.col(i)) - f.dC.cwiseProduct(V_.col(i)) - f.dK.cwiseProduct(D_.col(i));
  zr_.noalias() = f.YM * A_.col(i);
  zr_.noalias() += f.YC * V_.col(i);
  zr_.noalias() += f.YK * D_.col(i);
  R_.col(i).noalias() -= f.L * zr_;
}

CollocationIntegrator::Outcome CollocationIntegrator::iterate(Factors& f, double h) {
  const int s = tab_.s;
  double prev = 0;
  contraction_ = 0;
  for (int it = 1; it <= kMaxIterations; ++it) {
    residualAndStages(h);
    ++stats_.iterations;
    // dA = (T (x) I) blockdiag(P_k)^-1 (T^-1 (x) I) R.
    dA_.setZero();
    int r = 0, c = 0;
    for (int k : tab_.solved) {
      if (tab_.partner[k] == k) {
        g_.setZero();
        for (int i = 0; i < s; ++i) g_ += tab_.Tinv(k, i).real() * R_.col(i);
        if (lr_) {
          f.real_lr[r++].solveInPlace(g_);
          w_ = g_;
        } else {
          w_ = f.real[r++].solve(g_);
        }
        for (int i = 0; i < s; ++i) dA_.col(i) += tab_.T(i, k).real() * w_;
      } else {
        gc_.setZero();
        for (int i = 0; i < s; ++i) gc_ += tab_.Tinv(k, i) * R_.col(i).cast<cd>();
        if (lr_) {
          f.complex_lr[c++].solveInPlace(gc_);
          wc_ = gc_;
        } else {
          wc_ = f.complex[c++].solve(gc_);
        }
        // The partner's solution is the conjugate: the pair adds 2 Re(T_ik w_k).
        for (int i = 0; i < s; ++i) dA_.col(i) += 2.0 * (tab_.T(i, k) * wc_).real();
      }
    }
    A_ += dA_;
    if (!dA_.allFinite()) return Outcome::Failed;
    // The change as a share of the run's largest velocity and displacement so far: a change dA
    // moves v by h dA and d by h^2 dA in this step, and both errors are carried to the end.
    // (A share of this step's displacement alone would let velocity errors through at short
    // steps, where h^2 dA is tiny beside d while h dA is not beside v.)
    //
    // The velocity's scale has a floor, h a_scale (a_scale the largest load per unit mass,
    // |F_j| / M_jj, of the stages so far): the velocity one step of the loads gives a unit
    // mass. A state at rest in equilibrium (a parked vehicle from its static state) has v = 0,
    // so the largest velocity is the round-off of the stages themselves and no change passes a
    // share of it. What the iteration can resolve there is set by its residual: F - K D
    // cancels to about eps |F| (F = K D at rest), so its change is dA ~ eps |F| / M (less for
    // stiff coordinates, which P ~ h^2 K divides) and h dA ~ eps h a_scale, a few ulps of the
    // floor, which the test accepts. An error at the floor is harmless: a velocity error dv of
    // a coordinate of frequency omega_i >= omega_1 moves its displacement by at most
    // dv / omega_i, so dv = kRoundOff h a_scale moves it by kRoundOff (h omega_1) times
    // a_scale / omega_1^2, the static displacement of that load on the lowest mode: below
    // round-off of it whenever the step resolves the lowest mode (h omega_1 < 1). A moving run
    // whose velocities exceed h a_scale has the test without the floor.
    v_scale_ = std::max(v_scale_, maxAbs(V_));
    d_scale_ = std::max(d_scale_, maxAbs(D_));
    const double tiny = std::numeric_limits<double>::min();
    const double da = maxAbs(dA_);
    const double v_ref = std::max(v_scale_, h * a_scale_);
    const double e = std::max(h * da / (v_ref + tiny), h * h * da / (d_scale_ + tiny));
    if (e <= kRoundOff) return Outcome::Converged;
    if (it > 1) {
      const double kappa = e / prev;
      contraction_ = std::max(contraction_, std::min(kappa, 1.0));
      if (kappa >= 0.9) return e <= kStagnationFloor ? Outcome::Converged : Outcome::Slow;
      if (kappa / (1 - kappa) * e <= kIterationTol) return Outcome::Converged;
    }
    prev = e;
  }
  return Outcome::Slow;
}

void CollocationIntegrator::initialGuess(double h) {
  const int s = tab_.s;
  // The acceleration polynomial of the last step (degree s - 1 through its stages), continued
  // to this step's nodes; the acceleration at t() after a restart or when this step is much
  // longer than the last (a far extrapolation of a short step is no guess).
  if (!have_prev_ || h > 3 * h_prev_) {
    for (int i = 0; i < s; ++i) A_.col(i) = a_;
    return;
  }
  for (int i = 0; i < s; ++i) {
    const double x = 1 + tab_.c[i] * h / h_prev_;  // in units of the last step from its start
    A_.col(i).setZero();
    for (int j = 0; j < s; ++j) {
      double l = 1;
      for (int m = 0; m < s; ++m)
        if (m != j) l *= (x - tab_.c[m]) / (tab_.c[j] - tab_.c[m]);
      A_.col(i) += l * A_prev_.col(j);
    }
  }
}

void CollocationIntegrator::evaluateStages(double h, double t_next) {
  for (int i = 0; i < tab_.s; ++i) {
    const double ti = tab_.c[i] == 1.0 ? t_next : t_ + tab_.c[i] * h;
    if (lr_)
      system_->evaluateLowRank(ti, forms_[i]);
    else
      system_->evaluate(ti, Ms_[i], Cs_[i], Ks_[i], Fs_.col(i));
  }
  stats_.evaluations += tab_.s;
  // The load per unit mass of the stages, for the velocity floor of the stopping test (iterate).
  for (int i = 0; i < tab_.s; ++i) {
    const double a = lr_ ? (forms_[i].F.array().abs() / forms_[i].dM.array().abs()).maxCoeff()
                         : (Fs_.col(i).array().abs() / Ms_[i].diagonal().array().abs()).maxCoeff();
    if (std::isfinite(a)) a_scale_ = std::max(a_scale_, a);
  }
}

bool CollocationIntegrator::step(double h, double t_next) {
  const int s = tab_.s;
  evaluateStages(h, t_next);
  initialGuess(h);
  A_guess_ = A_;
  bool refactored = false;
  Factors* f = &factorsFor(h, refactored);
  Outcome out = iterate(*f, h);
  if (out != Outcome::Converged && !refactored) {
    // Kept factors from earlier steps: refactorize from this step's matrices, start again.
    f->stale = true;
    f = &factorsFor(h, refactored);
    A_ = A_guess_;
    out = iterate(*f, h);
  }
  stages_valid_ = false;
  if (out != Outcome::Converged) return false;
  if (contraction_ > kRefreshContraction) f->stale = true;
  // The stages of the converged A_ (the iteration's last V_, D_ are from the A_ before its
  // last change), for interiorStage().
  stageStates(h);
  v_new_ = v_;
  d_new_ = d_ + h * v_;
  for (int j = 0; j < s; ++j) {
    v_new_ += (h * tab_.b[j]) * A_.col(j);
    d_new_ += (h * h * tab_.ba[j]) * A_.col(j);
  }
  if (!d_new_.allFinite() || !v_new_.allFinite()) return false;
  d_.swap(d_new_);
  v_.swap(v_new_);
  A_prev_ = A_;
  h_prev_ = h;
  have_prev_ = true;
  step_t0_ = t_;
  stages_valid_ = true;
  stats_.countStep(t_next - t_);
  t_ = t_next;
  return true;
}

bool CollocationIntegrator::stepOrHalve(double t_next, int depth) {
  if (step(t_next - t_, t_next)) {
    // A step inside the advance goes to the listener with its a() (the equation of motion).
    if (t_ >= t_target_ || !listening()) return true;
    if (!endAcceleration()) return false;
    stopped_ = !stepTaken();
    return !stopped_;
  }
  // The simplified Newton iteration did not converge even with factors from this step: the
  // coefficients change too much within it (high modes whose shapes move with the wheel, the
  // heavy vehicle of example 2 with every truss mode kept). Two half steps, down to 1/256.
  if (stopped_ || depth >= kMaxHalvings || !d_.allFinite()) return false;
  ++stats_.rejected;
  const double t_mid = t_ + 0.5 * (t_next - t_);
  return stepOrHalve(t_mid, depth + 1) && stepOrHalve(t_next, depth + 1);
}

StepStatus CollocationIntegrator::advanceTo(double t_target) {
  requireInitialized("advanceTo");
  checkTarget(t_, t_target, "CollocationIntegrator::advanceTo");
  if (t_target == t_) return {};
  t_target_ = t_target;
  stopped_ = false;
  // Equal steps no longer than dt: one step size per advance, so the kept factors serve all of
  // it. Step k ends at t_start + k h (not an accumulated sum).
  const double t_start = t_, span = t_target - t_start;
  const double n_steps = std::max(1.0, std::ceil(span / dt_ - kSliverFraction));
  const double h = span / n_steps;
  for (double k = 1; k <= n_steps; ++k) {
    const double t_next = k == n_steps ? t_target : t_start + k * h;
    if (!stepOrHalve(t_next, 0)) {
      if (stopped_) return {false, "collocation: the step listener ended the advance at t=" + formatDouble(t_), true};
      const std::string msg = "collocation: the stage equations did not converge or gave a non-finite state at t=" +
                              formatDouble(t_next) + ", step " + std::to_string(stats_.steps + 1) + " (h=" +
                              formatDouble(t_next - t_) + " from t=" + formatDouble(t_) +
                              "); the state is left at the last good step. Likely cause: non-finite M, C, K or F "
                              "from the system, or coefficients changing too fast within a step (reduce dt)";
      eomAcceleration();
      return {false, msg};
    }
  }
  if (!endAcceleration())
    return {false, "collocation: at t=" + formatDouble(t_) +
                       " M is not symmetric positive definite or M, C, K, F are not finite: the acceleration a() "
                       "is undefined (set to NaN)"};
  return {};
}

}  // namespace flextrack::detail
