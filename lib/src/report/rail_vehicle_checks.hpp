#pragma once
// Private to the library: the rail vehicle's checks of a run (rail_vehicle_checks.cpp), the
// passenger comfort and the wheel unloading (docs/scene-format.md, vehicle type
// "rail_vehicle", "Outputs"; docs/theory.md, "Rail vehicles").

#include "flextrack/report/output.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/case_envelope.hpp"

namespace flextrack::detail {

/// The EN 1990 A2.4.4.3 (Table A2.9) level of comfort of a maximum car-body vertical
/// acceleration b_v [m/s^2]: "very good" up to 1.0, "good" up to 1.3, "acceptable" up to 2.0,
/// else "beyond acceptable"; `rank` receives 1, 2, 3 or 4.
std::string comfortLevel(double b_v, int& rank);

/// For a rail vehicle (scene.comfort_probes not empty): the largest car-body vertical
/// acceleration over the comfort probes and its level; the wheel unloading dQ/Q0 = (Q0 -
/// Q_min) / Q0 of each wheel (Q0 its static load, Q_min its smallest normal contact force of
/// the envelope) and the largest. Into extra.numbers and extra.texts ("comfort: ...", "wheel
/// unloading: ..."); nothing for other vehicles.
void addRailVehicleChecks(const Scene& scene, const CaseEnvelope& env, SummaryExtra& extra);

}  // namespace flextrack::detail
