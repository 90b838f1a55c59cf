#include "simulation/stepper.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "simulation/energy_balance.hpp"
#include "simulation/run_setup.hpp"
#include "simulation/switch_points.hpp"
#include "flextrack/algorithm/evaluate.hpp"
#include "flextrack/algorithm/low_rank.hpp"
#include "flextrack/algorithm/recover.hpp"
#include "flextrack/algorithm/velocity_jump.hpp"

namespace flextrack::detail {

ReducedSystem::ReducedSystem(const ReducedModel& model, const MotionProfile& motion, const TermSet& terms)
    : model_(model), motion_(motion), ws_(model) {
  ws_.terms = terms;
  if (hasLowRankForm(model, terms)) low_rank_ = lowRankOf(model);
  structured_ = makeStructured(*this, terms);
  // zone() is Beyond where sigma = s + offset_k < -approach - tol or > L + exit + tol
  // (tol = 1e-12 L). Inside these bounds by 1e-9 of their size, far more than the rounding of
  // s + offset_k, no wheel can be Beyond; outside, onTrack asks zone() itself.
  const ContactKinematics& ck = model.contact();
  on_lo_ = -std::numeric_limits<double>::infinity();
  on_hi_ = std::numeric_limits<double>::infinity();
  for (int k = 0; k < ck.numWheels(); ++k) {
    const Rail& rail = ck.rails()[ck.wheels()[k].rail];
    const double L = ck.stations(ck.wheels()[k].rail).back();
    const double lo = -rail.approach_length - ck.offset(k), hi = L + rail.exit_length - ck.offset(k);
    const double margin = 1e-9 * (1 + std::abs(lo) + std::abs(hi) + std::abs(ck.offset(k)));
    on_lo_ = std::max(on_lo_, lo + margin);
    on_hi_ = std::min(on_hi_, hi - margin);
  }
}

bool ReducedSystem::onTrack(double t, double s) {
  if (s >= on_lo_ && s <= on_hi_) return true;
  for (int k = 0; k < model_.contact().numWheels(); ++k) {
    if (model_.contact().zone(k, s) == TrackZone::Beyond) {
      if (error.empty()) {
        std::ostringstream os;
        os << "wheel " << k << " is beyond all track at t = " << t << " s (s = " << s << " m)";
        error = os.str();
      }
      return false;
    }
  }
  return true;
}

double ReducedSystem::sDdot(double t) const {
  return t == left_limit_at ? motion_.sDdot(t - 1e-12 * (1 + std::abs(t))) : motion_.sDdot(t);
}

void ReducedSystem::evaluate(double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C,
                             Eigen::Ref<Eigen::MatrixXd> K, Eigen::Ref<Eigen::VectorXd> F) {
  held_ = false;
  const double s = motion_.s(t);
  if (!onTrack(t, s)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    M.setConstant(nan);
    C.setConstant(nan);
    K.setConstant(nan);
    F.setConstant(nan);
    return;
  }
  flextrack::evaluate(model_, ws_, s, motion_.sDot(t), sDdot(t), t, side);
  M = ws_.M0;
  C = ws_.C;
  K = ws_.K;
  F = ws_.F;
}

long ReducedSystem::evaluateVersioned(double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C,
                                      Eigen::Ref<Eigen::MatrixXd> K, Eigen::Ref<Eigen::VectorXd> F, long held) {
  const double s = motion_.s(t);
  if (!onTrack(t, s)) {
    evaluate(t, M, C, K, F);  // NaN
    return -1;
  }
  flextrack::evaluateReusing(model_, ws_, s, motion_.sDot(t), sDdot(t), t, side);
  held_ = t != left_limit_at;  // s'' = motion_.sDdot(t), as Stepper::sample evaluates it
  held_t_ = t;
  held_side_ = side;
  const long version = ws_.matrix_version >= 0 ? ws_.matrix_version : next_version_++;
  if (version != held) {
    M = ws_.M0;
    C = ws_.C;
    K = ws_.K;
  }
  F = ws_.F;
  return version;
}

void ReducedSystem::evaluateLowRank(double t, LowRankForm& form) {
  held_ = false;
  if (low_rank_ < 0) SecondOrderSystem::evaluateLowRank(t, form);  // throws
  const double s = motion_.s(t);
  if (!onTrack(t, s)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (Eigen::VectorXd* x : {&form.dM, &form.dC, &form.dK, &form.F}) x->setConstant(nan);
    for (Eigen::MatrixXd* X : {&form.L, &form.YM, &form.YC, &form.YK}) X->setConstant(nan);
    return;
  }
  flextrack::evaluateLowRank(model_, ws_, s, motion_.sDot(t), sDdot(t), t, side, form);
}

Stepper::Stepper(const ReducedModel& model, const RunSpec& run, const TermSet& terms, Integrator& integ,
                 std::vector<RunObserver*> observers, RunResult& res)
    : model_(model),
      run_(run),
      motion_(*run.motion),
      integ_(integ),
      obs_(std::move(observers)),
      res_(res),
      ws_(model),
      ws_b_(model),
      rec_(model),
      sys_(model, *run.motion, terms),
      switch_table_(model.contact()) {
  layOutColumns(model, run, obs_, res_.columns, first_);
  row_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(res_.columns.size()));

