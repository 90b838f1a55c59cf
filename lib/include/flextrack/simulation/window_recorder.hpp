#pragma once
/// @file
/// Study metrics over a window of a run (output.window, docs/scene-format.md): for every
/// output column but the time, the peak max |x| and the RMS sqrt(int x^2 dt / T) over the
/// output rows from t_from to the end, the integral by the trapezoidal rule between the rows
/// and T the span of those rows. `flextrack run` takes them from the rows of its history
/// (windowMetrics, report/output.hpp); a sweep case, which keeps no rows, from a WindowRecorder
/// of its run loop. Both add the same terms in the same order, so they give the same doubles
/// (tests/simulation/window_recorder_test.cpp).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flextrack/simulation/observers.hpp"

namespace flextrack {

/// The peak max |x| and the RMS sqrt(int x^2 dt / T) (trapezoidal rule on the rows) of a
/// history column over a window of the run.
struct WindowMetric {
  std::string column;
  double peak = 0;
  double rms = 0;
};

/// Keeps, per column, the running peak, the running trapezoidal integral of x^2 and the last
/// row's value over the rows with t >= t_from: O(columns) storage, allocated in begin(), no
/// allocation per row, no row kept.
class WindowRecorder final : public RunObserver {
 public:
  /// @param t_from the window's start [s] (Scene::window_from).
  explicit WindowRecorder(double t_from) : t_from_(t_from) {}
  void begin(const ReducedModel& model, const RunSpec& run, const std::vector<std::string>& columns) override;
  bool record(const RunState& x, const Eigen::VectorXd& row) override;
  /// One per column but "t [s]", in column order; empty when fewer than two rows lie in the
  /// window (an RMS needs an interval).
  std::vector<WindowMetric> metrics() const;
  long rows() const { return rows_; }         ///< rows in the window so far
  double tFrom() const { return t_from_; }     ///< [s]
  double tLast() const { return t_last_; }     ///< time of the last row in the window [s]

 private:
  double t_from_;
  std::vector<std::string> names_;           // the columns but t
  Eigen::VectorXd peak_, integral_, last_;   // per column: max |x|, int x^2 dt, x at the last row
  long rows_ = 0;
  double t_first_ = 0, t_last_ = 0;
};

}  // namespace flextrack
