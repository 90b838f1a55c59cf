#pragma once
/// @file
/// The velocity update at a switch point, where B_s or the profile's slope jumps.

#include <Eigen/Core>

#include "flextrack/model/workspace.hpp"

namespace flextrack {

class ReducedModel;

/// Velocity jump where B_s jumps (a wheel entering or leaving the structure over a support
/// with non-zero slope, or crossing an element boundary where the axial rows of G_s jump) or
/// the profile's slope r_s does (a kink of a piecewise-linear table): plastic impulse along the
/// eliminated constraint, T^T Mbar (qbar'+ - qbar'-) = 0, i.e.
///   M0 (eta'+ - eta'-) = -s' [B^T Mcc dBe; Mnc dBe],  dBe = (B_s+ - B_s-) eta_1 + (r_s+ - r_s-).
/// `before` holds B_s behind the switch point (evaluateContact with Side::kBehind for forward
/// travel) and `after` the full evaluate() ahead of it (Side::kAhead). Updates eta_dot in place.
/// Runs only at switch points, so it may allocate (one small LDLT).
/// @return the kinetic energy the impact dissipates [J], 1/2 |qbar'+ - qbar'-|^2 in the Mbar
///   norm (>= 0): with T^T Mbar (qbar'+ - qbar'-) = 0 it is
///   1/2 (s'^2 dBe^T Mcc dBe - d_eta'^T M0 d_eta'). The rest of the
///   kinetic-energy change at the switch point is the impulsive work of the prescribed travel.
double velocityJump(const ReducedModel& model, const Workspace& before, const Workspace& after,
                    double s_dot, const Eigen::VectorXd& eta, Eigen::VectorXd& eta_dot);

}  // namespace flextrack
