// Plausibility check of the time step (flextrack/report/plausibility.hpp; docs/scene-format.md,
// "Warnings"): a fixed step too coarse for the highest kept structure mode the loads excite.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "flextrack/report/plausibility.hpp"
#include "common/text_detail.hpp"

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

std::vector<std::string> stepNotes(const Scene& scene, const ReducedModel& model) {
  const RunSpec& run = scene.run;
  if (!fixedStep(run.integrator.kind)) return {};
  const Modes& m = model.structureModes();
  const std::vector<ModeKind>& kinds = model.structureModeKinds();
  // The wheel loads along gravity and a track irregularity (along the rail normal) excite the
  // transverse modes, in proportion to their static deflection at the rail (railParticipation):
  // a mode below kExcitedShare of the largest one carries little of the response however badly
  // it is integrated. Nodal loads can excite any mode.
  const bool any_kind = !scene.model.loads.empty();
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
  if (top < 0 || !(m.lambda(top) > 0)) return {};
  const double omega = std::sqrt(m.lambda(top)), period = 2 * std::numbers::pi / omega;
  const double h = stepTaken(run), per_period = period / h;
  if (!(per_period < kMinStepsPerPeriod)) return {};
  std::string n = "the step of " + num(h, 4) + " s";
  n += h < run.integrator.dt ? " (integrator.dt = " + num(run.integrator.dt, 4) + " s cut to the output interval)"
                             : " (integrator.dt)";
  n += " makes " + num(per_period, 3) + " steps per period of structure mode " + std::to_string(top + 1) + " (" +
       num(omega / (2 * std::numbers::pi), 4) + " Hz), the highest " +
       (any_kind ? "mode kept (loads.nodal can excite any)"
                 : "transverse mode kept that the wheel loads excite (its static deflection at the rail at least " +
                       num(100 * kExcitedShare, 2) + " % of the largest mode's)") +
       ", below " + num(kMinStepsPerPeriod, 3) + ": the " +
       (run.integrator.kind == IntegratorKind::Newmark ? "Newmark" : "generalized-alpha") +
       " solution misses its period by " + num(100 * periodError(omega * h), 2) +
       " % or more and damps it; give integrator.dt <= " + num(period / kMinStepsPerPeriod, 3) +
       " s, or keep fewer modes";
  return {n};
}

double periodError(double omega_h) {
  // The trapezoidal rule (Newmark beta 1/4, gamma 1/2; generalized-alpha at rho_inf = 1) maps
  // exp(i omega h) to a rotation by 2 atan(omega h / 2): the period grows by the ratio.
  return omega_h / (2 * std::atan(omega_h / 2)) - 1;
}

}  // namespace flextrack
