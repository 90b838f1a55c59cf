#pragma once
/// @file
/// Plausibility checks of a run that exits normally but may mean little: the
/// checks of the scene itself are made by parseScene (Scene::notes); the check of a finished
/// run, a wheel whose contact force falls far below its static value, is here. Each note
/// names its cause (the scene field, the wheel, the value); the run is never refused.

#include <string>
#include <vector>

#include "flextrack/simulation/case_envelope.hpp"
#include "flextrack/reduction/modal.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

namespace flextrack {

/// A vehicle speed above this is noted [m/s]: 150 m/s = 540 km/h. The fastest trains in
/// service run at 350 km/h (97 m/s) and the wheel-on-rail record is 574.8 km/h (160 m/s): a
/// speed past 540 km/h is almost always a speed in km/h typed into a field in m/s (300 km/h
/// typed as 300 m/s is 1080 km/h).
constexpr double kMaxVehicleSpeed = 150.0;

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

/// A static deflection under the vehicle beyond this share of the rail length l is noted:
/// l / 100. Railway bridges are designed to deflect l / 600 and less under their traffic
/// (EN 1990 Annex A2). A simply supported span of depth 2c under a midspan load deflects
/// w = P l^3 / (48 E I) with the extreme-fibre stress sigma = P l c / (4 I) = 12 E w c / l^2:
/// at w = l / 100 and a span 20 times its depth (c / l = 1/40), sigma = 0.003 E = 630 MPa in
/// steel (E 210 GPa, past its yield) and 105 MPa in concrete (E 35 GPa, past its strength).
/// Such a deflection means loads in the wrong unit (N typed as kN, a mass as a weight).
constexpr double kStaticDeflectionLimit = 0.01;

/// A note when the vehicle's static deflection `envelope` [m] at probe `probe` (the largest over
/// the vehicle's positions, at s = `envelope_s`; StaticResponse) exceeds kStaticDeflectionLimit
/// times the scene's l: the value, its ratio to l, the wheel loads [kN] and the field they came
/// from (Scene::wheel_loads_source). Empty otherwise, or when the wheel loads are not known.
std::vector<std::string> staticDeflectionNotes(const Scene& scene, const std::string& probe, double envelope,
                                               double envelope_s);

/// The first flexible frequency f1 [Hz] times the rail length l [m] of a real structure stays
/// below this [m/s]. A structure that carries a rail of length l spans at least l, and its
/// lowest flexible mode is at most its fundamental axial or bending mode over that length: an
/// axial mode of a bar held at both ends has f l = c / 2, a clamped-clamped bending mode
/// f l = 3.56 (r / l) c (r the radius of gyration, below l / 3 for anything that is a beam
/// rather than a block), with c = sqrt(E / rho) the bar wave speed: 5100 m/s in steel, 3900 in
/// concrete, about 11000 along carbon fibres, 12900 in beryllium, the stiffest structural
/// material. So f1 l <= 0.5 x 12900 = 6450 m/s for any real structure, and the limit 2e4 m/s
/// leaves a factor of 3 for stiff supports and short rails. A model in mm read as metres has
/// f1 l 1000 times its true value (a 20 m, 5 Hz span: 1e5 m/s).
constexpr double kMaxFrequencyTimesLength = 2e4;
/// A note when the first kept flexible structure frequency f1 times the length l of rail 0
/// exceeds kMaxFrequencyTimesLength: the value, l, f1, and the unit systems in which the
/// lengths would be right (lengths in mm: l / 1000). Empty otherwise, without a flexible mode
/// kept, or for a nondimensional scene (l and f1 are then the scene's own choice).
std::vector<std::string> spanFrequencyNotes(const Scene& scene, const ReducedModel& model);
/// A fixed step (generalized-alpha, Newmark) that makes fewer steps than this per period of the
/// highest kept structure mode the loads excite is noted. The trapezoidal rule lengthens a
/// period by omega h / (2 atan(omega h / 2)) - 1 (periodError): 3.2 % at 10 steps a period,
/// 12 % at 5, 56 % at 2; generalized-alpha adds its numerical damping. Below 10 the kept
/// mode is no longer integrated, so keeping it means nothing.
constexpr double kMinStepsPerPeriod = 10;

/// A kept mode whose static deflection at the rail (phi_j^2 / lambda_j at a rail node, the
/// largest over the nodes) is below this share of the largest mode's is not counted among the
/// modes the wheel loads excite: 1 %. On a simply supported span mode n gives 1 / n^4 of mode
/// 1's, so modes 1 to 3 count (1.2 % for the third) and the fourth (0.4 %) does not.
constexpr double kExcitedShare = 0.01;

/// The relative period error of the trapezoidal rule at omega h: omega h / (2 atan(omega h / 2)) - 1.
double periodError(double omega_h);

/// The largest step a fixed-step or collocation run takes [s]: every output interval (output.dt,
/// or dt when none is given) is cut into the fewest equal steps no longer than integrator.dt,
/// so a coarse dt is cut to the output interval. 0 for the adaptive methods.
double stepTaken(const RunSpec& run);

/// The error of the trapezoidal rule over one period of a free oscillation at
/// kMinStepsPerPeriod steps a period (19.5 %: a phase error of 3.2 % of 2 pi): the accuracy the
/// step check asks of every fixed-step and collocation method.
double trapezoidalPeriodResponseError();

/// The fewest steps per period at which the Gauss or Radau IIA method of `stages` stages errs by
/// at most trapezoidalPeriodResponseError() over one period of a free oscillation (from its
/// stability function: docs/theory.md, "The step a collocation method needs"). Gauss 1 stage
/// (the midpoint rule, the trapezoidal rule's factor): 10.
double collocationStepsPerPeriod(IntegratorKind kind, int stages);

/// A note when a generalized-alpha or Newmark run makes fewer than kMinStepsPerPeriod steps
/// (stepTaken) per period of the highest kept structure mode the loads excite, or a Gauss or
/// Radau run fewer than collocationStepsPerPeriod: the highest transverse mode
/// (mode_kinds.hpp) whose static deflection at the rail is at least kExcitedShare of the
/// largest mode's, or with loads.nodal the highest flexible mode of any kind. The note gives the
/// step, the mode and its frequency, the steps per period, the error, and the dt that is
/// enough. Empty otherwise (and for the adaptive methods, whose step follows the tolerance).
std::vector<std::string> stepNotes(const Scene& scene, const ReducedModel& model);

/// A kept structure mode whose round-off floor (Modes::lambda_roundoff) exceeds this share of
/// its omega^2 is noted: 1 %, i.e. its frequency possibly off by 0.5 % or more from round-off
/// alone. Below 1 % the floor lay 4.6x to 550x above the actual error on the pinned beams of
/// tests/reduction/mode_roundoff_test.cpp; past it the error was 0.27x to 2.1x the floor there and about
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