  // Initial state.
  const int n = model.size();
  const ContactKinematics& ck = model.contact();
  const double t0 = run.t_start;
  dir_ = sideEntered(motion_.sDot(t0));
  ws_.terms = terms;
  ws_b_.terms = terms;
  for (int k = 0; k < ck.numWheels(); ++k)
    if (ck.zone(k, motion_.s(t0)) == TrackZone::Beyond)
      throw std::invalid_argument("motion: wheel " + std::to_string(k) + " starts beyond all track at s = " +
                                  std::to_string(motion_.s(t0)) + " m");
  const Eigen::VectorXd d0 = initialDisplacement(model, run, ws_, dir_);
  if (run.integrator.kind == IntegratorKind::RungeKutta || run.integrator.kind == IntegratorKind::RungeKutta8)
    refuseSlowExplicit(model, run, ws_, dir_);
  sys_.side = dir_;
  integ_.initialize(sys_, t0, d0, Eigen::VectorXd::Zero(n));
  for (RunObserver* o : obs_)
    if (o->wantsStages()) stage_obs_.push_back(o);
  // The integrator's rule for its structured solve (GeneralizedAlphaIntegrator::initialize).
  const IntegratorOptions& io = run.integrator;
  const bool alpha = io.kind == IntegratorKind::GeneralizedAlpha || io.kind == IntegratorKind::Newmark;
  if (alpha && io.alpha_acceleration_form && io.structured_solve && sys_.structuredSolve() != nullptr)
    jump_solver_ = std::make_unique<ArrowSolver>(model, terms);
  for (Eigen::VectorXd* x : {&stage_d_, &stage_v_, &stage_a_}) x->setZero(n);
}

void Stepper::fail(const std::string& why) {
  res_.ok = false;
  res_.message = why;
}

void Stepper::sample(double t, Side side) {
  // The integrator's last evaluation when it was this one (a fixed step ends at t with an
  // evaluation there): evaluateReusing of the same (s, s', s'', t, side) fills the same
  // buffers whatever the workspace held before (the stencils and B are rebuilt; the M0, C, K
  // it keeps are those of the same matrix version), so the observers see the same bits
  // without a second evaluation of Eq. (62) per step.
  sampled_ = sys_.evaluatedAt(t, side);
  if (!sampled_) {
    // M0, C, K only where they change with s (evaluateReusing): the observers read B and F.
    evaluateAt(ws_, t, motion_.sDdot(t), side);
    sampled_ = &ws_;
  }
  recover(model_, *sampled_, integ_.d(), integ_.v(), integ_.a(), t, rec_);
}

void Stepper::evaluateAt(Workspace& ws, double t, double sdd, Side side) {
  if (jump_solver_) evaluateRows(model_, ws, motion_.s(t), motion_.sDot(t), sdd, t, side);
  else evaluateReusing(model_, ws, motion_.s(t), motion_.sDot(t), sdd, t, side);
}

bool Stepper::advanceObservers(const RunState& x) {
  for (RunObserver* o : obs_)
    if (!o->advance(x)) {
      fail(o->stopMessage());
      return false;
    }
  return true;
}

