#pragma once
/// @file
/// Plausibility checks of a run that exits normally but may mean little (issue 14): the
/// checks of the scene itself are made by parseScene (Scene::notes); the check of a finished
/// run, a wheel whose contact force falls far below its static value, is here. Each note
/// names its cause (the scene field, the wheel, the value); the run is never refused.

#include <string>
#include <vector>

#include "flextrack/case_envelope.hpp"
#include "flextrack/modal.hpp"
#include "flextrack/scene.hpp"
#include "flextrack/simulation.hpp"

namespace flextrack {

/// Static normal force of each wheel on rigid, level rails under loads.gravity [N] (> 0 in
/// compression, along the gravity direction): the wheel weight m_k |g| for rigid wheel masses
/// (point_mass, wheels, moving forces); for a flexible vehicle (frame, matrix_market) the
/// reactions with the wheel translations held, f_c - K_ci K_ii^-1 f_i, f the vehicle's
/// consistent gravity load. Empty without gravity, or when K_ii is singular (a vehicle with
/// a mechanism once its wheels are held).
std::vector<double> staticWheelLoads(const Scene& scene);

/// Notes on a finished run: every wheel whose normal contact force (the F_w columns projected
/// on the gravity direction) falls below `fraction` of its static value (staticWheelLoads),
/// with the lowest value, its fraction of the static value, the time and s. The model keeps
/// each wheel on its rail (no lift-off), so such a run is no longer that of a real vehicle
/// near that time. Empty when the run has no wheel force columns or no gravity.
/// @param fraction threshold in (0, 1), e.g. 0.1 for 10 %.
std::vector<std::string> wheelForceNotes(const Scene& scene, const RunResult& result, double fraction = 0.1);

/// The same from the run's envelope (its wheels' smallest normal forces, case_envelope.hpp).
std::vector<std::string> wheelForceNotes(const Scene& scene, const CaseEnvelope& envelope, double fraction = 0.1);

/// A kept structure mode whose round-off floor (Modes::lambda_roundoff) exceeds this share of
/// its omega^2 is noted: 1 %, i.e. its frequency possibly off by 0.5 % or more from round-off
/// alone. Below 1 % the floor lay 4.6x to 550x above the actual error on the pinned beams of
/// tests/mode_roundoff_test.cpp; past it the error was 0.27x to 2.1x the floor there and about
/// 30x it on the 1e6-DOF benchmark deck (docs/theory.md): a note means the tool cannot vouch
/// for the mode, whatever the floor's value.
constexpr double kModeRoundoffTolerance = 0.01;

/// One note naming the kept structure modes whose floor lambda_roundoff(j) / lambda(j) exceeds
/// `tolerance`: their numbers, frequencies, the largest floor and spread (lambda_spread) and
/// the cause (K in double precision cancels to about eps times the top of its spectrum, which
/// the lowest modes of a model with many short elements along a long or deep span approach).
/// Empty when there are none or the floors are not known (modal input).
std::vector<std::string> modeRoundoffNotes(const Modes& modes, double tolerance = kModeRoundoffTolerance);

}  // namespace flextrack
