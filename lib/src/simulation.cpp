#include "flextrack/simulation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "energy_balance.hpp"
#include "run_setup.hpp"
#include "switch_points.hpp"
#include "momentum.hpp"

namespace flextrack {
using detail::EnergyBalance;
using detail::crossingTime;
using detail::entersOrLeaves;
using detail::noteDisplacedRailEnds;
using detail::noteEntriesAndExits;
using detail::ProbeRows;
using detail::probeRows;
using detail::initialDisplacement;
using detail::refuseSlowExplicit;
namespace {

/// Eq. (62) with s(t) prescribed, as a SecondOrderSystem. evaluate() never throws (it may be
/// called from GSL's C code): a wheel beyond all track sets `error` and returns NaN, which the
/// integrators report as a failed step.
class ReducedSystem final : public SecondOrderSystem {
 public:
  ReducedSystem(const ReducedModel& model, const MotionProfile& motion, const TermSet& terms)
      : model_(model), motion_(motion), ws_(model) {
    ws_.terms = terms;
  }
  int size() const override { return model_.size(); }
  void evaluate(double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C, Eigen::Ref<Eigen::MatrixXd> K,
                Eigen::Ref<Eigen::VectorXd> F) override {
    const double s = motion_.s(t);
    for (int k = 0; k < model_.contact().numWheels(); ++k) {
      if (model_.contact().zone(k, s) == TrackZone::Beyond) {
        if (error.empty()) {
          std::ostringstream os;
          os << "wheel " << k << " is beyond all track at t = " << t << " s (s = " << s << " m)";
          error = os.str();
        }
        const double nan = std::numeric_limits<double>::quiet_NaN();
        M.setConstant(nan);
        C.setConstant(nan);
        K.setConstant(nan);
        F.setConstant(nan);
        return;
      }
    }
    // At a motion breakpoint reached from the left, s'' takes its left limit (the step that
    // ends there belongs to the phase before it).
    const double sdd = t == left_limit_at ? motion_.sDdot(t - 1e-12 * (1 + std::abs(t))) : motion_.sDdot(t);
    flextrack::evaluate(model_, ws_, s, motion_.sDot(t), sdd, t, side);
    M = ws_.M0;
    C = ws_.C;
    K = ws_.K;
    F = ws_.F;
  }
  int side = +1;
  double left_limit_at = std::numeric_limits<double>::quiet_NaN();
  std::string error;

