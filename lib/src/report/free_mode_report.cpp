// The kept modes of a free structure under the traction (free_mode_report.hpp).

#include "report/free_mode_report.hpp"

#include <algorithm>

#include "common/text_detail.hpp"
#include "flextrack/algorithm/free_mode_adequacy.hpp"
#include "flextrack/report/run_report.hpp"

namespace flextrack::detail {

namespace {

/// Positions over the travel: the share missed varies smoothly with s between rail stations
/// (the load's stencil is a cubic of s), so 11 positions find its worst to the share's own
/// variation over a tenth of the travel, at one solve each.
constexpr int kFreeAdequacyPositions = 11;

}  // namespace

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

void addFreeModeAdequacy(const Scene& scene, const ReducedModel& model,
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
  std::string missing;
  for (const ProbeTractionStatics& p : a.probes) {
    const std::string& lab = scene.run.probes[p.probe].label;
    numbers.push_back({lab + ": traction static elastic deflection [m/N]", p.full});
    numbers.push_back({lab + ": traction static elastic deflection, kept modes [m/N]", p.kept});
    numbers.push_back({lab + ": traction static elastic deflection at s [m]", p.s});
    if (p.missed() > kStaticAdequacyTolerance)
      missing += (missing.empty() ? "" : ", ") + lab + " " + num(100 * p.missed(), 3) + " % (" + num(p.kept, 4) +
                 " against " + num(p.full, 4) + " per newton at s = " + num(p.s, 4) + " m)";
  }
  if (!missing.empty())
    notes.push_back("the kept modes of the free structure miss part of the elastic static deflection under the "
                    "vehicle's traction (inertia relief) at the probes: " + missing +
                    ": too few modes, or not the kinds the traction loads (see the mode kinds of `flextrack modes`)");
  if (a.probes.empty() && a.missed > kStaticAdequacyTolerance)
    notes.push_back("the kept modes of the free structure miss " + num(100 * a.missed, 3) +
                    " % of its elastic static response to the vehicle's traction (inertia relief, the vehicle at s = " +
                    num(a.s, 4) + " m: the kept flexible modes give " + num(a.work_kept, 4) + " m/N of the " +
                    num(a.work_full, 4) + " m/N under a unit traction): too few modes, or not the kinds the traction "
                    "loads (an axial traction loads axial modes; see the mode kinds of `flextrack modes`)");
}

}  // namespace flextrack::detail
