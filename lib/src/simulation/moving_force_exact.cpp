// The event-driven walk of a moving-force run with "modal_exact" (moving_force_exact.hpp;
// docs/theory.md, "The exact moving-force integrator").
//
// Why the load is a cubic in t between two switch points. With constant matrices (no contact
// blocks, Workspace::contact_matrices false) Eq. (62) is M0 eta'' + C eta' + K eta = F(t), M0,
// C, K diagonal in the modes, and F = F_0 + B(s)^T w (evaluateLoad): F_0 = [f1 + P0_1; f2n +
// P0_n] and the wheel weights w = f2c + P0_c are constant, B = G phi_1b (Eq. (63)). Wheel k's
// rows of G at its rail coordinate sigma = s + offset_k are the element's interpolation
// (ContactKinematics::fillElement, Eqs. (73)-(75)): the axial functions 1 - xi, xi (degree 1),
// the Hermite cubics H1..H4 for the transverse translations, l H2, l H4 on the rotations
// through [e]x (degree 3), and a rail offset adds theta x offset with theta interpolated by
// dH/dxi / l (degree 2) or by 1 - xi, xi (torsion) (contact_offset.cpp). So on one element
// each entry of G is a polynomial of degree <= 3 in xi = (sigma - sigma_j) / l_j, xi is linear
// in s, and s = s0 + v t is linear in t: between two switch points (no wheel crosses a station,
// enters or leaves) every wheel's share of F is a cubic in t, and so is F. The cubic through
// four values of the share at xi = 0, 1/3, 2/3, 1 is therefore that share exactly (up to the
// round-off of the four evaluations); a fifth value at xi = 1/2 checks it.
//
// Each mode is then m q'' + c q' + k q = f(t) with f cubic on the segment: modeStep (the
// closed form) carries (q, q') from one switch point to the next in one step, and gives the
// state at any time inside, so that the output rows are evaluated from it with no step of
// their own.

#include "simulation/moving_force_exact.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "flextrack/algorithm/evaluate.hpp"
#include "flextrack/algorithm/recover.hpp"
#include "integrators/modal_exact.hpp"
#include "simulation/lift_off.hpp"
#include "simulation/moving_force_energy.hpp"
#include "simulation/moving_force_peaks.hpp"
#include "simulation/rigid_motion.hpp"
#include "simulation/run_observers.hpp"
#include "simulation/run_setup.hpp"
#include "simulation/stepper.hpp"
#include "simulation/switch_points.hpp"

namespace flextrack::detail {

bool takesMovingForcePath(const ReducedModel& model, const RunSpec& run, const TermSet& terms) {
  if (run.integrator.kind != IntegratorKind::ModalExact || !run.motion) return false;
  if (!run.motion->constantSpeed() || run.motion->sDot(run.t_start) == 0.0) return false;
  // The angular-momentum balance integrates its torques on the steps of the generic walk;
  // the energy balance is the walk's own (moving_force_energy.hpp) where it is the model's.
  if (run.momentum || (run.energy && !movingForceEnergyExact(model))) return false;
  if (model.irregular() || !model.shapedLoads().empty()) return false;
  if (terms.k0_tilde || terms.k_beta_tilde || terms.free_rotation || terms.irregularity) return false;
  return !Workspace(model).contact_matrices;
}

namespace {

using Cubic = Eigen::Matrix<double, Eigen::Dynamic, 4>;  ///< n x 4: coefficients of x^0..x^3

class MovingForceRun {
 public:
  MovingForceRun(const ReducedModel& model, const RunSpec& run, const TermSet& terms,
                 std::vector<RunObserver*> observers, EnergyObserver* energy, RunResult& res);
  void run();

 private:
  void eventTimes();
  void wheelsOn(double ta, double tb);
  bool fitWheel(int k, int element);
  const Cubic* elementFit(int r, int element);
  void segmentLoad(double ta, double tb);
  bool output(double t);
  bool wheelState(double t);
  void fail(const std::string& why) {
    res_.ok = false;
    res_.message = why;
  }

