// Observers that keep what a run produced (observers.hpp): the whole history, or only its
// envelope.

#include "flextrack/simulation/observers.hpp"

#include <cmath>

#include "flextrack/simulation/simulation.hpp"
#include "simulation/lift_off.hpp"

namespace flextrack {

Eigen::Vector3d contactNormal(const Eigen::Vector3d& gravity, const Eigen::Vector3d& travel) {
  // Gravity less its part along the rail: the direction in the rail's normal plane in which
  // the weight presses the wheel on it. A force along the rail (the braking or driving of the
  // travel, the weight's own along-track part on an incline) has no share in it.
  const Eigen::Vector3d e = travel.normalized();
  const Eigen::Vector3d n = gravity - gravity.dot(e) * e;
  // Gravity along the rail (within 1e-6 rad) presses no wheel on it: no normal.
  return n.norm() > 1e-6 * gravity.norm() ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
}

Eigen::Vector3d contactNormal(const ReducedModel& model) {
  return contactNormal(model.spec().gravity, model.contact().direction());
}

std::string normalForceColumn(int wheel) { return "N_w" + std::to_string(wheel) + " (compression > 0) [N]"; }

bool HistoryRecorder::record(const RunState&, const Eigen::VectorXd& row) {
  rows_.push_back(row);
  return true;
}

void HistoryRecorder::finish(RunResult& result) { result.rows = std::move(rows_); }

void EnvelopeRecorder::begin(const ReducedModel& model, const RunSpec&, const std::vector<std::string>& columns) {
  columns_.assign(columns.size() > 0 ? columns.size() - 1 : 0, ColumnEnvelope{});
  for (std::size_t c = 1; c < columns.size(); ++c) columns_[c - 1].column = columns[c];
  normal_ = contactNormal(model);
  dim_ = model.dim();
  wheels_.assign(normal_.squaredNorm() > 0 ? model.contact().numWheels() : 0, WheelEnvelope{});
  constant_forces_ = detail::constantContactForce(model);
  rows_ = 0;
  t_first_ = t_last_ = 0;
}

bool EnvelopeRecorder::record(const RunState& x, const Eigen::VectorXd& row) {
  const bool first = rows_ == 0;
  const double t = row(0), s = row(2);
  if (first) t_first_ = t;
  t_last_ = t;
  for (std::size_t c = 0; c < columns_.size(); ++c) columns_[c].add(row(static_cast<Eigen::Index>(c + 1)), t, s, first);
  const std::size_t nw = first || !constant_forces_ ? wheels_.size() : 0;  // a constant force: its first row
  for (std::size_t k = 0; k < nw; ++k) {
    double N = 0;  // F_c is the force of the vehicle on the rail: > 0 along the normal in compression
    for (int c = 0; c < dim_; ++c) N += x.rec.contact_force(static_cast<Eigen::Index>(k) * dim_ + c) * normal_(c);
    WheelEnvelope& w = wheels_[k];
    if (first || N < w.min_normal) {
      w.min_normal = N;
      w.t = t;
      w.s = s;
    }
  }
  ++rows_;
  return true;
}

}  // namespace flextrack
