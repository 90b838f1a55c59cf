#pragma once
// The summary's figure and note of the kept modes' adequacy for a free structure under the
// vehicle's drive (free_mode_adequacy.hpp; run_report.cpp).

#include <string>
#include <utility>
#include <vector>

#include "flextrack/algorithm/free_mode_adequacy.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/case_envelope.hpp"
#include "flextrack/scene/scene.hpp"

namespace flextrack::detail {

/// Vehicle positions at which the check is made: kFreeAdequacyPositions evenly over the range of
/// s(t) on [t_start, t_end] (its ends and breakpoints bound it); none at constant speed (no
/// traction).
std::vector<double> tractionPositions(const RunSpec& run);

/// The share of what a probe reads that the kept modes miss statically under the largest
/// traction: |kept - full| F / max(peak, |full| F), F the traction [N] and `peak` the probe's
/// largest |value| over the run (0: no rows, the share is then |kept - full| / |full|).
double tractionErrorShare(const ProbeTractionStatics& p, double traction, double peak);

/// For a free structure whose vehicle accelerates: "free_modes_missed_traction_share" and the
/// position in `numbers`, each structure displacement probe's figures (per newton, and
/// tractionErrorShare under the run's largest traction against its peak in `env`), and a note in
/// `notes` past kStaticAdequacyTolerance.
void addFreeModeAdequacy(const Scene& scene, const ReducedModel& model, const CaseEnvelope& env,
                         std::vector<std::pair<std::string, double>>& numbers, std::vector<std::string>& notes);

}  // namespace flextrack::detail
