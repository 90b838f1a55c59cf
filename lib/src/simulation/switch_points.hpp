#pragma once
// Switch points of the contact (a wheel crossing an element boundary, entering or leaving the
// structure): where they fall in time, and what the run says about them. The velocity update
// itself is velocityJump (reduced_model.hpp); simulate() sequences them.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flextrack/track/motion.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/algorithm/recover.hpp"

namespace flextrack::detail {

/// Wheel w is on the structure on one side of a switch point and on rigid track on the other.
bool entersOrLeaves(const Workspace& before, const Workspace& after, int w);

/// ContactKinematics::switchPoints from a table of every wheel's stations sorted once: the
/// same points in the same order, found by one bisection and a walk over the points near the
/// interval instead of a bisection per wheel, a sort and an allocation per step.
class SwitchPointTable {
 public:
  explicit SwitchPointTable(const ContactKinematics& ck);
  /// The points of ck.switchPoints(s_lo, s_hi), into `out` (cleared first).
  void find(double s_lo, double s_hi, std::vector<double>& out) const;

 private:
  std::vector<double> v_;    // station - offset_k over every wheel k and station, increasing
  std::vector<double> tol_;  // the tolerance of each (1e-12 of its rail's length)
  double max_tol_ = 0;
};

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

/// The velocity updates of a run that mattered, summed for one note per run (a long train has
/// two per axle where its wheels enter and leave, each with the same story) and listed one by
/// one in RunResult::velocity_jump_events.
struct VelocityUpdateLog {
  long count = 0;                      ///< updates
  long at_ends = 0;                    ///< of them, where a wheel enters or leaves the structure
  long entering = 0, leaving = 0;      ///< the wheels that entered / left at them
  double change = 0;                   ///< total change of the kinetic energy [J]
  double dissipated = 0;               ///< total plastic loss [J] (>= 0)
  VelocityJumpEvent largest;           ///< the update whose energy change is of largest magnitude
  VelocityJumpEvent largest_jump;      ///< the update of largest |delta eta'|
  /// One update at te: |delta eta'| = jump, the kinetic energy changed by dW, the plastic
  /// impulse dissipated `lost`; appended to `events` while it holds fewer than
  /// RunResult::kMaxListedJumps.
  void add(const ReducedModel& model, const Workspace& before, const Workspace& after, double te, double jump,
           double dW, double lost, std::vector<VelocityJumpEvent>& events);
  /// "N velocity updates ...: ...", "" when count is 0.
  std::string note() const;
};

}  // namespace flextrack::detail
