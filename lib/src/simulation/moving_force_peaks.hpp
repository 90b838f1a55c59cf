#pragma once
// The maxima of the probes between output rows on the event-driven modal_exact path
// (moving_force_exact.hpp): each mode's closed form on a segment between switch points gives
// the probe and its time derivative anywhere in it, so the extremes of the exact solution are
// found where the derivative changes sign, not only at the rows.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/observers.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/track/motion.hpp"

namespace flextrack::detail {

/// The closed form of every mode on one segment [ta, ta + h] between switch points:
/// m q'' + c q' + k q = f(t), f = sum_p G(:, p) u^p, u = (t - ta) / h, from (d0, v0) at ta.
struct ModalSegment {
  const Eigen::VectorXd& m;
  const Eigen::VectorXd& c;
  const Eigen::VectorXd& k;
  const Eigen::VectorXd& d0;
  const Eigen::VectorXd& v0;
  const Eigen::Matrix<double, Eigen::Dynamic, 4>& G;
  double ta = 0, h = 0;
  /// The state at ta + tau (0 <= tau <= h): d, v, a = (f - c v - k d) / m and, when `jerk` is
  /// not null, a' = (f' - c a - k v) / m (the load is C^1 along the run: f' exists).
  void at(double tau, Eigen::VectorXd& d, Eigen::VectorXd& v, Eigen::VectorXd& a, Eigen::VectorXd* jerk) const;
};

/// Extremes of the probe columns that are linear functionals of eta_1 alone (displacements
/// and accelerations of structure points: value = r1 . eta_1 or r1 . eta_1'') over the whole
/// run, rows and the instants between them. Each segment is cut into pieces no longer than a
/// quarter of the half-period of the highest mode kept, pi / (4 omega_max), so that the
/// derivative changes sign at most once in a piece; a sign change is refined to its root by
/// regula falsi (Illinois), where the probe is evaluated.
class PeakFinder {
 public:
  /// @param omega_max the highest undamped circular frequency of the modes [rad/s]
  void begin(const ReducedModel& model, const RunSpec& run, const std::vector<std::string>& columns, double omega_max);
  /// The values of the probes at (t, s) with the state (d, a): a candidate (the rows, the
  /// segments' ends).
  void take(double t, double s, const Eigen::VectorXd& d, const Eigen::VectorXd& a);
  /// The extremes inside [ta, ta + h] up to t_end (the rows' end: a failed run stops there).
  void search(const ModalSegment& seg, double t_end, const MotionProfile& motion);
  /// RunResult::peaks: one ColumnEnvelope per probe column found here.
  void finish(RunResult& res) const;

 private:
  struct Probe {
    Eigen::VectorXd r1;   ///< m1
    bool acceleration;    ///< the column is r1 . eta_1'' (else r1 . eta_1)
    ColumnEnvelope env;
    bool any = false;
  };
  double value(const Probe& p, const Eigen::VectorXd& d, const Eigen::VectorXd& a) const;
  double slope(const Probe& p, const Eigen::VectorXd& v, const Eigen::VectorXd& jerk) const;
  std::vector<Probe> probes_;
  int m1_ = 0;
  double piece_ = 0;  ///< the longest piece [s]
  Eigen::VectorXd d_, v_, a_, j_;  // scratch
  std::vector<double> slope_a_;    // per probe: the slope at the piece's start
};

}  // namespace flextrack::detail
