#pragma once
// Switch points of the contact (a wheel crossing an element boundary, entering or leaving the
// structure): where they fall in time, and what the run says about them. The velocity update
// itself is velocityJump (reduced_model.hpp); simulate() sequences them.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flextrack/track/motion.hpp"
#include "flextrack/model/reduced_model.hpp"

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

/// The velocity updates of a run where wheels enter or leave the structure, summed for one
/// note per run: a long train has two per axle, each with the same story.
struct EntryExitUpdates {
  long count = 0, entering = 0, leaving = 0;  ///< updates, and the wheels that entered / left at them
  double change = 0;       ///< total change of the kinetic energy [J]
  double dissipated = 0;   ///< total plastic loss [J] (>= 0)
  double largest = 0;      ///< the change of largest magnitude [J], with its sign
  double t_largest = 0;    ///< its time [s]
  int wheel_largest = -1;  ///< a wheel entering or leaving there
  bool entering_largest = false;
  /// One update at te that changed the kinetic energy by dW and dissipated `dissipated`; does
  /// nothing when no wheel enters or leaves there.
  void add(const ReducedModel& model, const Workspace& before, const Workspace& after, double te, double dW,
           double dissipated);
  /// "N velocity updates where wheels enter or leave the structure ...", "" when count is 0.
  std::string note() const;
};

}  // namespace flextrack::detail
