#include "flextrack/simulation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "momentum.hpp"

namespace flextrack {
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

// Wheel w is on the structure on one side of a switch point and on rigid track on the other.
bool entersOrLeaves(const Workspace& before, const Workspace& after, int w) {
  const TrackZone zb = before.stencils[w].zone, za = after.stencils[w].zone;
  return zb != za && (zb == TrackZone::Structure || za == TrackZone::Structure);
}

// Root of s(t) = s_e in [ta, tb] by bisection (s monotone there): 60 halvings reach the
// double-precision resolution of any interval.
double crossingTime(const MotionProfile& m, double s_e, double ta, double tb) {
  double fa = m.s(ta) - s_e;
  if (fa == 0) return ta;
  for (int it = 0; it < 200 && tb - ta > 1e-15 * std::max(1.0, std::abs(tb)); ++it) {
    const double tm = 0.5 * (ta + tb);
    const double fm = m.s(tm) - s_e;
    if ((fm > 0) == (fa > 0)) {
      ta = tm;
      fa = fm;
    } else {
      tb = tm;
    }
  }
  return tb;
}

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

/// A velocity update matters (is counted and noted) when its energy effect, |Delta KE| plus
/// its plastic loss, exceeds this share of the kinetic energy (the travel's included): below
/// it the update is the round-off of its own solve (cond(M0) x 1e-16 ~ 1e-12 on the scenes).
constexpr double kJumpEnergyShare = 1e-9;

// The work of the velocity updates, stated when it matters: more than 1e-3 of the peak
// vibration energy (the energy balance itself is closed to ~1e-6 of it at the scenes' steps,
// so such a share is the update's, not round-off or truncation), and above the round-off of
// the kinetic energy (an axially soft beam has next to no vibration energy to compare with).
void noteJumpWork(RunResult& res, double ke_max) {
  const double share = std::max(std::abs(res.work_jumps), res.jump_dissipation);
  if (res.velocity_jumps == 0 || !(share > 1e-3 * res.vibration_energy_max) || !(share > kJumpEnergyShare * ke_max))
    return;
  std::ostringstream os;
  os << "the velocity updates at " << res.velocity_jumps << " switch points changed the kinetic energy by W_jumps = "
     << res.work_jumps << " J (plastic loss " << res.jump_dissipation << " J, the rest the travel's impulsive work), "
     << 100 * share / res.vibration_energy_max
     << " % of the peak vibration energy: each is a plastic impulse where G_s jumps (docs/theory.md, \"Velocity "
        "updates\"); on element boundaries it is an artefact of the axial interpolation";
  res.notes.push_back(os.str());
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
  const FeModel& s1 = model.spec().structure;
  const FeModel& s2 = model.spec().vehicle;
  const Eigen::MatrixXd& phi1 = model.structureModes().phi;
  const VehicleReduction& red = model.vehicleReduction();

  RunResult res;
  res.build_seconds = model.buildSeconds();
  res.terms = termsForRun(model, motion, run.t_start, run.t_end);
  if (run.terms) res.terms = restrictTerms(*run.terms, model.modelTerms());
  std::unique_ptr<Integrator> integ = makeIntegrator(run.integrator);
  res.integrator = integ->describe();

  // Probes: each a fixed linear functional of eta (precomputed rows, O(m) per sample).
  struct ProbeRows {
    Eigen::VectorXd r1, rc, rn;  // on eta_1, on q_2b (elastic part), on eta_2
  };
  std::vector<ProbeRows> prow;
  res.columns = {"t [s]", "tau [-]", "s [m]"};
  for (size_t j = 0; j < run.probes.size(); ++j) {
    const Probe& p = run.probes[j];
    const std::string name = "output.probes[" + std::to_string(j) + "]";
    ProbeRows r{Eigen::VectorXd::Zero(m1), Eigen::VectorXd::Zero(nc), Eigen::VectorXd::Zero(m2)};
    if (p.component < 0 || p.component > 5)
      throw std::invalid_argument(name + ".component: found " + std::to_string(p.component) + ", expected 0..5");
    if (p.kind == Probe::Kind::StructureDof || p.kind == Probe::Kind::VehicleDof) {
      const FeModel& body = p.kind == Probe::Kind::StructureDof ? s1 : s2;
      if (p.node < 0 || p.node >= body.numNodes())
        throw std::invalid_argument(name + ".node: found " + std::to_string(p.node) + ", expected a node in [0, " +
                                    std::to_string(body.numNodes()) + ")");
      const int d = body.dof(p.node, p.component);
      if (d >= 0) {
        if (p.kind == Probe::Kind::StructureDof) {
          r.r1 = phi1.row(d).transpose();
        } else {
          r.rc = red.phiTilde2.row(d).transpose();
          r.rn = red.phi2n.row(d).transpose();
        }
      }
    } else {
      if (p.rail < 0 || p.rail >= static_cast<int>(ck.rails().size()))
        throw std::invalid_argument(name + ".rail: found " + std::to_string(p.rail) + ", expected a rail index");
      const double L = ck.stations(p.rail).back();
      if (!(p.position >= 0 && p.position <= L))
        throw std::invalid_argument(name + ".position: found " + std::to_string(p.position) + " m, expected 0.." +
                                    std::to_string(L) + " m along the rail");
      if (p.component > 2) throw std::invalid_argument(name + ".component: rail points give translations only");
      WheelStencil st;
      ck.railPointStencil(p.rail, p.position, +1, st);
      for (int c = 0; c < 12; ++c)
        if (st.dof[c] >= 0) r.r1 += st.N(p.component, c) * phi1.row(st.dof[c]).transpose();
    }
    prow.push_back(std::move(r));
    res.columns.push_back((p.label.empty() ? "probe" + std::to_string(j) : p.label) +
                          (p.component > 2 ? " [rad]" : " [m]"));
  }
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
  switch (run.initial.kind) {
    case InitialState::Kind::Rest:
      break;
    case InitialState::Kind::Static: {
      if (model.structureModes().rigid > 0)
        throw std::invalid_argument("initial.type: 'static' needs a supported structure, found " +
                                    std::to_string(model.structureModes().rigid) + " rigid-body modes");
      evaluate(model, ws, motion.s(t0), 0.0, 0.0, t0, dir);
      d0 = ws.K.partialPivLu().solve(ws.F);
      break;
    }
    case InitialState::Kind::Mode: {
      const int j = model.structureModes().rigid + run.initial.mode - 1;
      if (run.initial.mode < 1 || j >= m1)
        throw std::invalid_argument("initial.mode: found " + std::to_string(run.initial.mode) +
                                    ", expected a flexible mode in 1.." +
                                    std::to_string(m1 - model.structureModes().rigid) + " of the kept modes");
      double peak = 0, signed_peak = 0;
      for (int node = 0; node < s1.numNodes(); ++node)
        for (int c = 0; c < 3; ++c) {
          const int d = s1.dof(node, c);
          if (d >= 0 && std::abs(phi1(d, j)) > peak) {
            peak = std::abs(phi1(d, j));
            signed_peak = phi1(d, j);
          }
        }
      if (peak == 0) throw std::invalid_argument("initial.mode: the mode has no translation");
      d0(j) = run.initial.amplitude / signed_peak;  // largest translation = +amplitude
      break;
    }
  }

  // Explicit Runge-Kutta is only conditionally stable: its step must stay below about
  // 2.8 / omega_max (the imaginary-axis stability limit of 4th/5th-order explicit pairs;
  // 2 sqrt(2) for classical RK4). Refuse a run that would need more steps than allowed,
  // naming the limit and the mode, instead of letting the adaptive control crawl.
  if (run.integrator.kind == IntegratorKind::RungeKutta) {
    evaluate(model, ws, motion.s(t0), sd0, motion.sDdot(t0), t0, dir);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(ws.K, ws.M0, Eigen::EigenvaluesOnly);
    const double lmax = es.info() == Eigen::Success ? es.eigenvalues().maxCoeff() : 0.0;
    if (lmax > 0) {
      const double wmax = std::sqrt(lmax);
      const double h_stable = 2.8 / wmax;
      const double steps = (run.t_end - t0) / h_stable;
      if (steps > run.explicit_step_limit) {
        std::ostringstream os;
        os << "integrator.type: explicit Runge-Kutta needs steps below its stability limit " << h_stable
           << " s, set by the highest mode kept (mode " << model.size() << " of the reduced system, omega = " << wmax
           << " rad/s): about " << static_cast<long long>(steps) << " steps for this run, more than the limit "
           << static_cast<long long>(run.explicit_step_limit)
           << "; use generalized_alpha or bdf (unconditionally stable), or keep fewer modes";
        throw std::invalid_argument(os.str());
      }
    }
  }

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

  std::string growth_message;
  // Energy floor of the growth bound: the vehicle's travel kinetic energy 1/2 m v_max^2
  // (m = p_s^T Mcc p_s, the vehicle mass along the track), so that the onset of a run from
  // rest, where every energy is tiny, is not taken for growth.
  double E_floor = 0;
  const double m_travel = model.pdir().dot(model.MccP());  // the vehicle's mass along the track
  {
    double vmax = 0;
    std::vector<double> ts = motion.breakpoints(run.t_start, run.t_end);
    for (int i = 0; i <= 200; ++i) ts.push_back(run.t_start + (run.t_end - run.t_start) * i / 200);
    for (double t : ts) vmax = std::max(vmax, std::abs(motion.sDot(t)));
    E_floor = 0.5 * m_travel * vmax * vmax;
  }
  // E_scale: the growth stop's scale (total energies and works, the travel included, so that it
  // does not fire on the exchange of a large travel energy); res.energy_scale: the balance's.
  double E0 = 0, W_drive = 0, W_load = 0, W_damp = 0, W_jump = 0, E_scale = 0;
  double ke_max = 0;  // largest kinetic energy at a velocity update [J]
  double P_prev = 0, Pd_prev = 0, Pl_prev = 0;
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
    const double E = rec.kinetic + rec.potential;
    const double residual = (E - E0) - (W_drive + W_load - W_damp + W_jump);
    if (run.energy) {
      row(c++) = E;
      row(c++) = W_drive;
      row(c++) = W_jump;
      row(c++) = residual;
    }
    if (!row.allFinite() || !std::isfinite(residual)) return false;
    E_scale = std::max({E_scale, std::abs(E - E0), std::abs(W_drive), std::abs(W_damp), rec.kinetic});
    res.vibration_energy_max = std::max(res.vibration_energy_max, rec.vibration);
    // The drive's work beyond the change of the travel's kinetic energy: what it exchanges with
    // the vibration (and gravity), the travel itself left out.
    const double sd_t = motion.sDot(t);
    const double W_exchanged = W_drive - 0.5 * m_travel * (sd_t * sd_t - sd0 * sd0);
    res.energy_scale = std::max({res.energy_scale, rec.vibration, std::abs(W_damp), std::abs(W_load),
                                 std::abs(W_jump), std::abs(W_exchanged)});
    {
      // The balance is checked whether or not its columns are written: a run with
      // "energy": false must not be trusted more than one with them.
      const double r = std::abs(residual);
      res.energy_balance_max = std::max(res.energy_balance_max, r);
      // Growth bound: with fixed-step methods the powers are integrated every step, so an
      // energy balance off by more than half the energy scale means the solution is growing
      // (an unstable step) - stop instead of writing numbers that look right.
      if (fixed && r > 0.5 * std::max(E_scale, E_floor)) {
        std::ostringstream os;
        os << "energy balance violated at t = " << t << " s (step " << integ->stats().steps << "): residual " << r
           << " J against an energy scale of " << E_scale
           << " J; the integration is unstable or the step is too large for the modes kept";
        growth_message = os.str();
        return false;
      }
    }
    res.rows.push_back(std::move(row));
    return true;
  };
  double t_prev = t0;
  auto accumulate = [&](double t) {  // trapezoidal rule on the powers over (t_prev, t]
    const double h = t - t_prev;
    t_prev = t;
    W_drive += 0.5 * h * (P_prev + rec.drive_power);
    W_load += 0.5 * h * (Pl_prev + rec.load_power);
    W_damp += 0.5 * h * (Pd_prev + rec.damping_power);
    P_prev = rec.drive_power;
    Pl_prev = rec.load_power;
    Pd_prev = rec.damping_power;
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
  E0 = rec.kinetic + rec.potential;
  P_prev = rec.drive_power;
  Pl_prev = rec.load_power;
  Pd_prev = rec.damping_power;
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
          P_prev = rec.drive_power;
          Pl_prev = rec.load_power;
          Pd_prev = rec.damping_power;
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
        // A wheel entering or leaving the structure where the rail end is not where the rigid
        // track is (a free or moving structure): the wheel's position jumps by the mismatch and
        // the fixed track takes (or gives) its transverse momentum. No impulse can remove a
        // position jump: the run says so instead of carrying on silently.
        {
          const int nw = ck.numWheels(), per = ck.dim();
          bool recovered = false;
          Eigen::VectorXd q_b, qd_b;  // wheel positions and velocities behind the switch point
          for (int w = 0; w < nw; ++w) {
            if (!entersOrLeaves(ws_b, after, w)) continue;
            const TrackZone za = after.stencils[w].zone;
            if (!recovered) {
              recover(model, ws_b, integ->d(), integ->v(), integ->a(), te, rec);
              q_b = rec.q2b;
              qd_b = rec.q2b_dot;
              recover(model, after, integ->d(), integ->v(), integ->a(), te, rec);
              recovered = true;
            }
            const double gap = (rec.q2b - q_b).segment(w * per, per).norm();
            // Threshold: 1e-10 of the rail length, far above round-off of a supported end (0)
            // and far below any displacement that matters.
            const std::vector<double>& st = ck.stations(ck.wheels()[w].rail);
            if (gap > 1e-10 * st.back()) {
              std::ostringstream os;
              os << "wheel " << w << (za == TrackZone::Structure ? " enters" : " leaves") << " the structure at t = " << te
                 << " s where the rail end is displaced by " << gap << " m from the rigid "
                 << (za == TrackZone::Structure ? "approach" : "exit")
                 << " track: the wheel jumps by that much and the fixed track takes its transverse velocity "
                 << (rec.q2b_dot - qd_b).segment(w * per, per).norm()
                 << " m/s (momentum is not conserved there; end the run before the wheel leaves a free structure)";
              if (res.notes.size() < 50) res.notes.push_back(os.str());
            }
          }
        }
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
        res.jump_dissipation += dissipated;
        const double jump = (v - integ->v()).norm();
        res.velocity_updates++;
        sys.side = -side_before;
        integ->reset(integ->d(), v);
        sample(te, -side_before);
        const double dW = rec.kinetic - ke_before;
        W_jump += dW;
        ke_max = std::max({ke_max, ke_before, rec.kinetic});
        // Counted and noted only when it matters: an energy effect above the round-off of the
        // update (kJumpEnergyShare of the kinetic energy, travel included). |delta eta'| alone
        // does not say it: a point-mass wheel's velocity is not in eta.
        if (std::abs(dW) + dissipated > kJumpEnergyShare * std::max(ke_before, rec.kinetic)) {
          res.velocity_jumps++;
          res.max_velocity_jump = std::max(res.max_velocity_jump, jump);
          for (int w = 0; w < ck.numWheels(); ++w) {
            if (entersOrLeaves(ws_b, after, w)) {
              const TrackZone za = after.stencils[w].zone;
              std::ostringstream os;
              os << "wheel " << w << (za == TrackZone::Structure ? " enters" : " leaves") << " the structure at t = " << te
                 << " s: velocity update (momentum-consistent, plastic) changed the kinetic energy by " << dW
                 << " J (plastic loss " << dissipated << " J, |delta eta'| = " << jump << ")";
              if (res.notes.size() < 50) res.notes.push_back(os.str());
            }
          }
        }
        P_prev = rec.drive_power;
        Pl_prev = rec.load_power;
        Pd_prev = rec.damping_power;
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
      if (!growth_message.empty()) {
        fail(growth_message);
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
  if (res.energy_scale > 0) res.energy_balance_max /= res.energy_scale;
  res.work_jumps = W_jump;
  noteJumpWork(res, ke_max);
  return res;
}

}  // namespace flextrack
