// Envelope of one run (case_envelope.hpp), from the rows of a history or from the run loop's
// EnvelopeRecorder. Both reduce with ColumnEnvelope::add, so they agree to the bit.

#include "flextrack/simulation/case_envelope.hpp"

#include <algorithm>
#include <cmath>

namespace flextrack {

namespace {

int columnIndex(const std::vector<std::string>& columns, const std::string& name) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

/// The F_w columns of wheel k (x, y [, z]), or an empty list when one is missing.
std::vector<int> wheelForceColumns(const std::vector<std::string>& columns, int k, int dim) {
  std::vector<int> cols;
  for (int c = 0; c < dim; ++c) {
    cols.push_back(columnIndex(columns, "F_w" + std::to_string(k) + "_" + "xyz"[c] + " [N]"));
    if (cols.back() < 0) return {};
  }
  return cols;
}

/// The smallest wheel force over the wheels (the first wheel on ties).
void takeLowestWheel(CaseEnvelope& env) {
  for (std::size_t k = 0; k < env.wheels.size(); ++k)
    if (!env.has_wheel_force || env.wheels[k].min_normal < env.min_wheel_force) {
      env.has_wheel_force = true;
      env.min_wheel_force = env.wheels[k].min_normal;
      env.t_min_wheel_force = env.wheels[k].t;
      env.s_min_wheel_force = env.wheels[k].s;
      env.min_force_wheel = static_cast<int>(k);
    }
}

}  // namespace

const ColumnEnvelope* CaseEnvelope::column(const std::string& name) const {
  for (const ColumnEnvelope& e : columns)
    if (e.column == name) return &e;
  return nullptr;
}

void takePeaks(const std::vector<ColumnEnvelope>& peaks, CaseEnvelope& env) {
  for (const ColumnEnvelope& p : peaks)
    for (ColumnEnvelope& e : env.columns) {
      if (e.column != p.column) continue;
      if (p.max > e.max) e.max = p.max, e.t_max = p.t_max, e.s_max = p.s_max;
      if (p.min < e.min) e.min = p.min, e.t_min = p.t_min, e.s_min = p.s_min;
      if (std::abs(e.max) > e.abs_max) e.abs_max = std::abs(e.max), e.t_abs = e.t_max;
      if (std::abs(e.min) > e.abs_max) e.abs_max = std::abs(e.min), e.t_abs = e.t_min;
    }
}

CaseEnvelope envelopeOf(const RunResult& r, const Eigen::Vector3d& gravity, int dim) {
  CaseEnvelope env;
  if (r.rows.empty()) return env;
  const int cs = columnIndex(r.columns, "s [m]");
  env.rows = static_cast<long>(r.rows.size());
  env.t_first = r.rows.front()(0);
  env.t_last = r.rows.back()(0);
  for (int c = 1; c < static_cast<int>(r.columns.size()); ++c) {
    ColumnEnvelope e;
    e.column = r.columns[c];
    bool first = true;
    for (const Eigen::VectorXd& row : r.rows) {
      e.add(row(c), row(0), cs >= 0 ? row(cs) : 0.0, first);
      first = false;
    }
    env.columns.push_back(e);
  }
  takePeaks(r.peaks, env);
  if (!(gravity.norm() > 0)) return env;
  const Eigen::Vector3d gdir = gravity.normalized();
  for (int k = 0;; ++k) {
    const std::vector<int> cols = wheelForceColumns(r.columns, k, dim);
    if (cols.empty()) break;
    WheelEnvelope w;
    bool first = true;
    for (const Eigen::VectorXd& row : r.rows) {
      double N = 0;  // F_c is the force of the vehicle on the structure: > 0 along g in compression
      for (int c = 0; c < dim; ++c) N += row(cols[c]) * gdir(c);
      if (first || N < w.min_normal) w = {N, row(0), cs >= 0 ? row(cs) : 0.0};
      first = false;
    }
    env.wheels.push_back(w);
  }
  takeLowestWheel(env);
  return env;
}

CaseEnvelope envelopeOf(const EnvelopeRecorder& rec, const std::vector<std::string>& columns) {
  CaseEnvelope env;
  if (rec.rows() == 0) return env;
  env.rows = rec.rows();
  env.t_first = rec.tFirst();
  env.t_last = rec.tLast();
  env.columns = rec.columns();
  // The recorder has a wheel per contact (with gravity); the table keeps them when the history
  // prints the wheel forces, as envelopeOf(RunResult) does.
  if (columnIndex(columns, "F_w0_x [N]") >= 0) env.wheels = rec.wheels();
  takeLowestWheel(env);
  return env;
}

}  // namespace flextrack
