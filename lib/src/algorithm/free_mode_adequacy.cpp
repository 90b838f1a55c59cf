// Inertia relief of a free structure under the vehicle's traction, and the share of its elastic
// static response the kept modes miss (free_mode_adequacy.hpp; docs/theory.md, "Kept modes of a
// free structure: inertia relief").

#include "flextrack/algorithm/free_mode_adequacy.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "flextrack/fe/rigid_body.hpp"
#include "flextrack/linalg/sparse_cholesky.hpp"

namespace flextrack {

Eigen::VectorXd unitTractionLoad(const ReducedModel& model, double s) {
  const ContactKinematics& ck = model.contact();
  const Eigen::Vector3d& e = ck.direction();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(model.spec().structure.numDofs());
  std::vector<int> carrying;
  for (int k = 0; k < ck.numWheels(); ++k) {
    if (ck.zone(k, s) != TrackZone::Structure) continue;
    bool along = true;  // the wheel's contact takes a force along e (a free component is along or across it)
    for (int c = 0; c < ck.dim(); ++c)
      if (e(c) != 0 && !ck.wheels()[k].constrained[c]) along = false;
    if (along) carrying.push_back(k);
  }
  if (carrying.empty()) return f;
  const Eigen::Vector3d F = e / static_cast<double>(carrying.size());
  WheelStencil st;
  for (int k : carrying) {
    ck.stencil(k, s, Side::kAhead, st);
    // The generalised load of a force F at the contact: G^T F (Eq. (63), the transpose of the
    // contact's interpolation), over the stencil's free DOFs.
    for (int c = 0; c < 12; ++c) {
      if (st.dof[c] < 0) continue;
      for (int i = 0; i < ck.dim(); ++i) f(st.dof[c]) += F(i) * st.N(i, c);
    }
  }
  return f;
}

namespace {

/// The elastic static response of a free structure under a load, by inertia relief: the rigid
/// fields R, the factor of K with a statically determinate DOF set held.
class InertiaRelief {
 public:
  explicit InertiaRelief(const FeModel& s) : K_(s.K) {
    R_ = rigidBodyModes(s).basis;
    MR_ = s.M * R_;
    const int r = static_cast<int>(R_.cols()), n = s.numDofs();
    mrr_ = (R_.transpose() * MR_).ldlt();
    // r DOFs on which the rigid fields are independent (pivoted QR of R^T: the best conditioned
    // r rows of R). Holding them removes every rigid motion, and r constraints against r rigid
    // fields are statically determinate: a self-equilibrated load leaves them no reaction.
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(R_.transpose());
    if (qr.rank() < r) {
      reason_ = "the rigid-body fields are not independent on the structure's DOFs";
      return;
    }
    held_.assign(n, false);
    for (int i = 0; i < r; ++i) held_[qr.colsPermutation().indices()(i)] = true;
    double diag = 0;
    for (int i = 0; i < n; ++i) diag = std::max(diag, std::abs(K_.coeff(i, i)));
    std::vector<Eigen::Triplet<double>> t;
    for (int j = 0; j < K_.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(K_, j); it; ++it)
        if (it.row() >= it.col() && !held_[it.row()] && !held_[it.col()]) t.emplace_back(it.row(), it.col(), it.value());
    for (int i = 0; i < n; ++i)
      if (held_[i]) t.emplace_back(i, i, diag > 0 ? diag : 1.0);
    Eigen::SparseMatrix<double> lower(n, n);
    lower.setFromTriplets(t.begin(), t.end());
    if (!chol_.factorize(lower))
      reason_ = "the structure's stiffness with its rigid motion held could not be factorised (a mechanism?)";
  }

  const std::string& reason() const { return reason_; }

  /// u_e = P^T K^+ P f. Sets `residual` to |K u_e - P f| / |P f| (the held DOFs' reaction: zero
  /// to round-off for a determinate set).
  Eigen::VectorXd elastic(const Eigen::VectorXd& f, double& residual) const {
    const Eigen::VectorXd y = f - MR_ * mrr_.solve(R_.transpose() * f);  // P f: R^T P f = 0
    Eigen::VectorXd u = y;
    for (std::size_t i = 0; i < held_.size(); ++i)
      if (held_[i]) u(i) = 0;
    chol_.solveInPlace(u);
    u -= R_ * mrr_.solve(MR_.transpose() * u);  // P^T: R^T M u_e = 0
    const double ny = y.norm();
    residual = ny > 0 ? (K_ * u - y).norm() / ny : 0.0;
    return u;
  }