  const ReducedModel& model_;
  const RunSpec& run_;
  const MotionProfile& motion_;
  std::vector<RunObserver*> obs_;
  std::vector<int> first_;  // first column of each observer, then the row size
  RunResult& res_;
  Workspace ws_;
  Recovered rec_;
  Eigen::VectorXd row_;
  int n_ = 0, m1_ = 0;
  Side dir_ = Side::kAhead;  // the side the travel enters at the start
  Eigen::VectorXd m_, c_, k_;      // the modes' diagonals
  Eigen::VectorXd d_, v_;          // the state at the start of the segment
  Eigen::VectorXd d_row_, v_row_, a_row_, f_row_;  // the state and the load at a row
  Eigen::VectorXd F0_, w_;         // the constant load and the wheel weights (n_c)
  Cubic G_;                        // the segment's load in powers of u = (t - ta) / (tb - ta)
  std::vector<int> element_;       // per wheel: the element its fit is for (-1 none)
  std::vector<Cubic> fit_;         // per wheel: its share of F on that element, in powers of xi
  std::vector<std::vector<Cubic>> unit_;  // per rail and element: elementFit (empty until made)
  std::vector<int> on_;            // the wheels on the structure in the current segment
  std::vector<double> events_;     // switch-point times in (t_start, t_end), increasing
  double t_beyond_ = std::numeric_limits<double>::infinity();  // a wheel leaves all track
  std::string beyond_message_;
  IntegratorStats stats_;
  std::string describe_;
  PeakFinder peaks_;
  ModalSegment seg_;  // the closed form of the current segment
  // No observer reads the wheels' state at a row (RunObserver::readsWheelState): the rows
  // skip the evaluation of Eq. (62) and the recovery, and cost the modes times the columns.
  bool lean_ = false;
  // The energy balance (with run.energy): its observer, the closed-form energies and works,
  // each wheel's share of B^T f2c (as fit_ of B^T w), the segment's Ag = B^T f2c, and the time
  // up to which the works are integrated.
  EnergyObserver* energy_obs_ = nullptr;
  std::optional<MovingForceEnergy> energy_;
  std::vector<Cubic> fit_g_;
  Cubic Ag_;
  double t_work_ = 0;
  void workTo(double t, double ta);
  void energiesAt(double t, double ta);
};

MovingForceRun::MovingForceRun(const ReducedModel& model, const RunSpec& run, const TermSet& terms,
                               std::vector<RunObserver*> observers, EnergyObserver* energy, RunResult& res)
    : model_(model), run_(run), motion_(*run.motion), obs_(std::move(observers)), res_(res), ws_(model), rec_(model),
      energy_obs_(energy) {
  layOutColumns(model, run, obs_, res_.columns, first_);
  row_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(res_.columns.size()));

  // The initial state, as the generic walk makes it (Stepper's constructor).
  n_ = model.size();
  m1_ = model.m1();
  const ContactKinematics& ck = model.contact();
  const double t0 = run.t_start;
  dir_ = sideEntered(motion_.sDot(t0));
  ws_.terms = terms;
  for (int k = 0; k < ck.numWheels(); ++k)
    if (ck.zone(k, motion_.s(t0)) == TrackZone::Beyond)
      throw std::invalid_argument("motion: wheel " + std::to_string(k) + " starts beyond all track at s = " +
                                  std::to_string(motion_.s(t0)) + " m");
  d_ = initialDisplacement(model, run, ws_, dir_);
  v_ = Eigen::VectorXd::Zero(n_);
  // The integrator's checks of the matrices (constant, diagonal, 0 <= zeta < 1, omega > 0) and
  // its one evaluation of M, C, K.
  ReducedSystem sys(model, motion_, terms);
  sys.side = dir_;
  ModalExactIntegrator integ(run.integrator.dt);
  integ.initialize(sys, t0, d_, v_);
  m_ = integ.massDiagonal();
  c_ = integ.dampingDiagonal();
  k_ = integ.stiffnessDiagonal();
  stats_ = integ.stats();
  stats_.load_evaluations = 0;  // the load of the segments comes from the wheels' fits
  describe_ = "modal_exact (event-driven: one closed-form step per mode between switch points, rows and peaks from "
              "the closed form)";