// The output row at t from the state last sampled there; false when it is not finite or an
// observer stops the run (stop_message_).
bool Stepper::output(double t) {
  const RunState x = state(t, sampled(), integ_.a());
  fillRow(run_, motion_, x, obs_, first_, row_);
  if (!row_.allFinite()) return false;
  for (RunObserver* o : obs_)
    if (!o->record(x, row_)) {
      stop_message_ = o->stopMessage();
      return false;
    }
  return true;
}

void Stepper::run() {
  const double t0 = run_.t_start;
  // Output and inner grids: generalized-alpha and Newmark take their inner steps one advance
  // at a time (the output interval is a whole number of them); the other methods' steps
  // inside an advance reach the observers through stepTaken().
  const bool fixed =
      run_.integrator.kind == IntegratorKind::GeneralizedAlpha || run_.integrator.kind == IntegratorKind::Newmark;
  const double out_dt = run_.output_dt > 0 ? run_.output_dt : run_.integrator.dt;
  const int n_sub = fixed ? std::max(1, static_cast<int>(std::ceil(out_dt / run_.integrator.dt - 1e-9))) : 1;
  const long n_out = std::max(1L, static_cast<long>(std::ceil((run_.t_end - t0) / out_dt - 1e-9)));

  integ_.setStepListener(this);
  const auto wall0 = std::chrono::steady_clock::now();
  sample(t0, dir_);
  for (RunObserver* o : obs_) o->start(state(t0, sampled(), integ_.a()));
  if (!output(t0)) fail("non-finite initial state at t = " + std::to_string(t0) + " s");

  for (long k = 1; k <= n_out && res_.ok; ++k) {
    const double t_out = k == n_out ? run_.t_end : t0 + k * out_dt;
    const double t_seg0 = integ_.t();
    for (int j = 1; j <= n_sub && res_.ok; ++j)
      if (!stepTo(j == n_sub ? t_out : t_seg0 + (t_out - t_seg0) * j / n_sub)) break;
    if (!res_.ok) break;
    if (!output(t_out)) {
      if (!stop_message_.empty()) {
        fail(stop_message_);
        break;
      }
      std::ostringstream os;
      os << "non-finite value in the output at t = " << t_out << " s (step " << integ_.stats().steps
         << "): the integration is unstable; reduce the step or use generalized-alpha";
      fail(os.str());
    }
  }
  res_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  integ_.setStepListener(nullptr);
  // The line of the run where wheels enter or leave (the updates inside the structure alone are
  // stated by the energy balance when they matter, EnergyBalance::finish).
  if (jump_log_.at_ends > 0) res_.notes.push_back(jump_log_.note());
}

// The integrator's steps inside one advance never straddle an event (stepTo and reach advance
// to each event first): the state at such a step is on the side the step runs on, with s'' of
// the phase it is in.
bool Stepper::stepTaken(const Integrator& integ) {
  if (!stages()) return false;
  sample(integ.t(), sys_.side);
  return advanceObservers(state(integ.t(), sampled(), integ.a()));
}

// The stages lie inside the step (no event between: see stepTaken), on its side. The contact
// force needs the wheels' rows B, B_s, B_ss and the profile at the stage (evaluateContact) and
// s', s'', not M0, C, K or F (recoverContact reads none of them): those stay as they were, and
// ws_.matrix_version with them. The workspace's contact part and the recovered quantities are
// the stage's until the step's end is sampled.
bool Stepper::stages() {
  const long steps = integ_.stats().steps;
  if (stage_obs_.empty() || steps == stages_seen_) return true;
  stages_seen_ = steps;
  for (int i = 0; i < integ_.interiorStages(); ++i) {
    const double t = integ_.interiorStage(i, stage_d_, stage_v_, stage_a_);
    evaluateContact(model_, ws_, motion_.s(t), sys_.side);
    ws_.s_dot = motion_.sDot(t);
    ws_.s_ddot = motion_.sDdot(t);
    recoverContact(model_, ws_, stage_d_, stage_v_, stage_a_, t, rec_);
    const RunState x{t, ws_, rec_, stage_d_, stage_v_, stage_a_, steps};
    for (RunObserver* o : stage_obs_)
      if (!o->stage(x)) {
        fail(o->stopMessage());
        return false;
      }
  }
  return true;
}