 private:
  const ReducedModel& model_;
  const MotionProfile& motion_;
  Workspace ws_;
};

const char* kAxis = "xyz";

// The terms asked for, less those the model cannot have (their blocks are zero or absent).
TermSet restrictTerms(const TermSet& asked, const TermSet& possible) {
  TermSet t = asked;
  t.structure_damping = asked.structure_damping && possible.structure_damping;
  t.vehicle_damping = asked.vehicle_damping && possible.vehicle_damping;
  t.vehicle_contact_damping = asked.vehicle_contact_damping && possible.vehicle_contact_damping;
  t.k_alpha = asked.k_alpha && possible.k_alpha;
  t.vehicle_modes = possible.vehicle_modes;  // the eta_2 block is part of the state, not a term
  t.k0_tilde = asked.k0_tilde && possible.k0_tilde;
  t.k_alpha_tilde = false;
  t.k_beta_tilde = asked.k_beta_tilde && possible.k_beta_tilde;
  t.k_gamma_tilde = asked.k_gamma_tilde && possible.k_gamma_tilde;
  t.time_loads = possible.time_loads;  // loads are the scene's input
  return t;
}

}  // namespace

TermSet termsForRun(const ReducedModel& model, const MotionProfile& motion, double t0, double t1) {
  TermSet T = model.modelTerms();
  // s' and s'' sampled on a fine grid plus the profile's breakpoints: a term is dropped only
  // when its factor is zero at every sample (constant speed: s'' == 0 identically).
  bool moving = false, accel = false;
  std::vector<double> ts = motion.breakpoints(t0, t1);
  const int n = 2000;
  for (int i = 0; i <= n; ++i) ts.push_back(t0 + (t1 - t0) * i / n);
  for (double t : ts) {
    moving = moving || motion.sDot(t) != 0.0;
    accel = accel || (!motion.constantSpeed() && motion.sDdot(t) != 0.0);
  }
  T.motion_damping = moving;
  T.k_gamma = moving;
  T.k_alpha = T.k_alpha && moving;
  T.k_alpha_tilde = T.k_alpha_tilde && moving;
  T.k_beta = accel;
  T.k_beta_tilde = T.k_beta_tilde && accel;
  return T;
}

RunResult simulate(const ReducedModel& model, const RunSpec& run) {
  if (!run.motion) throw std::invalid_argument("motion: none given, expected a motion profile");
  if (!(std::isfinite(run.t_start) && std::isfinite(run.t_end)) || !(run.t_end > run.t_start)) {
    std::ostringstream os;
    os << "time.end: found " << run.t_end << " s with time.start " << run.t_start << " s, expected end > start";
    throw std::invalid_argument(os.str());
  }
  if (!(run.output_dt >= 0) || !std::isfinite(run.output_dt))
    throw std::invalid_argument("output.dt: found " + std::to_string(run.output_dt) + ", expected >= 0 [s]");
  const MotionProfile& motion = *run.motion;
  const int m1 = model.m1(), m2 = model.m2(), n = model.size(), nc = model.nc(), dim = model.dim();
  const ContactKinematics& ck = model.contact();

  RunResult res;
  res.build_seconds = model.buildSeconds();
  res.terms = termsForRun(model, motion, run.t_start, run.t_end);
  if (run.terms) res.terms = restrictTerms(*run.terms, model.modelTerms());
  std::unique_ptr<Integrator> integ = makeIntegrator(run.integrator);
  res.integrator = integ->describe();

  // Probes: each a fixed linear functional of eta (precomputed rows, O(m) per sample).
  res.columns = {"t [s]", "tau [-]", "s [m]"};
  const std::vector<ProbeRows> prow = probeRows(model, run, res.columns);
  if (run.wheel_forces)
    for (int k = 0; k < ck.numWheels(); ++k)
      for (int c = 0; c < dim; ++c) res.columns.push_back("F_w" + std::to_string(k) + "_" + kAxis[c] + " [N]");
  if (run.wheel_forces)  // 1: wheel k on the structure (F_wk is on it), 0: on the rigid track
    for (int k = 0; k < ck.numWheels(); ++k) res.columns.push_back("on_w" + std::to_string(k) + " [-]");
  // Linear and angular momentum of both bodies and the angular-momentum balance
  // L - L0 - integral of dL/dt - jumps at the rail ends (momentum.hpp).
  std::unique_ptr<detail::MomentumBalance> mom;
  int n_lin = 0, n_ang = 0;
  if (run.momentum) {
    mom = std::make_unique<detail::MomentumBalance>(model);
    n_lin = mom->numLinear();
    n_ang = mom->numAngular();
    for (const std::string& c : mom->linearNames()) res.columns.push_back(c);
    for (const std::string& c : mom->angularNames()) res.columns.push_back(c);
    for (const std::string& c : mom->angularNames())
      res.columns.push_back(c.substr(0, c.find(' ')) + "_residual [N m s]");
  }
  if (run.energy) {
    res.columns.push_back("E [J]");
    res.columns.push_back("W_drive [J]");
    res.columns.push_back("W_jumps [J]");
    res.columns.push_back("E_residual [J]");
  }

  // Initial state.
  Eigen::VectorXd d0 = Eigen::VectorXd::Zero(n), v0 = Eigen::VectorXd::Zero(n);
  const double t0 = run.t_start;
  const double sd0 = motion.sDot(t0);
  const int dir = sd0 < 0 ? -1 : +1;
  Workspace ws(model), ws_b(model);
  ws.terms = res.terms;
  ws_b.terms = res.terms;
  for (int k = 0; k < ck.numWheels(); ++k)
    if (ck.zone(k, motion.s(t0)) == TrackZone::Beyond)
      throw std::invalid_argument("motion: wheel " + std::to_string(k) + " starts beyond all track at s = " +
                                  std::to_string(motion.s(t0)) + " m");
  d0 = initialDisplacement(model, run, ws, dir);

  if (run.integrator.kind == IntegratorKind::RungeKutta) refuseSlowExplicit(model, run, ws, dir);

  ReducedSystem sys(model, motion, res.terms);
  sys.side = dir;
  integ->initialize(sys, t0, d0, v0);
  Recovered rec(model);

  // Output and inner grids: fixed-step methods sample every inner step for the power
  // integrals; the output interval is a whole number of inner steps.
  const bool fixed = run.integrator.kind == IntegratorKind::GeneralizedAlpha || run.integrator.kind == IntegratorKind::Newmark;
  const double out_dt = run.output_dt > 0 ? run.output_dt : run.integrator.dt;
  const int n_sub = fixed ? std::max(1, static_cast<int>(std::ceil(out_dt / run.integrator.dt - 1e-9))) : 1;
  const long n_out = std::max(1L, static_cast<long>(std::ceil((run.t_end - t0) / out_dt - 1e-9)));

  EnergyBalance energy(model, motion, run.t_start, run.t_end, fixed);
  // Angular momentum balance: L0, the integral of dL/dt (trapezoidal, on the power grid), the
  // jumps where a wheel enters or leaves the structure (the fixed track's impulse), and the
  // torque at the last sample.
  Eigen::VectorXd L0 = Eigen::VectorXd::Zero(n_ang), L_torque = L0, L_jump = L0, tau_prev = L0, tau_now = L0,
                  L_before = L0, L_after = L0;
  auto sample = [&](double t, int side) {
    evaluate(model, ws, motion.s(t), motion.sDot(t), motion.sDdot(t), t, side);
    recover(model, ws, integ->d(), integ->v(), integ->a(), t, rec);
  };
  auto tau = [&](double t) {
    if (!(run.tau_length > 0)) return 0.0;
    return (run.tau_speed > 0 ? run.tau_speed * (t - t0) : motion.s(t) - motion.s(t0)) / run.tau_length;
  };
  auto record = [&](double t) -> bool {
    Eigen::VectorXd row(res.columns.size());
    int c = 0;
    row(c++) = t;
    row(c++) = tau(t);
    row(c++) = motion.s(t);
    const Eigen::VectorXd& eta = integ->d();
    const Eigen::VectorXd q2b_el = rec.q2b - ws.s * model.pdir();
    for (const ProbeRows& r : prow) row(c++) = r.r1.dot(eta.head(m1)) + r.rc.dot(q2b_el) + r.rn.dot(eta.tail(m2));
    if (run.wheel_forces)
      for (int k = 0; k < nc; ++k) row(c++) = rec.contact_force(k);
    if (run.wheel_forces)
      for (int k = 0; k < ck.numWheels(); ++k) row(c++) = ws.stencils[k].zone == TrackZone::Structure ? 1.0 : 0.0;
    if (mom) {
      mom->linear(rec, integ->v(), row.segment(c, n_lin));
      c += n_lin;
      mom->angular(ws, rec, integ->d(), integ->v(), row.segment(c, n_ang));
      row.segment(c + n_ang, n_ang) = row.segment(c, n_ang) - L0 - L_torque - L_jump;
      c += 2 * n_ang;
    }
    const double residual = energy.residual(rec);
    if (run.energy) {
      row(c++) = rec.kinetic + rec.potential;
      row(c++) = energy.driveWork();
      row(c++) = energy.jumpWork();
      row(c++) = residual;
    }
    if (!row.allFinite() || !std::isfinite(residual)) return false;
    if (!energy.check(t, integ->stats().steps, rec)) return false;
    res.rows.push_back(std::move(row));
    return true;
  };
  double t_prev = t0;
  auto accumulate = [&](double t) {  // trapezoidal rule on the powers and torques over (t_prev, t]
    const double h = t - t_prev;
    t_prev = t;
    energy.accumulate(t, rec);
    if (mom) {
      mom->torque(ws, rec, integ->d(), integ->v(), t, tau_now);
      L_torque += 0.5 * h * (tau_prev + tau_now);
      tau_prev = tau_now;
    }
  };
  // The torque after an event (s'' or the contact changed): the start of the next interval.
  auto restart_torque = [&](double t) {
    if (mom) mom->torque(ws, rec, integ->d(), integ->v(), t, tau_prev);
  };
  auto fail = [&](const std::string& why) {
    res.ok = false;
    res.message = why;
  };

  const auto wall0 = std::chrono::steady_clock::now();
  sample(t0, dir);
  energy.start(t0, rec);
  if (mom) {
    mom->angular(ws, rec, integ->d(), integ->v(), L0);
    restart_torque(t0);
  }
  if (!record(t0)) fail("non-finite initial state at t = " + std::to_string(t0) + " s");

  for (long k = 1; k <= n_out && res.ok; ++k) {
    const double t_out = k == n_out ? run.t_end : t0 + k * out_dt;
    const double t_seg0 = integ->t();
    for (int j = 1; j <= n_sub && res.ok; ++j) {
      const double tb = j == n_sub ? t_out : t_seg0 + (t_out - t_seg0) * j / n_sub;
      const double ta = integ->t();
      // Events inside (ta, tb], in time order: contact switch points (one-sided limits and
      // the velocity jump) and the motion's breakpoints (s'' jumps: the step ends there and
      // the integrator restarts, so no step straddles a discontinuity of the coefficients).
      struct Event {
        double t;
        bool contact;
        double s_e;
      };
      std::vector<Event> events;
      for (double s_e : ck.switchPoints(motion.s(ta), motion.s(tb))) {
        const double fa = motion.s(ta) - s_e, fb = motion.s(tb) - s_e;
        const double tol = 1e-12 * (1 + std::abs(s_e));  // as ContactKinematics::switchPoints
        const bool at_end = std::abs(fb) <= tol;
        if (!at_end && fa != 0 && (fa > 0) == (fb > 0)) continue;  // not crossed monotonically here
        events.push_back({at_end ? tb : crossingTime(motion, s_e, ta, tb), true, s_e});
      }
      // (ta, tb]: breakpoints() gives the open interval, and a breakpoint ON the grid point tb
      // (an acceleration phase starting at a whole number of steps) must end this step with
      // the left limit of s'' too - else the step sees the value after it (first order).
      for (double tbp : motion.breakpoints(ta, std::nextafter(tb, std::numeric_limits<double>::infinity())))
        events.push_back({tbp, false, 0.0});
      // At equal times the breakpoint goes first: its step ends with the left limit of s'' (a
      // switch point processed first would end the step with the value after the breakpoint).
      std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
        return a.t < b.t || (a.t == b.t && !a.contact && b.contact);
      });
      for (const Event& ev : events) {
        const double te = ev.t;
        const int side_before = ev.contact ? (motion.sDot(te) < 0 ? +1 : -1) : sys.side;
        if (te > integ->t()) {
          sys.side = side_before;
          if (!ev.contact) sys.left_limit_at = te;
          const StepStatus st = integ->advanceTo(te);
          sys.left_limit_at = std::numeric_limits<double>::quiet_NaN();
          if (!st.ok) {
            fail(sys.error.empty() ? st.message : sys.error);
            break;
          }
          if (ev.contact) {
            sample(te, side_before);
          } else {
            // The powers just before the breakpoint: s'' from the left and the acceleration
            // that goes with it (the integrator's a() at te already uses the value after).
            const double sdd_left = motion.sDdot(te - 1e-12 * (1 + std::abs(te)));
            evaluate(model, ws, motion.s(te), motion.sDot(te), sdd_left, te, sys.side);
            const Eigen::VectorXd a_left = ws.M0.ldlt().solve(ws.F - ws.C * integ->v() - ws.K * integ->d());
            recover(model, ws, integ->d(), integ->v(), a_left, te, rec);
          }
          accumulate(te);
        }
        if (!ev.contact) {  // restart with the acceleration after the breakpoint
          integ->reset(integ->d(), integ->v());
          sample(te, sys.side);  // the powers after it (s'' jumped; F_c with it)
          energy.restart(rec);
          restart_torque(te);
          continue;
        }
        const double s_e = ev.s_e;
        // Both sides of the switch point: ws_b behind it, ws (after) ahead of it. Used by the
        // rail-end check below and by the velocity update.
        const double sd = motion.sDot(te), sdd = motion.sDdot(te);
        evaluate(model, ws_b, s_e, sd, sdd, te, side_before);
        Workspace& after = ws;
        evaluate(model, after, s_e, sd, sdd, te, -side_before);
        bool enters_or_leaves = false;
        for (int w = 0; w < ck.numWheels(); ++w) enters_or_leaves = enters_or_leaves || entersOrLeaves(ws_b, after, w);
        if (mom) {
          recover(model, ws_b, integ->d(), integ->v(), integ->a(), te, rec);
          mom->angular(ws_b, rec, integ->d(), integ->v(), L_before);
        }
        // After the switch point (and its velocity update): a wheel entering or leaving the
        // structure takes an impulse from the fixed track, booked as a jump of L.
        auto after_switch = [&]() {
          if (!mom) return;
          mom->angular(ws, rec, integ->d(), integ->v(), L_after);
          if (enters_or_leaves) L_jump += L_after - L_before;
          restart_torque(te);
        };
        noteDisplacedRailEnds(model, ws_b, after, integ->d(), integ->v(), integ->a(), te, rec, res.notes);
        if (!run.velocity_jumps) {
          sys.side = -side_before;
          if (mom) {
            recover(model, after, integ->d(), integ->v(), integ->a(), te, rec);
            after_switch();
          }
          continue;
        }
        // Velocity update across the switch point (plastic impulse along the constraint).
        Eigen::VectorXd v = integ->v();
        recover(model, ws_b, integ->d(), v, integ->a(), te, rec);
        const double ke_before = rec.kinetic;
        const double dissipated = velocityJump(model, ws_b, after, sd, integ->d(), v);
        const double jump = (v - integ->v()).norm();
        res.velocity_updates++;
        sys.side = -side_before;
        integ->reset(integ->d(), v);
        sample(te, -side_before);
        const double dW = rec.kinetic - ke_before;
        energy.jump(ke_before, rec.kinetic, dissipated);
        energy.restart(rec);
        // Counted and noted only when it matters: an energy effect above the round-off of the
        // update (kJumpEnergyShare of the kinetic energy, travel included). |delta eta'| alone
        // does not say it: a point-mass wheel's velocity is not in eta.
        if (std::abs(dW) + dissipated > detail::kJumpEnergyShare * std::max(ke_before, rec.kinetic)) {
          res.velocity_jumps++;
          res.max_velocity_jump = std::max(res.max_velocity_jump, jump);
          noteEntriesAndExits(model, ws_b, after, te, dW, dissipated, jump, res.notes);
        }
        after_switch();
      }
      if (!res.ok) break;
      if (tb > integ->t()) {
        const StepStatus st = integ->advanceTo(tb);
        if (!st.ok) {
          fail(sys.error.empty() ? st.message : sys.error);
          break;
        }
      }
      sample(tb, sys.side);
      accumulate(tb);
    }
    if (!res.ok) break;
    if (!record(t_out)) {
      if (!energy.growthMessage().empty()) {
        fail(energy.growthMessage());
        break;
      }
      std::ostringstream os;
      os << "non-finite value in the output at t = " << t_out << " s (step " << integ->stats().steps
         << "): the integration is unstable; reduce the step or use generalized-alpha";
      fail(os.str());
    }
  }
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  res.stats = integ->stats();
  energy.finish(res);
  return res;
}

}  // namespace flextrack
