#pragma once
// Switch points of the contact (a wheel crossing an element boundary, entering or leaving the
// structure): where they fall in time, and what the run says about them. The velocity update
// itself is velocityJump (reduced_model.hpp); simulate() sequences them.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flextrack/motion.hpp"
#include "flextrack/reduced_model.hpp"

namespace flextrack::detail {

/// Wheel w is on the structure on one side of a switch point and on rigid track on the other.
bool entersOrLeaves(const Workspace& before, const Workspace& after, int w);

/// The vehicle positions s in (min(s_lo, s_hi), max(s_lo, s_hi)] where a wheel reaches a kink
/// of its rail's profile (a piecewise-linear table: r' jumps), increasing. Empty without one.
std::vector<double> profileKinks(const ReducedModel& model, double s_lo, double s_hi);

/// Root of s(t) = s_e in [ta, tb] by bisection (s monotone there): 60 halvings reach the
/// double-precision resolution of any interval.
double crossingTime(const MotionProfile& m, double s_e, double ta, double tb);

/// A wheel entering or leaving the structure where the rail end is not where the rigid track is
/// (a free or moving structure): the wheel's position jumps by the mismatch and the fixed track
/// takes (or gives) its transverse momentum. No impulse can remove a position jump: a note says
/// so instead of carrying on silently. `before` / `after` are evaluated at the switch point on
/// either side; `rec` is scratch. At most 50 notes.
void noteDisplacedRailEnds(const ReducedModel& model, const Workspace& before, const Workspace& after,
                           const Eigen::VectorXd& eta, const Eigen::VectorXd& eta_dot, const Eigen::VectorXd& eta_ddot,
                           double te, Recovered& rec, std::vector<std::string>& notes);

/// A note per wheel that enters or leaves the structure at a velocity update that changed the
/// kinetic energy by dW with the plastic loss `dissipated` and |delta eta'| = `jump`.
void noteEntriesAndExits(const ReducedModel& model, const Workspace& before, const Workspace& after, double te,
                         double dW, double dissipated, double jump, std::vector<std::string>& notes);

}  // namespace flextrack::detail