// One inner step to tb: the events inside (ta, tb] in time order, then tb itself.
bool Stepper::stepTo(double tb) {
  const double ta = integ_.t();
  // Events inside (ta, tb], in time order: contact switch points (one-sided limits and the
  // velocity jump) and the motion's breakpoints (s'' jumps: the step ends there and the
  // integrator restarts, so no step straddles a discontinuity of the coefficients).
  events_.clear();
  // Element boundaries and rail ends, and the kinks of a piecewise-linear profile (where the
  // wheel's slope r_s jumps: the same one-sided limits and velocity update).
  std::vector<double>& points = points_;
  switch_table_.find(motion_.s(ta), motion_.s(tb), points);  // ck.switchPoints, from a table
  if (model_.irregular()) {
    const std::vector<double> kinks = profileKinks(model_, motion_.s(ta), motion_.s(tb));
    if (!kinks.empty()) {
      points.insert(points.end(), kinks.begin(), kinks.end());
      std::sort(points.begin(), points.end());
      points.erase(std::unique(points.begin(), points.end(),
                               [](double a, double b) { return std::abs(a - b) <= 1e-12 * (1 + std::abs(a)); }),
                   points.end());
    }
  }
  for (double s_e : points) {
    const double fa = motion_.s(ta) - s_e, fb = motion_.s(tb) - s_e;
    const double tol = 1e-12 * (1 + std::abs(s_e));  // as ContactKinematics::switchPoints
    const bool at_end = std::abs(fb) <= tol;
    if (!at_end && fa != 0 && (fa > 0) == (fb > 0)) continue;  // not crossed monotonically here
    events_.push_back({at_end ? tb : crossingTime(motion_, s_e, ta, tb), true, s_e});
  }
  // (ta, tb]: breakpoints() gives the open interval, and a breakpoint ON the grid point tb (an
  // acceleration phase starting at a whole number of steps) must end this step with the left
  // limit of s'' too - else the step sees the value after it (first order).
  for (double tbp : motion_.breakpoints(ta, std::nextafter(tb, std::numeric_limits<double>::infinity())))
    events_.push_back({tbp, false, 0.0});
  // At equal times the breakpoint goes first: its step ends with the left limit of s'' (a
  // switch point processed first would end the step with the value after the breakpoint).
  std::stable_sort(events_.begin(), events_.end(), [](const Event& a, const Event& b) {
    return a.t < b.t || (a.t == b.t && !a.contact && b.contact);
  });
  for (const Event& ev : events_) {
    const Side side_before = ev.contact ? opposite(sideEntered(motion_.sDot(ev.t))) : sys_.side;
    if (!reach(ev, side_before)) return false;
    if (ev.contact) switchPoint(ev.t, ev.s_e, side_before);
    else breakpoint(ev.t);
  }
  if (tb > integ_.t()) {
    const StepStatus st = integ_.advanceTo(tb);
    if (!st.ok) {
      if (!st.stopped) fail(sys_.error.empty() ? st.message : sys_.error);  // else an observer did
      return false;
    }
    if (!stages()) return false;
  }
  sample(tb, sys_.side);
  return advanceObservers(state(tb, sampled(), integ_.a()));
}

// Integrate up to the event (if it is ahead) and close the interval of the power grid there,
// with the state on the side the step came from.
bool Stepper::reach(const Event& ev, Side side_before) {
  const double te = ev.t;
  if (!(te > integ_.t())) return true;
  sys_.side = side_before;
  if (!ev.contact) sys_.left_limit_at = te;
  const StepStatus st = integ_.advanceTo(te);
  sys_.left_limit_at = std::numeric_limits<double>::quiet_NaN();
  if (!st.ok) {
    if (!st.stopped) fail(sys_.error.empty() ? st.message : sys_.error);  // else an observer did
    return false;
  }
  if (!stages()) return false;
  if (ev.contact) {
    sample(te, side_before);
    return advanceObservers(state(te, sampled(), integ_.a()));
  }
  // The powers just before the breakpoint: s'' from the left and the acceleration that goes
  // with it (the integrator's a() at te already uses the value after).
  const double sdd_left = motion_.sDdot(te - 1e-12 * (1 + std::abs(te)));
  evaluate(model_, ws_, motion_.s(te), motion_.sDot(te), sdd_left, te, sys_.side);
  const Eigen::VectorXd a_left = ws_.M0.ldlt().solve(ws_.F - ws_.C * integ_.v() - ws_.K * integ_.d());
  recover(model_, ws_, integ_.d(), integ_.v(), a_left, te, rec_);
  return advanceObservers(state(te, ws_, a_left));
}

