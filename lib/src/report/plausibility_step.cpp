// Plausibility check of the time step (flextrack/report/plausibility.hpp; docs/scene-format.md,
// "Warnings"): a fixed or collocation step too coarse for the highest kept structure mode the
// loads excite.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "flextrack/report/plausibility.hpp"
#include "common/text_detail.hpp"
#include "integrators/collocation_accuracy.hpp"

namespace flextrack {

namespace {

using detail::num;

bool fixedStep(IntegratorKind k) { return k == IntegratorKind::GeneralizedAlpha || k == IntegratorKind::Newmark; }

bool collocation(IntegratorKind k) { return k == IntegratorKind::Gauss || k == IntegratorKind::Radau; }

/// The static deflection each kept flexible structure mode gives under a unit load along the
/// gravity axis at a rail node, its largest over the rail nodes: phi_j(d)^2 / lambda_j at the
/// node's DOF d (mode j alone, K phi = lambda M phi with phi^T M phi = 1). Zero for the rigid
/// modes and where the rows are not known.
std::vector<double> railParticipation(const ReducedModel& model, int axis) {
  const Modes& m = model.structureModes();
  const FeModel& body = model.spec().structure;
  const ContactKinematics& ck = model.contact();
  std::vector<double> p(m.lambda.size(), 0.0);
  for (std::size_t r = 0; r < ck.rails().size(); ++r)
    for (int n : ck.railNodes(static_cast<int>(r))) {
      const int d = body.dof(n, axis);
      if (d < 0 || model.phi1bRow(d) < 0) continue;
      const auto row = model.phi1b().row(model.phi1bRow(d));
      for (int j = m.firstFlexible(); j < m.lambda.size(); ++j)
        if (m.lambda(j) > 0) p[j] = std::max(p[j], row(j) * row(j) / m.lambda(j));
    }
  return p;
}

}  // namespace

double stepTaken(const RunSpec& run) {
  const IntegratorKind k = run.integrator.kind;
  if (!fixedStep(k) && !collocation(k)) return 0;
  // As Stepper::run and the integrators' advanceTo: every output interval is cut into the
  // fewest equal steps no longer than dt (a remainder below 1e-9 dt is not a step).
  const double dt = run.integrator.dt, out = run.output_dt > 0 ? run.output_dt : dt;
  const double n = std::max(1.0, std::ceil(out / dt - 1e-9));
  return out / n;
}

namespace {

/// The highest kept structure mode the loads excite (stepNotes), -1 when none; any_kind: nodal
/// loads, which can excite any mode.
int topExcitedMode(const Scene& scene, const ReducedModel& model, bool& any_kind) {
  const Modes& m = model.structureModes();
  const std::vector<ModeKind>& kinds = model.structureModeKinds();
  // The wheel loads along gravity and a track irregularity (along the rail normal) excite the
  // transverse modes, in proportion to their static deflection at the rail (railParticipation):
  // a mode below kExcitedShare of the largest one carries little of the response however badly
  // it is integrated. Nodal loads can excite any mode.
  any_kind = !scene.model.loads.empty();
  std::vector<double> share;
  if (!any_kind && scene.model.gravity.norm() > 0) {
    int axis = 0;
    scene.model.gravity.cwiseAbs().maxCoeff(&axis);
    share = railParticipation(model, axis);
    const double top_share = *std::max_element(share.begin(), share.end());
    for (double& x : share) x = top_share > 0 ? x / top_share : 1.0;
  }
  int top = -1;
  for (int j = m.firstFlexible(); j < m.lambda.size(); ++j) {
    const bool excited = any_kind || (kinds[j] == ModeKind::Transverse && (share.empty() || share[j] >= kExcitedShare));
    if (excited && (top < 0 || m.lambda(j) > m.lambda(top))) top = j;
  }
  return top >= 0 && m.lambda(top) > 0 ? top : -1;
}

std::string modeWhy(bool any_kind) {
  return any_kind ? "mode kept (loads.nodal can excite any)"
                  : "transverse mode kept that the wheel loads excite (its static deflection at the rail at least " +
                        num(100 * kExcitedShare, 2) + " % of the largest mode's)";
}

std::string stepWhy(const RunSpec& run, double h) {
  return "the step of " + num(h, 4) + " s" +
         (h < run.integrator.dt ? " (integrator.dt = " + num(run.integrator.dt, 4) + " s cut to the output interval)"
                                : std::string(" (integrator.dt)"));
}

}  // namespace

double trapezoidalPeriodResponseError() {
  // The trapezoidal rule's factor per step is exp(i 2 atan(omega h / 2)) (|R| = 1): after the
  // N = kMinStepsPerPeriod steps of one period the phase is N 2 atan(pi / N), off 2 pi by dphi,
  // and the oscillation by |exp(i dphi) - 1| = 2 sin(|dphi| / 2).
  const double N = kMinStepsPerPeriod, dphi = N * 2 * std::atan(std::numbers::pi / N) - 2 * std::numbers::pi;
  return 2 * std::sin(std::abs(dphi) / 2);
}

double collocationStepsPerPeriod(IntegratorKind kind, int stages) {
  const detail::CollocationTableau t = detail::makeCollocationTableau(
      kind == IntegratorKind::Gauss ? detail::CollocationFamily::Gauss : detail::CollocationFamily::Radau, stages);
  return detail::minStepsPerPeriod(t, trapezoidalPeriodResponseError());
}

std::vector<std::string> stepNotes(const Scene& scene, const ReducedModel& model) {
  const RunSpec& run = scene.run;
  const IntegratorKind kind = run.integrator.kind;
  if (!fixedStep(kind) && !collocation(kind)) return {};
  const Modes& m = model.structureModes();
  bool any_kind = false;
  const int top = topExcitedMode(scene, model, any_kind);
  if (top < 0) return {};
  const double omega = std::sqrt(m.lambda(top)), period = 2 * std::numbers::pi / omega;
  const double h = stepTaken(run), per_period = period / h;
  const double need = collocation(kind) ? collocationStepsPerPeriod(kind, run.integrator.stages) : kMinStepsPerPeriod;
  if (!(per_period < need)) return {};
  std::string n = stepWhy(run, h) + " makes " + num(per_period, 3) + " steps per period of structure mode " +
                  std::to_string(top + 1) + " (" + num(omega / (2 * std::numbers::pi), 4) + " Hz), the highest " +
                  modeWhy(any_kind) + ", below " + num(need, 3) + ": the ";
  if (collocation(kind)) {
    const bool gauss = kind == IntegratorKind::Gauss;
    const detail::CollocationTableau t = detail::makeCollocationTableau(
        gauss ? detail::CollocationFamily::Gauss : detail::CollocationFamily::Radau, run.integrator.stages);
    n += std::string(gauss ? "Gauss" : "Radau IIA") + " solution with " + std::to_string(run.integrator.stages) +
         (run.integrator.stages == 1 ? " stage" : " stages") + " errs by " + num(100 * detail::periodResponseError(t, omega * h), 2) +
         " % of the mode's amplitude over one period" +
         (gauss ? std::string(" (a phase error: Gauss does not damp)")
                : std::string(" (Radau IIA damps what it does not resolve)")) +
         ", more than the " + num(100 * trapezoidalPeriodResponseError(), 3) + " % of the trapezoidal rule at " +
         num(kMinStepsPerPeriod, 3) + " steps a period; give integrator.dt <= " + num(period / need, 3) +
         " s, more stages, or keep fewer modes";
    return {n};
  }
  n += std::string(kind == IntegratorKind::Newmark ? "Newmark" : "generalized-alpha") + " solution misses its period by " +
       num(100 * periodError(omega * h), 2) + " % or more and damps it; give integrator.dt <= " +
       num(period / kMinStepsPerPeriod, 3) + " s, or keep fewer modes";
  return {n};
}

double periodError(double omega_h) {
  // The trapezoidal rule (Newmark beta 1/4, gamma 1/2; generalized-alpha at rho_inf = 1) maps
  // exp(i omega h) to a rotation by 2 atan(omega h / 2): the period grows by the ratio.
  return omega_h / (2 * std::atan(omega_h / 2)) - 1;
}

}  // namespace flextrack
