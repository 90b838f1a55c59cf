#pragma once
/// @file
/// What `flextrack run` adds to a RunResult before writing it: the plausibility warnings of
/// the scene and of the wheel forces, the scene information of summary.json (scales, mode
/// kinds, columns to plot) and the static response of the rail-point probes with their DAF.
/// Shared by `flextrack run` and `flextrack sweep` so that a sweep case's summary.json is the
/// one `flextrack run` writes for the same scene.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "flextrack/simulation/case_envelope.hpp"
#include "flextrack/report/output.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/algorithm/static_response.hpp"

namespace flextrack {

/// A wheel whose normal contact force falls below this fraction of its static value is
/// reported (wheelForceNotes): at 10 % the contact is close to being lost.
constexpr double kWheelForceFraction = 0.1;
/// The reduced model's static deflection at a probe may differ from the full FE one by this
/// share before the summary notes it: 1 %.
constexpr double kStaticAdequacyTolerance = 0.01;

/// The report of one run.
struct RunReport {
  SummaryExtra extra;                     ///< for writeSummaryJson
  std::vector<std::string> warnings;      ///< plausibility warnings (also put in result.notes)
  std::vector<std::string> static_lines;  ///< "  midspan: static deflection ..." lines to print
};

/// The first flexible structure frequency among the modes the model keeps, sqrt(lambda) of
/// the first flexible mode [rad/s] (0 if none is kept).
double firstKeptFlexibleOmega(const ReducedModel& model);

/// The scales and nondimensional parameters of a scene on its model, as summary.json's
/// scene_info numbers: "l [m]", "rho_l [kg]", "omega_1 [rad/s]", "v [m/s]", "m [kg]", "b [m]",
/// "mu", "gamma", "m1", "m2", "rigid_modes", and "alpha" = pi |v| / (omega_1 l) (Eq. 82) when
/// l > 0 and omega_1 > 0.
std::vector<std::pair<std::string, double>> sceneNumbers(const Scene& scene, const ReducedModel& model);

/// "8 transverse, 2 axial": the kinds of the kept structure modes, most frequent first.
std::string kindCounts(const ReducedModel& model);

/// Build the report of a finished (or failed) run of `scene` on `model`. Inserts the
/// plausibility warnings at the front of result.notes.
/// @throws std::invalid_argument as StaticResponse on an inconsistent model.
RunReport reportRun(const Scene& scene, const ReducedModel& model, RunResult& result);

/// The same from the run's envelope (a run that kept no rows: a sweep case); the envelope of
/// result's rows (envelopeOf) gives reportRun(scene, model, result). `stiffness`: the model's
/// StaticStiffness when the caller shares one between runs (a sweep's cases), else nullptr.
RunReport reportRun(const Scene& scene, const ReducedModel& model, RunResult& result, const CaseEnvelope& envelope,
                    std::shared_ptr<const StaticStiffness> stiffness = nullptr);

/// summary.json's `window` (output.window): `metrics` over the rows from `from` to `to` [s]
/// (windowMetrics of a history, or a WindowRecorder's), and a note when they are empty (fewer
/// than two rows in the window).
void addWindowToSummary(double from, double to, std::vector<WindowMetric> metrics, SummaryExtra& extra);

}  // namespace flextrack
