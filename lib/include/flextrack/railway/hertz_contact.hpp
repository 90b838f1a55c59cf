#pragma once
/// @file
/// The wheel-rail contact spring from Hertz's law (docs/theory.md, "Rail vehicles", "Contact
/// spring"): the compression delta = G P^(2/3) of a wheel under the load P (G the Hertz
/// coefficient [m / N^(2/3)]) is stiffened to its tangent at the static load P0,
///   k_H = dP / d delta = 3 / (2 G) P0^(1/3).

#include <Eigen/Core>
#include <functional>

#include "flextrack/railway/coach.hpp"

namespace flextrack {

/// k_H = 3 / (2 G) P0^(1/3) [N/m].
/// @throws std::invalid_argument if G or P0 is not a positive finite number.
double linearisedHertzStiffness(double hertz_coefficient, double static_load);

/// `train` with a linearised Hertz spring at every wheel: the static load of each wheel is that of
/// the train on rigid contact (`build` makes the vehicle, makeRailVehicle or makeRailVehicle3d;
/// staticWheelLoads under g), and wheel_contact_stiffness its k_H. For a coach, and for a train
/// whose couplings carry no static force (identical coaches), these are also the static loads
/// with the springs in place: the springs in series with the primary suspension change no load
/// of a statically determinate vehicle.
/// @throws std::invalid_argument (naming the wheel) if a wheel carries no static load, and as
///   `build` and staticWheelLoads.
TrainSpec withHertzContact(TrainSpec train, double hertz_coefficient, const Eigen::Vector3d& g,
                           const std::function<RailVehicle(const TrainSpec&)>& build);

}  // namespace flextrack
