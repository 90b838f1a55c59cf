#pragma once
// The summary's figure and note of the kept modes' adequacy for a free structure under the
// vehicle's drive (free_mode_adequacy.hpp; run_report.cpp).

#include <string>
#include <utility>
#include <vector>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"

namespace flextrack::detail {

/// Vehicle positions at which the check is made: kFreeAdequacyPositions evenly over the range of
/// s(t) on [t_start, t_end] (its ends and breakpoints bound it); none at constant speed (no
/// traction).
std::vector<double> tractionPositions(const RunSpec& run);

/// For a free structure whose vehicle accelerates: "free_modes_missed_traction_share" and the
/// position in `numbers`, and a note in `notes` past kStaticAdequacyTolerance.
void addFreeModeAdequacy(const Scene& scene, const ReducedModel& model,
                         std::vector<std::pair<std::string, double>>& numbers, std::vector<std::string>& notes);

}  // namespace flextrack::detail
