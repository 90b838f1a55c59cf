#pragma once
/// @file
/// Private helpers shared by the integrators in lib/src (not installed).

#include <Eigen/Core>
#include <string>

#include "common/format_double.hpp"
#include "flextrack/integrators/integrator.hpp"

namespace flextrack::detail {

/// Check the initial (or reset) state against the system size and for finiteness.
/// @param who the calling method, for the message ("GeneralizedAlphaIntegrator::initialize").
/// @throws std::invalid_argument naming the vector, its size or the first bad entry.
void checkState(int n, const Eigen::VectorXd& d, const Eigen::VectorXd& v, const char* who);

/// Check that an output time is finite and not before the current time.
/// @throws std::invalid_argument otherwise.
void checkTarget(double t_now, double t_target, const char* who);

/// The fraction of dt below which the remainder of an advance is merged into the previous
/// step instead of being taken as a sliver step (1e-9 dt).
inline constexpr double kSliverFraction = 1e-9;

}  // namespace flextrack::detail