 private:
  const Eigen::SparseMatrix<double>& K_;
  Eigen::MatrixXd R_, MR_;
  Eigen::LDLT<Eigen::MatrixXd> mrr_;
  std::vector<bool> held_;
  SparseCholesky chol_;
  std::string reason_;
};

/// c = Lambda^-1 phi^T f over the kept flexible modes (zero for the rigid and zero-energy ones),
/// from the rail rows of phi_1 (f lives on the rail DOFs): the kept modes' static response
/// phi c, whose work is c . phi^T f.
Eigen::VectorXd keptCoordinates(const ReducedModel& model, const Eigen::VectorXd& f, double& work) {
  const Modes& m = model.structureModes();
  Eigen::VectorXd fb = Eigen::VectorXd::Zero(model.phi1b().rows());
  for (int d = 0; d < f.size(); ++d)
    if (f(d) != 0) {
      if (model.phi1bRow(d) < 0) throw std::logic_error("freeModeAdequacy: a wheel load off the rail DOFs");
      fb(model.phi1bRow(d)) = f(d);  // a stencil's DOFs are rail DOFs
    }
  const Eigen::VectorXd g = model.phi1b().transpose() * fb;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(g.size());
  for (int j = m.firstFlexible(); j < g.size(); ++j)
    if (m.lambda(j) > 0) c(j) = g(j) / m.lambda(j);
  work = c.dot(g);
  return c;
}

/// A structure displacement probe as a sparse row on the structure's DOFs (e_P, with the rows of
/// phi_1 there): a DOF, or the rail point's stencil row of its component. Empty if not one.
struct ProbeRow {
  std::vector<std::pair<int, double>> entries;  ///< (DOF, weight)
  Eigen::MatrixXd phi;                          ///< their rows of phi_1
};

ProbeRow probeRow(const ReducedModel& model, const Probe& p) {
  ProbeRow r;
  if (p.quantity != Probe::Quantity::Displacement || p.kind == Probe::Kind::VehicleDof) return r;
  if (p.kind == Probe::Kind::StructureDof) {
    const int d = model.spec().structure.dof(p.node, p.component);
    if (d >= 0) r.entries.push_back({d, 1.0});
  } else {
    WheelStencil st;
    model.contact().railPointStencil(p.rail, p.position, Side::kAhead, st);
    for (int c = 0; c < 12; ++c)
      if (st.dof[c] >= 0 && st.N(p.component, c) != 0) r.entries.push_back({st.dof[c], st.N(p.component, c)});
  }
  r.phi.resize(static_cast<Eigen::Index>(r.entries.size()), model.m1());
  try {
    for (std::size_t i = 0; i < r.entries.size(); ++i)
      r.phi.row(static_cast<Eigen::Index>(i)) = model.phi1Row(r.entries[i].first);
  } catch (const std::out_of_range&) {  // phi_1 pruned to other rows (ModelSpec::prune_phi1): not checked
    r.entries.clear();
  }
  return r;
}

}  // namespace

double ProbeTractionStatics::missed() const { return full != 0 ? std::abs(kept - full) / std::abs(full) : 0.0; }

namespace {

/// The probes' deflections at one position: keep, per probe, the position of the largest |full|.
void updateProbes(const std::vector<ProbeRow>& rows, const Eigen::VectorXd& u, const Eigen::VectorXd& c, double s,
                  std::vector<ProbeTractionStatics>& out) {
  for (std::size_t j = 0; j < rows.size(); ++j) {
    if (rows[j].entries.empty()) continue;
    double full = 0, kept = 0;
    for (std::size_t i = 0; i < rows[j].entries.size(); ++i) {
      full += rows[j].entries[i].second * u(rows[j].entries[i].first);
      kept += rows[j].entries[i].second * rows[j].phi.row(static_cast<Eigen::Index>(i)).dot(c);
    }
    if (std::abs(full) > std::abs(out[j].full)) out[j] = {static_cast<int>(j), full, kept, s};
  }
}

}  // namespace

FreeModeAdequacy freeModeAdequacy(const ReducedModel& model, const std::vector<double>& positions,
                                  const std::vector<Probe>& probes) {
  FreeModeAdequacy out;
  const ModelSpec& spec = model.spec();
  if (model.structureModes().rigid == 0) {
    out.reason = "the structure is supported";
    return out;
  }
  if (spec.structure_given) {
    out.reason = "the structure is given by its modes (modal input): no stiffness matrix";
    return out;
  }
  const InertiaRelief relief(spec.structure);
  if (!relief.reason().empty()) {
    out.reason = relief.reason();
    return out;
  }
  out.missed = -std::numeric_limits<double>::infinity();
  std::vector<ProbeRow> rows;
  for (const Probe& p : probes) rows.push_back(probeRow(model, p));
  std::vector<ProbeTractionStatics> at(probes.size());
  for (double s : positions) {
    const Eigen::VectorXd f = unitTractionLoad(model, s);
    if (f.isZero(0)) continue;
    double residual = 0;
    const Eigen::VectorXd u = relief.elastic(f, residual);
    // A determinate hold leaves K u_e = P f to the solve's round-off (about eps times the
    // condition number of K on the flexible modes); 1e-6 catches a hold that takes a reaction
    // (a set that is not determinate gives an O(1) residual) with room for a slender model's
    // 1e8 condition number.
    if (!(residual < 1e-6)) {
      out.reason = "the inertia-relief solve does not balance (|K u - P f| / |P f| = " + std::to_string(residual) + ")";
      out.missed = 0;
      return out;
    }
    double kept = 0;
    const Eigen::VectorXd c = keptCoordinates(model, f, kept);
    const double full = f.dot(u);
    if (!(full > 0)) continue;  // the traction does not deform the structure there
    updateProbes(rows, u, c, s, at);
    ++out.positions;
    const double missed = 1 - kept / full;
    if (missed > out.missed) {
      out.missed = missed;
      out.s = s;
      out.work_full = full;
      out.work_kept = kept;
    }
  }
  if (out.positions == 0) {
    out.reason = "the traction deforms the structure at none of the vehicle's positions";
    out.missed = 0;
    return out;
  }
  for (const ProbeTractionStatics& p : at)
    if (p.probe >= 0) out.probes.push_back(p);
  out.available = std::isfinite(out.missed);
  if (!out.available) out.reason = "non-finite inertia-relief response";
  return out;
}

}  // namespace flextrack
