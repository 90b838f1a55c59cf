// The kept modes of a free structure under the traction (free_mode_report.hpp).

#include "report/free_mode_report.hpp"

#include <algorithm>
#include <cmath>

#include "common/text_detail.hpp"
#include "flextrack/algorithm/free_mode_adequacy.hpp"
#include "flextrack/fe/rigid_body.hpp"
#include "flextrack/report/run_report.hpp"

namespace flextrack::detail {

namespace {

/// Positions over the travel: the share missed varies smoothly with s between rail stations
/// (the load's stencil is a cubic of s), so 11 positions find its worst to the share's own
/// variation over a tenth of the travel, at one solve each.
constexpr int kFreeAdequacyPositions = 11;

/// The largest |s''| of the motion over [t_start, t_end]: 32 samples inside each interval between
/// its breakpoints (s'' is constant on each of a trapezoidal profile's, smooth on the others').
double peakAcceleration(const RunSpec& run) {
  std::vector<double> ts = run.motion->breakpoints(run.t_start, run.t_end);
  ts.push_back(run.t_start);
  ts.push_back(run.t_end);
  std::sort(ts.begin(), ts.end());
  double a = 0;
  for (std::size_t i = 1; i < ts.size(); ++i) {
    const double t0 = std::max(ts[i - 1], run.t_start), t1 = std::min(ts[i], run.t_end);
    if (!(t1 > t0)) continue;
    for (int k = 0; k < 32; ++k) a = std::max(a, std::abs(run.motion->sDdot(t0 + (t1 - t0) * (k + 0.5) / 32)));
  }
  return a;
}

/// The force between the vehicle and the free structure along the travel at the largest s'':
/// m* max |s''|, m* = m_v m_s / (m_v + m_s) the reduced mass of the two bodies along e
/// (theory.md, "Free structures: the rail turns with the structure"), their masses from their
/// FE mass matrices on the unit translation along e.
double peakTraction(const Scene& scene, const ReducedModel& model) {
  const Eigen::Vector3d e = model.contact().direction(), zero = Eigen::Vector3d::Zero();
  auto mass = [&](const FeModel& body) {
    const Eigen::VectorXd r = rigidBodyField(body, e, zero);
    return r.dot(body.M * r);
  };
  const double ms = mass(model.spec().structure), mv = mass(model.spec().vehicle);
  return ms * mv / (ms + mv) * peakAcceleration(scene.run);
}

/// The largest |value| of probe `label`'s column over the run (0 without it: no rows).
double probePeak(const CaseEnvelope& env, const std::string& label) {
  for (const char* unit : {" [m]", " [rad]"})
    if (const ColumnEnvelope* c = env.column(label + unit)) return c->abs_max;
  return 0;
}

}  // namespace

double tractionErrorShare(const ProbeTractionStatics& p, double traction, double peak) {
  const double error = std::abs(p.kept - p.full) * traction, scale = std::max(peak, std::abs(p.full) * traction);
  return scale > 0 ? error / scale : 0.0;
}

std::vector<double> tractionPositions(const RunSpec& run) {
  if (!run.motion || run.motion->constantSpeed()) return {};
  std::vector<double> ts = run.motion->breakpoints(run.t_start, run.t_end);
  ts.push_back(run.t_start);
  ts.push_back(run.t_end);
  double lo = run.motion->s(run.t_start), hi = lo;
  for (double t : ts) {
    if (t < run.t_start || t > run.t_end) continue;
    lo = std::min(lo, run.motion->s(t));
    hi = std::max(hi, run.motion->s(t));
  }
  std::vector<double> s(kFreeAdequacyPositions);
  for (int i = 0; i < kFreeAdequacyPositions; ++i) s[i] = lo + (hi - lo) * i / (kFreeAdequacyPositions - 1);
  return s;
}

void addFreeModeAdequacy(const Scene& scene, const ReducedModel& model, const CaseEnvelope& env,
                         std::vector<std::pair<std::string, double>>& numbers, std::vector<std::string>& notes) {
  if (model.structureModes().rigid == 0) return;
  const std::vector<double> positions = tractionPositions(scene.run);
  if (positions.empty()) return;
  const FreeModeAdequacy a = freeModeAdequacy(model, positions, scene.run.probes);
  if (!a.available) return;
  numbers.push_back({"free_modes_missed_traction_share", a.missed});
  numbers.push_back({"free_modes_missed_traction_at_s [m]", a.s});
  // The probes' figures, as the supported check's: what the run outputs. Without a structure
  // displacement probe the work under the load (the deflection under a point load) stands for
  // them; with probes it is a figure only: on a truss it is the members' local stretch under the
  // wheel, which converges as slowly as any point load's (theory.md, "Kept modes of a free
  // structure: inertia relief").
  // Each probe's static error under the largest traction against what the probe reads: its
  // largest |value| over the run (rigid motion included), at least its own elastic static
  // deflection under that traction (theory.md, "Kept modes of a free structure: inertia relief").
  const double traction = a.probes.empty() ? 0.0 : peakTraction(scene, model);
  if (!a.probes.empty()) numbers.push_back({"free_modes_peak_traction [N]", traction});
  std::string missing;
  for (const ProbeTractionStatics& p : a.probes) {
    const std::string& lab = scene.run.probes[p.probe].label;
    const double peak = probePeak(env, lab), share = tractionErrorShare(p, traction, peak);
    numbers.push_back({lab + ": traction static elastic deflection [m/N]", p.full});
    numbers.push_back({lab + ": traction static elastic deflection, kept modes [m/N]", p.kept});
    numbers.push_back({lab + ": traction static elastic deflection at s [m]", p.s});
    numbers.push_back({lab + ": traction static error share of the probe's peak [-]", share});
    if (share > kStaticAdequacyTolerance)
      missing += (missing.empty() ? "" : ", ") + lab + " " + num(100 * share, 3) + " % (" +
                 num(std::abs(p.kept - p.full) * traction, 4) + " against " +
                 (peak > std::abs(p.full) * traction ? "its largest |value| " + num(peak, 4)
                                                     : "its elastic static deflection " + num(std::abs(p.full) * traction, 4)) +
                 "; " + num(p.kept, 4) + " against " + num(p.full, 4) + " per newton at s = " + num(p.s, 4) + " m)";
  }
  if (!missing.empty())
    notes.push_back("the kept modes of the free structure miss part of the elastic static deflection under the "
                    "vehicle's largest traction (inertia relief, " + num(traction, 4) + " N) at the probes, against "
                    "what each probe reads: " + missing +
                    ": too few modes, or not the kinds the traction loads (see the mode kinds of `flextrack modes`)");
  if (a.probes.empty() && a.missed > kStaticAdequacyTolerance)
    notes.push_back("the kept modes of the free structure miss " + num(100 * a.missed, 3) +
                    " % of its elastic static response to the vehicle's traction (inertia relief, the vehicle at s = " +
                    num(a.s, 4) + " m: the kept flexible modes give " + num(a.work_kept, 4) + " m/N of the " +
                    num(a.work_full, 4) + " m/N under a unit traction): too few modes, or not the kinds the traction "
                    "loads (an axial traction loads axial modes; see the mode kinds of `flextrack modes`)");
}

}  // namespace flextrack::detail
