#pragma once
// The summary's static influence lines and dynamic factors of the section-force probes
// (section_forces.hpp) and the EN 1991-2 dynamic factors beside them (run_report.cpp).

#include <memory>
#include <string>
#include <vector>

#include "flextrack/algorithm/static_response.hpp"
#include "flextrack/report/output.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/case_envelope.hpp"

namespace flextrack::detail {

/// For each bending-moment, shear-force and reaction probe: its static self-weight value, the
/// envelope of its influence line under the wheel weights (and where), its DAF and phi'_dyn.
/// Nothing when the vehicle's static wheel loads are unknown, without gravity, or for a run
/// that did not complete. Appends the lines to print to `lines`.
void addSectionStatics(const Scene& scene, const ReducedModel& model, const RunResult& result, const CaseEnvelope& env,
                       std::shared_ptr<const StaticStiffness> stiffness, SummaryExtra& extra,
                       std::vector<std::string>& lines);

/// "LABEL: phi'_dyn" = daf - 1 (EN 1991-2 6.4.6.5).
void addDynamicFactor(const std::string& label, double daf, SummaryExtra& extra);

/// With output.determinant_length: "determinant_length [m]", "Phi_2 [-]" and "Phi_3 [-]" of EN
/// 1991-2 6.4.5.2 (railway_dynamic_factor.hpp).
void addEn1991Factors(const Scene& scene, SummaryExtra& extra);

}  // namespace flextrack::detail
