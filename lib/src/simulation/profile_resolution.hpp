#pragma once
// Whether a fixed-step run resolves its rail profile: the step must follow the base
// acceleration s'' r' + s'^2 r'' the profile imposes on the wheels (docs/theory.md, "Track
// irregularity: how finely a step must follow the profile").

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/simulation.hpp"

namespace flextrack::detail {

/// The criterion's measure for one profile under one wheel at the step h: the largest
/// difference between the wheel's profile velocity u = s' r'(sigma) and its trapezoidal
/// integral over the steps of the base acceleration du/dt = s'' r' + s'^2 r'', divided by the
/// range of u over the run (0 when u is constant).
double profileQuadratureDefect(const ReducedModel& model, const RunSpec& run, const RailProfile& p, int wheel, double h);

/// The largest relative defect a run may have: 1e-3 (docs/theory.md).
inline constexpr double kProfileDefectLimit = 1e-3;

/// Refuse a fixed-step run (generalized-alpha, Newmark, Gauss, Radau) whose step does not
/// resolve a smooth profile (a spline table, harmonics, a PSD profile; a piecewise-linear table
/// is followed exactly, kink by kink): @throws std::invalid_argument naming the profile
/// (track.irregularity, rail, vertical or lateral), the wheel, the top speed, the defect and
/// the step that meets the limit.
void checkProfileResolution(const ReducedModel& model, const RunSpec& run);

}  // namespace flextrack::detail
