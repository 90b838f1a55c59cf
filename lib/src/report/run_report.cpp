// What `flextrack run` adds to a RunResult before writing it (run_report.hpp). `flextrack run`
// and `flextrack sweep` both call it, so a sweep's cases write the same summaries as a run.

#include "flextrack/report/run_report.hpp"

#include "flextrack/report/momentum_notes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "flextrack/simulation/observers.hpp"
#include "flextrack/report/plausibility.hpp"
#include "flextrack/algorithm/static_response.hpp"
#include "common/text_detail.hpp"
#include "report/section_report.hpp"
#include "report/rail_vehicle_checks.hpp"
#include "report/free_mode_report.hpp"
#include <numbers>

namespace flextrack {

namespace {

using detail::num;

/// The second adequacy figure of the kept modes, with self weight: their self-weight sag (the
/// DAF's baseline) against the full FE one, in units of the vehicle's static envelope
/// (theory.md, "Static response, DAF and the adequacy of the kept modes"), and a note past
/// kStaticAdequacyTolerance.
void addSelfWeightAdequacy(const std::string& lab, const ProbeStatics& st, SummaryExtra& extra) {
  const double e = st.selfWeightTruncation();
  extra.numbers.push_back({lab + ": static self-weight, kept modes [m]", st.self_weight_kept});
  extra.numbers.push_back({lab + ": self_weight_sag_truncation |w_self,kept - w_self| / |w_vehicle envelope|", e});
  if (e > kStaticAdequacyTolerance)
    extra.notes.push_back("probe " + lab + ": the kept modes' self-weight sag is " + num(st.self_weight_kept, 6) +
                          " m, the full FE model's " + num(st.self_weight, 6) + " m: they differ by " +
                          num(100 * e, 3) + " % of the vehicle's static envelope (" + num(st.envelope, 4) +
                          " m), a sag " + num(std::abs(st.self_weight / st.envelope), 3) +
                          " times that envelope: the DAF is measured from the kept modes' sag, the state the run "
                          "starts in, but the deflections miss that much of the self weight's static response "
                          "(too few modes for a structure this much heavier than the vehicle)");
}

/// Static response at the rail-point probes (influence lines from the full FE stiffness,
/// static_response.hpp): the summary's static deflections and DAF, the adequacy note of the
/// kept modes, the note on a self weight released from rest. Returns the lines to print.
std::vector<std::string> addStaticResponse(const Scene& scene, const ReducedModel& model, const RunResult& result,
                                           const CaseEnvelope& env, std::shared_ptr<const StaticStiffness> stiffness,
                                           SummaryExtra& extra) {
  std::vector<std::string> static_lines;
  if (!stiffness) stiffness = std::make_shared<const StaticStiffness>(model);  // factorised on first use, once
  const StaticResponse statics(model, scene.wheel_weights, stiffness);
  detail::addSectionStatics(scene, model, result, env, stiffness, extra, static_lines);
  detail::addEn1991Factors(scene, extra);
  for (std::size_t j = 0; j < scene.run.probes.size(); ++j) {
    if (scene.run.probes[j].quantity != Probe::Quantity::Displacement) continue;  // a DAF of deflections only
    const ProbeStatics st = statics.probe(scene.run.probes[j]);
    if (!st.available || env.rows == 0 || !result.ok) continue;  // ratios of a full run only
    const ColumnEnvelope* col = 3 + j < result.columns.size() ? env.column(result.columns[3 + j]) : nullptr;
    if (!col) continue;
    const double daf = dynamicAmplification(col->max, col->min, st);
    const std::string& lab = scene.run.probes[j].label;
    if (st.self_weight_applied) extra.numbers.push_back({lab + ": static self-weight [m]", st.self_weight});
    extra.numbers.push_back({lab + ": static vehicle envelope [m]", st.envelope});
    extra.numbers.push_back({lab + ": static vehicle envelope at s [m]", st.envelope_s});
    extra.numbers.push_back({lab + ": DAF max|w - w_self| / max_s|w_vehicle,static(s)|", daf});
    detail::addDynamicFactor(lab, daf, extra);
    std::string line = "  " + lab + ": static deflection ";
    if (st.self_weight_applied)
      line += "self-weight " + num(st.self_weight, 6) + " m (kept modes " + num(st.self_weight_kept, 6) + " m), ";
    else line += "(no self weight applied), ";
    line += "vehicle envelope " + num(st.envelope, 6) + " m (vehicle at s = " + num(st.envelope_s, 6) +
            " m); DAF max|w - w_self,kept|/max_s|w_vehicle(s)| = " + num(daf, 4);
    if (st.self_weight_applied && scene.run.initial.kind == InitialState::Kind::Rest)
      extra.notes.push_back("probe " + lab + ": the structure starts at rest, undeformed, under its own weight "
                            "(initial rest): it vibrates about its self-weight sag of " + num(st.self_weight_kept, 4) +
                            " m and the DAF includes that vibration; \"initial\": {\"type\": \"static\"} starts "
                            "from the static equilibrium");
    if (st.self_weight_applied) {
      const double total = col->abs_max / std::abs(st.self_weight + st.envelope);
      extra.numbers.push_back({lab + ": max|w| / |w_self + w_vehicle envelope|", total});
      line += ", max|w|/|w_self + envelope| = " + num(total, 4);
    }
    static_lines.push_back(line);
    for (std::string& n : staticDeflectionNotes(scene, lab, st.envelope, st.envelope_s))
      extra.notes.push_back(std::move(n));
    // Adequacy of the kept modes where it is cheap: the reduced model's static deflection
    // under the same load against the full FE one (theory.md, "Static response, DAF ...").
    extra.numbers.push_back({lab + ": static vehicle envelope, kept modes [m]", st.reduced});
    if (st.reducedError() > kStaticAdequacyTolerance)
      extra.notes.push_back("probe " + lab + ": the kept modes give a static deflection of " + num(st.reduced, 4) +
                            " m under the vehicle at s = " + num(st.envelope_s, 4) + " m, the full FE model " +
                            num(st.envelope, 4) + " m: they miss " + num(100 * st.reducedError(), 3) +
                            " % of the static response (too few modes, or modes the wheel loads do not excite:"
                            " see the mode kinds of `flextrack modes`)");
    if (st.self_weight_applied) addSelfWeightAdequacy(lab, st, extra);
  }

  return static_lines;
}

}  // namespace

double firstKeptFlexibleOmega(const ReducedModel& model) {
  const Modes& m = model.structureModes();
  return m.firstFlexible() < m.lambda.size() ? std::sqrt(std::max(0.0, m.lambda(m.firstFlexible()))) : 0.0;
}

std::vector<std::pair<std::string, double>> sceneNumbers(const Scene& scene, const ReducedModel& model) {
  const SceneScales& s = scene.scales;
  const double w1 = firstKeptFlexibleOmega(model);
  std::vector<std::pair<std::string, double>> out = {
      {"l [m]", s.length}, {"rho_l [kg]", s.structure_mass}, {"omega_1 [rad/s]", w1},
      {"v [m/s]", s.speed}, {"m [kg]", s.vehicle_mass}, {"b [m]", s.wheel_spacing},
      {"mu", s.mu}, {"gamma", s.gamma}, {"m1", double(model.m1())}, {"m2", double(model.m2())},
      {"rigid_modes", double(model.structureModes().rigid)}};
  if (s.length > 0 && w1 > 0) out.push_back({"alpha", std::numbers::pi * std::abs(s.speed) / (w1 * s.length)});
  return out;
}

/// "8 transverse, 2 axial": the kinds of the kept structure modes, most frequent first.
std::string kindCounts(const ReducedModel& model) {
  std::vector<std::pair<int, std::string>> counts;
  for (ModeKind k : {ModeKind::Rigid, ModeKind::ZeroEnergy, ModeKind::Transverse, ModeKind::Lateral,
                     ModeKind::Torsion, ModeKind::Axial}) {
    const auto& kinds = model.structureModeKinds();
    const int n = static_cast<int>(std::count(kinds.begin(), kinds.end(), k));
    if (n > 0) counts.push_back({n, modeKindName(k)});
  }
  std::string out;
  for (const auto& [n, name] : counts) out += (out.empty() ? "" : ", ") + std::to_string(n) + " " + name;
  return out;
}

namespace {

// The warnings of the acceleration cutoffs (acceleration_cutoff.hpp) of the probes and of the
// envelope on the model's kept modes: none below the cutoff, or the cutoff above them all.
std::vector<std::string> accelerationCutoffNotes(const Scene& scene, const ReducedModel& model) {
  std::vector<std::string> out;
  for (std::size_t j = 0; j < scene.run.probes.size(); ++j) {
    const AccelerationCutoff& c = scene.run.probes[j].acceleration_cutoff;
    if (!c.active()) continue;
    const ResolvedCutoff r = resolveCutoff(c, model.structureModes(), "output.probes[" + std::to_string(j) + "]");
    if (!r.warning.empty()) out.push_back(r.warning);
  }
  if (scene.envelope && scene.envelope->acceleration_cutoff.active()) {
    const ResolvedCutoff r = resolveCutoff(scene.envelope->acceleration_cutoff, model.structureModes(), "output.envelope");
    if (!r.warning.empty()) out.push_back(r.warning);
  }
  return out;
}

}  // namespace

RunReport reportRun(const Scene& scene, const ReducedModel& model, RunResult& result) {
  return reportRun(scene, model, result, envelopeOf(result, contactNormal(model), scene.model.structure.dim));
}

void addWindowToSummary(double from, double to, std::vector<WindowMetric> metrics, SummaryExtra& extra) {
  extra.window = std::move(metrics);
  extra.window_from = from;
  extra.window_to = to;
  if (extra.window.empty())
    extra.notes.push_back("output.window: fewer than two output rows from t = " + num(from, 6) +
                          " s on: no window metrics");
}

namespace {

// output.window over the run's rows (a sweep's case keeps none: it adds its WindowRecorder's
// metrics with addWindowToSummary).
void addWindow(const Scene& scene, const RunResult& result, SummaryExtra& extra) {
  if (!scene.window_from || result.rows.empty()) return;
  addWindowToSummary(*scene.window_from, result.rows.back()(0), windowMetrics(result, *scene.window_from), extra);
}

}  // namespace

RunReport reportRun(const Scene& scene, const ReducedModel& model, RunResult& result, const CaseEnvelope& env,
                    std::shared_ptr<const StaticStiffness> stiffness) {
  RunReport report;
  // Plausibility warnings (the scene's, then the wheel forces'): in the summary's notes, on
  // stdout with the other notes and on stderr.
  std::vector<std::string>& warnings = report.warnings;
  warnings = scene.notes;
  for (std::string& n : wheelForceNotes(scene, env, kWheelForceFraction)) warnings.push_back(std::move(n));
  for (std::string& n : modeRoundoffNotes(model.structureModes())) warnings.push_back(std::move(n));
  for (std::string& n : stepNotes(scene, model)) warnings.push_back(std::move(n));
  for (std::string& n : spanFrequencyNotes(scene, model)) warnings.push_back(std::move(n));
  for (std::string& n : accelerationCutoffNotes(scene, model)) warnings.push_back(std::move(n));
  for (std::string& n : momentumBalanceNotes(result)) warnings.push_back(std::move(n));
  // The kept modes of a free structure under the traction (inertia relief): its figure goes in
  // the summary's numbers, its note among the warnings.
  std::vector<std::pair<std::string, double>> free_numbers;
  detail::addFreeModeAdequacy(scene, model, env, free_numbers, warnings);
  result.notes.insert(result.notes.begin(), warnings.begin(), warnings.end());

  SummaryExtra& extra = report.extra;
  extra.scene = scene.path;
  const SceneScales& s = scene.scales;
  extra.texts = {{"structure", scene.structure_type}, {"vehicle", scene.vehicle_type},
                 {"rho_l_source", s.structure_mass_source}};
  std::string kinds;
  for (ModeKind k : model.structureModeKinds()) {
    if (!kinds.empty()) kinds += ' ';
    kinds += modeKindName(k);
  }
  extra.texts.push_back({"structure_mode_kinds", kinds});
  extra.texts.push_back({"structure_modes_kept", scene.model.structure_mode_kinds.empty()
                                                     ? "the lowest " + std::to_string(model.m1())
                                                     : "the rigid ones and the lowest " +
                                                           std::to_string(scene.model.structure_modes) +
                                                           " flexible ones of the requested kinds"});
  extra.flags = {{"moving_force", scene.moving_force}};
  // The counts of sceneNumbers as JSON integers.
  for (const auto& [k, v] : sceneNumbers(scene, model)) {
    if (k == "m1" || k == "m2" || k == "rigid_modes") extra.integers.push_back({k, static_cast<long long>(v)});
    else extra.numbers.push_back({k, v});
  }
  for (auto& [k, v] : free_numbers) extra.numbers.push_back({k, v});
  // The step the run took: integrator.dt cut to the output interval (stepTaken).
  if (const double h = stepTaken(scene.run); h > 0) {
    extra.numbers.push_back({"dt_step [s]", h});
    if (h < scene.run.integrator.dt * (1 - 1e-9))
      result.integrator += "; steps of " + num(h, 6) + " s (the output interval cuts dt)";
  }
  const std::size_t np = scene.run.probes.size();
  for (std::size_t j = 0; j < np && 3 + j < result.columns.size(); ++j)
    extra.probe_columns.push_back(result.columns[3 + j]);
  // Wheel forces to plot: the normal forces (> 0 in compression) where the run has a contact
  // normal; else all global components, or under gravity only the gravity-axis ones.
  for (const std::string& c : result.columns)
    if (c.rfind("N_w", 0) == 0) extra.force_columns.push_back(c);
  const bool normal_forces = !extra.force_columns.empty();
  std::string vertical_suffix;
  if (scene.model.gravity.norm() > 0) {
    int axis = 0;
    scene.model.gravity.cwiseAbs().maxCoeff(&axis);
    vertical_suffix = std::string("_") + "xyz"[axis] + " [N]";
  }
  for (const std::string& c : result.columns)
    if (!normal_forces && c.rfind("F_w", 0) == 0 && (vertical_suffix.empty() ||
                                   (c.size() > vertical_suffix.size() &&
                                    c.compare(c.size() - vertical_suffix.size(), vertical_suffix.size(),
                                              vertical_suffix) == 0)))
      extra.force_columns.push_back(c);

  // Static response of rail-point probes and the DAF (before writing, so they go in the summary).
  report.static_lines = addStaticResponse(scene, model, result, env, std::move(stiffness), extra);
  detail::addRailVehicleChecks(scene, env, extra);
  addWindow(scene, result, extra);
  return report;
}

}  // namespace flextrack