// A breakpoint of the motion: restart with the acceleration after it.
void Stepper::breakpoint(double te) {
  integ_.reset(integ_.d(), integ_.v());
  sample(te, sys_.side);  // the powers after it (s'' jumped; F_c with it)
  for (RunObserver* o : obs_) o->restart(state(te, sampled(), integ_.a()));
}

// A contact switch point s_e at te: both sides of it (ws_b_ behind, ws_ ahead), the rail-end
// check, and the velocity update (plastic impulse along the constraint) when it is asked for.
void Stepper::switchPoint(double te, double s_e, Side side_before) {
  const ContactKinematics& ck = model_.contact();
  const double sd = motion_.sDot(te), sdd = motion_.sDdot(te);
  // Both sides' M0, C, K only where they change with s (evaluateReusing): moving forces keep
  // the run's constant matrices, and a switch point costs the stencils and the load.
  if (jump_solver_) {  // the structured path: the rows and F (the velocity update has its own M0)
    evaluateRows(model_, ws_b_, s_e, sd, sdd, te, side_before);
    evaluateRows(model_, ws_, s_e, sd, sdd, te, opposite(side_before));
  } else {
    evaluateReusing(model_, ws_b_, s_e, sd, sdd, te, side_before);
    evaluateReusing(model_, ws_, s_e, sd, sdd, te, opposite(side_before));
  }
  SwitchEvent e;
  e.t = te;
  e.s = s_e;
  for (int w = 0; w < ck.numWheels(); ++w) e.enters_or_leaves = e.enters_or_leaves || entersOrLeaves(ws_b_, ws_, w);
  recover(model_, ws_b_, integ_.d(), integ_.v(), integ_.a(), te, rec_);
  const double ke_before = rec_.kinetic;  // before the update (noteDisplacedRailEnds reuses rec_)
  for (RunObserver* o : obs_) o->beforeSwitch(state(te, ws_b_, integ_.a()));
  noteDisplacedRailEnds(model_, ws_b_, ws_, integ_.d(), integ_.v(), integ_.a(), te, rec_, res_.notes);
  if (!run_.velocity_jumps) {
    sys_.side = opposite(side_before);
    recover(model_, ws_, integ_.d(), integ_.v(), integ_.a(), te, rec_);
    for (RunObserver* o : obs_) o->afterSwitch(state(te, ws_, integ_.a()), e);
    return;
  }
  Eigen::VectorXd v = integ_.v();
  const double dissipated = jump_solver_ ? jump_solver_->velocityJump(ws_b_, ws_, sd, integ_.d(), v)
                                         : velocityJump(model_, ws_b_, ws_, sd, integ_.d(), v);
  const double jump = (v - integ_.v()).norm();
  res_.velocity_updates++;
  sys_.side = opposite(side_before);
  integ_.reset(integ_.d(), v);
  sample(te, opposite(side_before));
  const double dW = rec_.kinetic - ke_before;
  e.velocity_update = true;
  e.kinetic_before = ke_before;
  e.kinetic_after = rec_.kinetic;
  e.dissipated = dissipated;
  // Counted and noted only when it matters: an energy effect above the round-off of the update
  // (kJumpEnergyShare of the kinetic energy, travel included). |delta eta'| alone does not say
  // it: a point-mass wheel's velocity is not in eta.
  if (std::abs(dW) + dissipated > kJumpEnergyShare * std::max(ke_before, rec_.kinetic)) {
    res_.velocity_jumps++;
    res_.max_velocity_jump = std::max(res_.max_velocity_jump, jump);
    jump_log_.add(model_, ws_b_, sampled(), te, jump, dW, dissipated, res_.velocity_jump_events);
  }
  for (RunObserver* o : obs_) o->afterSwitch(state(te, sampled(), integ_.a()), e);
}

}  // namespace flextrack::detail
