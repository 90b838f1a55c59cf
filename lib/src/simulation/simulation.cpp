#include "flextrack/simulation/simulation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "simulation/lift_off.hpp"
#include "simulation/moving_force_exact.hpp"
#include "simulation/profile_resolution.hpp"
#include "simulation/rigid_motion.hpp"
#include "simulation/run_observers.hpp"
#include "simulation/stepper.hpp"

namespace flextrack {
namespace {

// The terms asked for, less those the model cannot have (their blocks are zero or absent).
TermSet restrictTerms(const TermSet& asked, const TermSet& possible) {
  TermSet t = asked;
  t.structure_damping = asked.structure_damping && possible.structure_damping;
  t.vehicle_damping = asked.vehicle_damping && possible.vehicle_damping;
  t.vehicle_contact_damping = asked.vehicle_contact_damping && possible.vehicle_contact_damping;
  t.k_alpha = asked.k_alpha && possible.k_alpha;
  t.vehicle_modes = possible.vehicle_modes;  // the eta_2 block is part of the state, not a term
  t.k0_tilde = asked.k0_tilde && possible.k0_tilde;
  t.k_alpha_tilde = asked.k_alpha_tilde && possible.k_alpha_tilde;
  t.k_beta_tilde = asked.k_beta_tilde && possible.k_beta_tilde;
  t.k_gamma_tilde = asked.k_gamma_tilde && possible.k_gamma_tilde;
  t.time_loads = possible.time_loads;  // loads are the scene's input
  t.irregularity = possible.irregularity;  // so is the rail profile (the wheels follow it)
  t.k0_tilde_r = asked.k0_tilde_r && possible.k0_tilde_r;
  t.free_rotation = asked.free_rotation && possible.free_rotation;
  return t;
}

// The range [s_lo, s_hi] of s over the run, sampled at the motion's breakpoints and 2001 equally
// spaced times (as termsForRun samples the motion).
void sampledTravel(const RunSpec& run, double& s_lo, double& s_hi) {
  std::vector<double> ts = run.motion->breakpoints(run.t_start, run.t_end);
  const int n = 2000;
  for (int i = 0; i <= n; ++i) ts.push_back(run.t_start + (run.t_end - run.t_start) * i / n);
  s_lo = run.motion->s(run.t_start);
  s_hi = s_lo;
  for (double t : ts) {
    s_lo = std::min(s_lo, run.motion->s(t));
    s_hi = std::max(s_hi, run.motion->s(t));
  }
}

// A table profile must cover every rail coordinate a wheel visits during the run (sampled as
// termsForRun samples the motion, plus a margin of one part in 1e9 for the last step).
void checkProfileCoverage(const ReducedModel& model, const RunSpec& run) {
  const TrackIrregularity* ti = model.irregularity();
  if (!ti) return;
  double s_lo = 0, s_hi = 0;
  sampledTravel(run, s_lo, s_hi);
  const ContactKinematics& ck = model.contact();
  for (int k = 0; k < ck.numWheels(); ++k) {
    const int r = ck.wheels()[k].rail;
    const double lo = ck.sigma(k, s_lo), hi = ck.sigma(k, s_hi);
    for (int which = 0; which < 2; ++which) {
      const std::shared_ptr<const RailProfile>& p = which == 0 ? ti->rails[r].vertical : ti->rails[r].lateral;
      if (!p || (lo >= p->sigmaMin() && hi <= p->sigmaMax())) continue;
      std::ostringstream os;
      os << "track.irregularity: the " << (which == 0 ? "vertical" : "lateral") << " profile of rail " << r
         << " covers sigma = " << p->sigmaMin() << " .. " << p->sigmaMax() << " m, but wheel " << k
         << " runs over sigma = " << lo << " .. " << hi << " m during the run (t = " << run.t_start << " .. "
         << run.t_end << " s): the profile is shorter than the run";
      throw std::invalid_argument(os.str());
    }
  }
}

// The rigid approach and exit track of the model hold every wheel for the whole run unless
// the model was built for another scene (a slower or shorter motion): such a run stops where
// a wheel leaves all track. What the run needs, in the scene reader's words (rails[].approach
// / .exit and the length needed), for the failure message; "" when the track suffices. The
// motion is sampled as checkProfileCoverage samples it.
std::string trackCoverage(const ReducedModel& model, const RunSpec& run) {
  double s_lo = 0, s_hi = 0;
  sampledTravel(run, s_lo, s_hi);
  const ContactKinematics& ck = model.contact();
  for (int k = 0; k < ck.numWheels(); ++k) {
    const int r = ck.wheels()[k].rail;
    const Rail& rail = ck.rails()[r];
    const double L = ck.stations(r).back();
    std::ostringstream os;
    if (ck.zone(k, s_hi) == TrackZone::Beyond && ck.sigma(k, s_hi) > L)
      os << "rails[" << r << "].exit: found " << rail.exit_length << ", expected at least " << ck.sigma(k, s_hi) - L
         << " m (wheel " << k << " runs that far past the rail by t = " << run.t_end
         << " s; the model's rigid exit track was sized for the scene it was built from: build it from a scene with "
            "this motion, or give rails[" << r << "].exit)";
    else if (ck.zone(k, s_lo) == TrackZone::Beyond && ck.sigma(k, s_lo) < 0)
      os << "rails[" << r << "].approach: found " << rail.approach_length << ", expected at least "
         << -ck.sigma(k, s_lo) << " m (wheel " << k << " starts or runs that far before the rail; the model's rigid "
         << "approach track was sized for the scene it was built from: build it from a scene with this motion, or give "
         << "rails[" << r << "].approach)";
    if (!os.str().empty()) return os.str();
  }
  return "";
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
  T.free_rotation = T.free_rotation && accel;
  T.k_gamma_tilde = T.k_gamma_tilde && moving;
  return T;
}

RunResult simulate(const ReducedModel& model, const RunSpec& run, const std::vector<RunObserver*>& observers) {
  if (!run.motion) throw std::invalid_argument("motion: none given, expected a motion profile");
  if (!(std::isfinite(run.t_start) && std::isfinite(run.t_end)) || !(run.t_end > run.t_start)) {
    std::ostringstream os;
    os << "time.end: found " << run.t_end << " s with time.start " << run.t_start << " s, expected end > start";
    throw std::invalid_argument(os.str());
  }
  if (!(run.output_dt >= 0) || !std::isfinite(run.output_dt))
    throw std::invalid_argument("output.dt: found " + std::to_string(run.output_dt) + ", expected >= 0 [s]");
  for (const RunObserver* o : observers)
    if (o == nullptr) throw std::invalid_argument("simulate: a null observer");

  checkProfileCoverage(model, run);
  detail::checkProfileResolution(model, run);
  const std::string coverage = trackCoverage(model, run);
  RunResult res;
  res.build_seconds = model.buildSeconds();
  res.build_peak_rss = model.buildPeakRss();
  res.terms = termsForRun(model, *run.motion, run.t_start, run.t_end);
  if (run.terms) res.terms = restrictTerms(*run.terms, model.modelTerms());
  if (detail::takesMovingForcePath(model, run, res.terms)) {  // modal_exact on moving forces: event-driven
    detail::runMovingForces(model, run, res.terms, observers, res);
    if (!res.ok && !coverage.empty() && res.message.find("beyond all track") != std::string::npos)
      res.message += ": " + coverage;
    return res;
  }
  std::unique_ptr<Integrator> integ = makeIntegrator(run.integrator);
  res.integrator = integ->describe();

  // The observers that make the columns, then the caller's (observers.hpp).
  const bool fixed =
      run.integrator.kind == IntegratorKind::GeneralizedAlpha || run.integrator.kind == IntegratorKind::Newmark;
  detail::ProbeColumns probes(model, run);
  std::optional<detail::MomentumObserver> momentum;
  if (run.momentum) momentum.emplace(model);
  detail::EnergyObserver energy(model, run, fixed);
  std::optional<detail::RigidMotionColumns> rigid;
  if (run.rigid_body || run.modal_amplitudes) rigid.emplace(model, run);
  std::vector<RunObserver*> all = {&probes};
  if (momentum) all.push_back(&*momentum);
  if (rigid) all.push_back(&*rigid);
  all.push_back(&energy);
  detail::LiftOffObserver lift_off;
  all.push_back(&lift_off);
  all.insert(all.end(), observers.begin(), observers.end());

  detail::Stepper stepper(model, run, res.terms, *integ, all, res);
  stepper.run();
  if (!res.ok && !coverage.empty() && res.message.find("beyond all track") != std::string::npos)
    res.message += ": " + coverage;
  res.integrator = integ->describe();  // as initialized (the collocation's low-rank path shows)
  res.stats = integ->stats();
  for (RunObserver* o : all) o->finish(res);
  if (run.momentum && run.integrator.kind == IntegratorKind::ModalExact) {
    RunSpec without = run;
    without.momentum = false;
    if (detail::takesMovingForcePath(model, without, res.terms))
      res.notes.push_back(
          "modal_exact: the generic walk ran (steps of at most integrator.dt, four load evaluations a step), not the "
          "event-driven one, because output.momentum asks for the momentum balance, which integrates its torques on "
          "the steps of the generic walk (docs/theory.md, \"The exact moving-force integrator\")");
  }
  return res;
}

RunResult simulate(const ReducedModel& model, const RunSpec& run) {
  HistoryRecorder history;
  return simulate(model, run, {&history});
}

}  // namespace flextrack
