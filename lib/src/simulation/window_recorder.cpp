// Peak and RMS of every output column over a window of the run, kept as the rows pass
// (window_recorder.hpp).

#include "flextrack/simulation/window_recorder.hpp"

#include <algorithm>
#include <cmath>

namespace flextrack {

void WindowRecorder::begin(const ReducedModel& model, const RunSpec& run, const std::vector<std::string>& columns) {
  (void)model, (void)run;
  names_.assign(columns.begin() + (columns.empty() ? 0 : 1), columns.end());
  const Eigen::Index n = static_cast<Eigen::Index>(names_.size());
  peak_ = Eigen::VectorXd::Zero(n);
  integral_ = Eigen::VectorXd::Zero(n);
  last_ = Eigen::VectorXd::Zero(n);
  rows_ = 0;
}

bool WindowRecorder::record(const RunState& x, const Eigen::VectorXd& row) {
  (void)x;
  const double t = row(0);
  if (t < t_from_) return true;
  const double dt = t - t_last_;
  for (Eigen::Index c = 0; c < peak_.size(); ++c) {
    const double v = row(c + 1);
    peak_(c) = std::max(peak_(c), std::abs(v));
    // int x^2 dt: the trapezoid between the last row and this one, the terms and their order
    // of windowMetrics (report/output.hpp), so both give the same doubles.
    if (rows_ > 0) integral_(c) += 0.5 * dt * (v * v + last_(c) * last_(c));
    last_(c) = v;
  }
  if (rows_ == 0) t_first_ = t;
  t_last_ = t;
  ++rows_;
  return true;
}

std::vector<WindowMetric> WindowRecorder::metrics() const {
  std::vector<WindowMetric> out;
  if (rows_ < 2) return out;
  const double T = t_last_ - t_first_;
  for (std::size_t c = 0; c < names_.size(); ++c) {
    const Eigen::Index i = static_cast<Eigen::Index>(c);
    out.push_back({names_[c], peak_(i), std::sqrt(integral_(i) / T)});
  }
  return out;
}

}  // namespace flextrack