  // F = F_0 + B^T w (evaluateLoad, without the terms takesMovingForcePath excludes).
  const int nc = model.nc(), m2 = model.m2();
  F0_ = Eigen::VectorXd::Zero(n_);
  w_ = model.f2c();
  F0_.head(m1_) = model.f1();
  if (m2 > 0) F0_.tail(m2) = model.f2n();
  if (terms.time_loads && !model.spec().loads.empty()) {  // no load has a time function here
    const Eigen::VectorXd& P0 = model.constantLoadProjection();
    F0_.head(m1_) += P0.head(m1_);
    w_ += P0.segment(m1_, nc);
    if (m2 > 0) F0_.tail(m2) += P0.tail(m2);
  }
  element_.assign(ck.numWheels(), -1);
  fit_.assign(ck.numWheels(), Cubic::Zero(m1_, 4));
  for (std::size_t r = 0; r < ck.rails().size(); ++r)
    unit_.emplace_back(ck.stations(static_cast<int>(r)).size() - 1);
  G_ = Cubic::Zero(n_, 4);
  d_row_ = d_;
  v_row_ = v_;
  a_row_ = Eigen::VectorXd::Zero(n_);
  f_row_ = Eigen::VectorXd::Zero(n_);
  eventTimes();
  seg_.begin(m_, c_, k_);
  lean_ = std::none_of(obs_.begin(), obs_.end(), [](const RunObserver* o) { return o->readsWheelState(); });
  const double omega_max = std::sqrt(k_.cwiseQuotient(m_).maxCoeff());
  peaks_.begin(model, run, res_.columns, omega_max);
  if (energy_obs_) {
    energy_.emplace(model, F0_, w_, m_, c_, k_, omega_max, motion_.sDot(t0));
    fit_g_.assign(ck.numWheels(), Cubic::Zero(m1_, 4));
    Ag_ = Cubic::Zero(m1_, 4);
  }
  t_work_ = t0;
}

// The switch points of the whole run (every wheel at every station of its rail) as times, and
// the first time a wheel leaves all track (the end of the rigid approach or exit).
void MovingForceRun::eventTimes() {
  const ContactKinematics& ck = model_.contact();
  const double t0 = run_.t_start, t1 = run_.t_end, s0 = motion_.s(t0), s1 = motion_.s(t1);
  const double lo = std::min(s0, s1), hi = std::max(s0, s1);
  for (double s_e : ck.switchPoints(s0, s1)) {
    if (!(s_e > lo && s_e < hi)) continue;  // at an end of the run: no segment to split
    const double te = crossingTime(motion_, s_e, t0, t1);
    if (te > t0 && te < t1) events_.push_back(te);
  }
  std::sort(events_.begin(), events_.end());
  events_.erase(std::unique(events_.begin(), events_.end()), events_.end());
  for (int k = 0; k < ck.numWheels(); ++k) {
    const int r = ck.wheels()[k].rail;
    const double L = ck.stations(r).back(), tol = 1e-12 * L;  // zone()'s tolerance
    const double ends[2] = {-ck.rails()[r].approach_length - tol, L + ck.rails()[r].exit_length + tol};
    for (double sig : ends) {
      const double s_e = sig - ck.sigma(k, 0.0);
      if (!(s_e > lo && s_e < hi)) continue;
      const double te = crossingTime(motion_, s_e, t0, t1);
      if (te < t_beyond_) {
        t_beyond_ = te;
        std::ostringstream os;
        os << "wheel " << k << " is beyond all track at t = " << te << " s (s = " << motion_.s(te) << " m)";
        beyond_message_ = os.str();
      }
    }
  }
}

// The wheels on the structure inside (ta, tb) (no switch point inside: their midpoint tells),
// each with the fit of its element.
void MovingForceRun::wheelsOn(double ta, double tb) {
  const ContactKinematics& ck = model_.contact();
  const double s_mid = motion_.s(0.5 * (ta + tb));
  on_.clear();
  for (int k = 0; k < ck.numWheels(); ++k) {
    const std::vector<double>& st = ck.stations(ck.wheels()[k].rail);
    const double sig = ck.sigma(k, s_mid);
    if (!(sig > st.front() && sig < st.back())) continue;  // on the rigid track: G = 0
    const int n_el = static_cast<int>(st.size()) - 1;
    const int j = std::clamp(static_cast<int>(std::upper_bound(st.begin(), st.end(), sig) - st.begin()) - 1, 0, n_el - 1);
    if (element_[k] != j && !fitWheel(k, j)) return;
    on_.push_back(k);
  }
}

// Wheel k's share of the modal load on rail element j, B_k(xi)^T w_k = sum_i w_(k,i) U_i(xi),
// with U_i the interpolation of component i times phi_1b (elementFit). False (the run
// failed) if the element's fit failed its check.
bool MovingForceRun::fitWheel(int k, int element) {
  const ContactKinematics& ck = model_.contact();
  const int dim = ck.dim(), r = ck.wheels()[k].rail;
  const Cubic* U = elementFit(r, element);
  if (!U) return false;
  Cubic& f = fit_[k];
  f.setZero();
  for (int i = 0; i < dim; ++i)
    if (w_(k * dim + i) != 0.0) f += w_(k * dim + i) * U->middleRows(i * m1_, m1_);
  if (energy_) {  // the share of the wheel's gravity alone, B_k^T f2c_k
    const Eigen::VectorXd& g = model_.f2c();
    fit_g_[k].setZero();
    for (int i = 0; i < dim; ++i)
      if (g(k * dim + i) != 0.0) fit_g_[k] += g(k * dim + i) * U->middleRows(i * m1_, m1_);
  }
  element_[k] = element;
  return true;
}

// The modal rows of rail element j's interpolation, U_i(xi) = sum_c N(i, c)(xi)
// phi_1b.row(dof_c) for each component i (dim m1 rows), as cubics in xi: through the values at
// xi = 0, 1/3, 2/3, 1 (exact, the comment at the top of this file), checked at xi = 1/2. Made
// once per element of the run and kept; null (the run failed) if the check fails.
const Cubic* MovingForceRun::elementFit(int r, int element) {
  std::vector<Cubic>& fits = unit_[r];
  if (fits[element].size() > 0) return &fits[element];
  const ContactKinematics& ck = model_.contact();
  const int dim = ck.dim();
  const Eigen::MatrixXd& phi1b = model_.phi1b();
  WheelStencil st;
  Eigen::Matrix<double, Eigen::Dynamic, 5> g = Eigen::Matrix<double, Eigen::Dynamic, 5>::Zero(dim * m1_, 5);
  const double xi[5] = {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0, 0.5};
  for (int p = 0; p < 5; ++p) {
    ck.elementStencil(r, element, xi[p], st);
    for (int c = 0; c < 12; ++c) {
      if (st.dof[c] < 0) continue;  // a fixed or absent DOF: no column of phi_1b
      const auto row = phi1b.row(model_.phi1bRow(st.dof[c])).transpose();
      for (int i = 0; i < dim; ++i)
        if (st.N(i, c) != 0.0) g.col(p).segment(i * m1_, m1_) += st.N(i, c) * row;
    }
  }
  Cubic f = Cubic::Zero(dim * m1_, 4);
  const double scale = std::max(g.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  for (int j = 0; j < dim * m1_; ++j) {
    double a[4];
    cubicThrough(g(j, 0), g(j, 1), g(j, 2), g(j, 3), a);  // in powers of u = 3 xi
    for (int p = 0; p < 4; ++p) f(j, p) = a[p] * std::pow(3.0, p);
    // The value at xi = 1/2 from the cubic: round-off of a sum of a dozen products of the
    // largest entry's size, far below 1e-9 of it (as the generic integrator checks its steps).
    const double mid = f(j, 0) + 0.5 * (f(j, 1) + 0.5 * (f(j, 2) + 0.5 * f(j, 3)));
    if (std::abs(mid - g(j, 4)) > 1e-9 * scale) {
      std::ostringstream os;
      os << "modal_exact: the interpolation of element " << element << " of rail " << r
         << " is not a cubic of the position (mode " << j % m1_ << ", component " << j / m1_ << ": " << g(j, 4)
         << " at the element's middle, the cubic " << mid << ")";
      fail(os.str());
      return nullptr;
    }
  }
  fits[element] = std::move(f);
  return &fits[element];
}

// G_ = the load on [ta, tb] in powers of u = (t - ta) / (tb - ta): F_0 and, for each wheel
// on, its cubic P(xi) at xi = xa + delta u (xa, xb its coordinates at ta and tb):
// P(xa) + delta P'(xa) u + delta^2 P''(xa) / 2 u^2 + delta^3 c3 u^3.
void MovingForceRun::segmentLoad(double ta, double tb) {
  const ContactKinematics& ck = model_.contact();
  G_.setZero();
  G_.col(0) = F0_;
  if (energy_) Ag_.setZero();
  const double sa = motion_.s(ta), sb = motion_.s(tb);
  for (int k : on_) {
    const std::vector<double>& st = ck.stations(ck.wheels()[k].rail);
    const int j = element_[k];
    const double l = st[j + 1] - st[j];
    const double xa = (ck.sigma(k, sa) - st[j]) / l, dx = (ck.sigma(k, sb) - st[j]) / l - xa;
    auto add = [&](const Cubic& f, auto g) {
      g.col(0) += f.col(0) + xa * (f.col(1) + xa * (f.col(2) + xa * f.col(3)));
      g.col(1) += dx * (f.col(1) + 2 * xa * f.col(2) + 3 * xa * xa * f.col(3));
      g.col(2) += dx * dx * (f.col(2) + 3 * xa * f.col(3));
      g.col(3) += dx * dx * dx * f.col(3);
    };
    add(fit_[k], G_.topRows(m1_));
    if (energy_) add(fit_g_[k], Ag_.topRows(m1_));
  }
}

// The works from t_work_ to t (inside the current segment, which starts at ta) into the
// energy observer.
void MovingForceRun::workTo(double t, double ta) {
  if (!energy_ || !(t > t_work_)) return;
  double drive = 0, load = 0, damp = 0;
  energy_->integrate(seg_, t_work_ - ta, t - ta, drive, load, damp);
  energy_obs_->addWork(t, drive, load, damp);
  t_work_ = t;
}

// recover()'s energies and powers at the row t of the current segment into rec_, from the
// row's state (d_row_, v_row_).
void MovingForceRun::energiesAt(double t, double ta) {
  if (energy_) energy_->energies(t - ta, motion_.s(t), d_row_, v_row_, rec_);
}

// The output row at t from (d_row_, v_row_, a_row_): the observers' columns from the state
// recovered there, as the generic walk's rows. False when it is not finite or an observer
// stops the run.
bool MovingForceRun::output(double t) {
  const RunState x{t, ws_, rec_, d_row_, v_row_, a_row_, stats_.steps};
  fillRow(run_, motion_, x, obs_, first_, row_);
  if (!row_.allFinite()) {
    std::ostringstream os;
    os << "non-finite value in the output at t = " << t << " s (segment " << stats_.steps << ")";
    fail(os.str());
    return false;
  }
  for (RunObserver* o : obs_)
    if (!o->record(x, row_)) {
      fail(o->stopMessage().empty() ? "an observer stopped the run at t = " + std::to_string(t) + " s"
                                    : o->stopMessage());
      return false;
    }
  return true;
}

// Eq. (62) evaluated and the wheels recovered at the row t (for the observers that read them),
// and the load of the closed form checked against the model's own there. False (the run
// failed) when they differ.
bool MovingForceRun::wheelState(double t) {
  evaluateReusing(model_, ws_, motion_.s(t), motion_.sDot(t), motion_.sDdot(t), t, dir_);
  recover(model_, ws_, d_row_, v_row_, a_row_, t, rec_);
  // The load of the closed form against the model's own at the row: the fits are exact, so the
  // two differ by the round-off of sums of a few dozen products of the load's size; 1e-9 of
  // its largest entry is far above that and far below any real departure from a cubic.
  const double scale = ws_.F.cwiseAbs().maxCoeff();
  if ((ws_.F - f_row_).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    std::ostringstream os;
    os << "modal_exact: the load of the closed form departs from the model's at t = " << t << " s by "
       << (ws_.F - f_row_).cwiseAbs().maxCoeff() << " (largest entry " << scale << ")";
    fail(os.str());
    return false;
  }
  return true;
}

void MovingForceRun::run() {
  const double t0 = run_.t_start, t1 = run_.t_end;
  // The output grid of the generic walk (Stepper::run).
  const double out_dt = run_.output_dt > 0 ? run_.output_dt : run_.integrator.dt;
  const long n_out = std::max(1L, static_cast<long>(std::ceil((t1 - t0) / out_dt - 1e-9)));
  auto rowTime = [&](long k) { return k == n_out ? t1 : t0 + k * out_dt; };
  const auto wall0 = std::chrono::steady_clock::now();

  std::vector<double> bounds = {t0};
  bounds.insert(bounds.end(), events_.begin(), events_.end());
  bounds.push_back(t1);
  long next_row = 0;
  seg_.setStep(0, out_dt);
  for (std::size_t seg = 0; seg + 1 < bounds.size() && res_.ok; ++seg) {
    const double ta = bounds[seg], tb = bounds[seg + 1], h = tb - ta;
    wheelsOn(ta, tb);
    if (!res_.ok) break;
    segmentLoad(ta, tb);
    seg_.set(d_, v_, G_, ta, h);
    if (energy_) energy_->segment(G_, Ag_, h);
    if (next_row == 0) {  // the initial row
      seg_.at(0.0, d_row_, v_row_, a_row_, nullptr, &f_row_);
      const RunState x0{t0, ws_, rec_, d_row_, v_row_, a_row_, 0};
      if (!wheelState(t0)) break;  // the observers' start() reads the contact forces
      energiesAt(t0, ta);
      for (RunObserver* o : obs_) o->start(x0);
      if (!output(t0)) break;
      peaks_.take(t0, motion_.s(t0), d_row_, a_row_);
      next_row = 1;
    }
    // The rows inside (ta, tb], from the closed form; the peaks between two rows of the segment.
    for (; next_row <= n_out && rowTime(next_row) <= tb; ++next_row) {
      const double t = rowTime(next_row);
      if (t > t_beyond_) break;
      seg_.at(t - ta, d_row_, v_row_, a_row_, nullptr, &f_row_, 0);  // the rows: series 0
      workTo(t, ta);
      if (!lean_ && !wheelState(t)) break;
      energiesAt(t, ta);
      if (!output(t)) break;
      peaks_.take(t, motion_.s(t), d_row_, a_row_);
    }
    if (!res_.ok) break;
    if (tb > t_beyond_) {
      fail(beyond_message_);
      break;
    }
    // The extremes of the probes between the rows (and the segment's ends), then the state at
    // tb: the segment's one step.
    peaks_.search(seg_, std::min(tb, t_beyond_), motion_);
    workTo(std::min(tb, t_beyond_), ta);
    for (int i = 0; i < n_; ++i) {
      const double F[4] = {G_(i, 0), G_(i, 1), G_(i, 2), G_(i, 3)};
      modeStep(m_(i), c_(i), k_(i), h, F, d_(i), v_(i));
    }
    stats_.countStep(h);
    if (!d_.allFinite() || !v_.allFinite()) {
      std::ostringstream os;
      os << "modal_exact: non-finite state at t = " << tb << " s";
      fail(os.str());
    }
  }
  res_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  res_.integrator = describe_;
  res_.stats = stats_;
  peaks_.finish(res_);
}

}  // namespace

void runMovingForces(const ReducedModel& model, const RunSpec& run, const TermSet& terms,
                     const std::vector<RunObserver*>& observers, RunResult& res) {
  // The column observers of simulate(), in its order (no momentum columns here; the energy
  // balance with run.energy only: its works come from the walk's quadrature).
  ProbeColumns probes(model, run);
  std::optional<RigidMotionColumns> rigid;
  if (run.rigid_body || run.modal_amplitudes) rigid.emplace(model, run);
  std::optional<EnergyObserver> energy;
  if (run.energy) energy.emplace(model, run, false);
  // A moving force's normal force is its weight, constant: the lift-off check at the start
  // (LiftOffObserver::start) is the check of the whole run.
  LiftOffObserver lift_off;
  std::vector<RunObserver*> all = {&probes};
  if (rigid) all.push_back(&*rigid);
  if (energy) all.push_back(&*energy);
  all.push_back(&lift_off);
  all.insert(all.end(), observers.begin(), observers.end());
  MovingForceRun walk(model, run, terms, all, energy ? &*energy : nullptr, res);
  walk.run();
  for (RunObserver* o : all) o->finish(res);
}

}  // namespace flextrack::detail
