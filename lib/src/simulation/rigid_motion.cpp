#include "simulation/rigid_motion.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <stdexcept>

#include "common/text_detail.hpp"
#include "flextrack/fe/rigid_body.hpp"

namespace flextrack::detail {

namespace {

// The rigid fields of a body of `dim`: columns of phi1MRigid (x, y[, z] translations, then
// the rotations about x, y, z; planar: about z only).
std::vector<int> rigidColumns(int dim) { return dim == 2 ? std::vector<int>{0, 1, 5} : std::vector<int>{0, 1, 2, 3, 4, 5}; }

}  // namespace

RigidFit rigidFit(const ReducedModel& model, const std::string& what) {
  const std::vector<int> cols = rigidColumns(model.dim());
  const int k = static_cast<int>(cols.size()), m1 = model.m1(), dim = model.dim();
  RigidFit f;
  f.rigid = model.structureModes().rigid;
  if (f.rigid != k)
    throw std::invalid_argument(what + ": needs a free structure with its " + std::to_string(k) +
                                " rigid-body modes kept (found " + std::to_string(f.rigid) +
                                "): the rigid motion of a supported structure is its supports'");
  Eigen::MatrixXd P(m1, k);
  for (int j = 0; j < k; ++j) P.col(j) = model.phi1MRigid().col(cols[j]);
  // phi_r^T M phi_r = 1 and R = phi_r C (the rigid modes span the fields): R^T M R = C^T C
  // with C = phi_r^T M R, the rigid modes' rows of P.
  const Eigen::MatrixXd C = P.topRows(f.rigid);
  const Eigen::MatrixXd Mrr = C.transpose() * C;
  f.fit = Mrr.ldlt().solve(P.transpose());
  f.moment = P.leftCols(dim).transpose();
  f.mass = Mrr(0, 0);
  // First moments of the translations on the rotations about the origin: e_i . (e_j x m c).
  if (dim == 3) f.centre = Eigen::Vector3d(Mrr(1, 5), Mrr(2, 3), Mrr(0, 4)) / f.mass;
  else f.centre = Eigen::Vector3d(-Mrr(0, 2), Mrr(1, 2), 0.0) / f.mass;
  return f;
}

void makeRelativeToRigid(const ReducedModel& model, const Probe& p, const std::string& name, ProbeRows& r) {
  if (p.sectionForce()) throw std::invalid_argument(name + ".relative_to: applies to displacements and their rates");
  const RigidFit f = rigidFit(model, name + ".relative_to");
  if (p.kind != Probe::Kind::VehicleDof) {  // the flexible modes: M-orthogonal to every rigid field
    r.r1.head(f.rigid).setZero();
    return;
  }
  if (p.quantity != Probe::Quantity::Displacement)
    throw std::invalid_argument(name + ".relative_to: a vehicle probe is relative to the structure's rigid motion as a "
                                "displacement only (its velocity and acceleration are absolute)");
  // The structure's rigid field at the vehicle point x(s) = X + arm + s e: translation c is
  // t_c + theta . (x x e_c), rotation c is theta_c; planar fits have theta_z only.
  const int dim = model.dim();
  const Eigen::MatrixXd T = f.fit.topRows(dim);
  Eigen::MatrixXd Th = Eigen::MatrixXd::Zero(3, model.m1());
  if (dim == 3) Th = f.fit.bottomRows(3);
  else Th.row(2) = f.fit.row(2);
  const FeModel& s2 = model.spec().vehicle;
  const Eigen::Vector3d X = s2.nodes.row(p.node).transpose() + p.arm, e = model.contact().direction();
  if (p.component >= 3) {
    r.r1 -= Th.row(p.component - 3).transpose();
    return;
  }
  const Eigen::Vector3d ec = Eigen::Vector3d::Unit(p.component);
  r.r1 -= (T.row(p.component).transpose() + Th.transpose() * X.cross(ec));
  r.r1_s = -(Th.transpose() * e.cross(ec));
}

RigidMotionColumns::RigidMotionColumns(const ReducedModel& model, const RunSpec& run)
    : model_(model), rigid_body_(run.rigid_body), modal_(run.modal_amplitudes) {
  if (!rigid_body_) return;
  fit_ = rigidFit(model, "output.rigid_body");
  const FeModel& s2 = model.spec().vehicle;
  const VehicleReduction& red = model.vehicleReduction();
  const int dim = model.dim();
  total_c_.resize(dim, model.nc());
  total_n_.resize(dim, model.m2());
  double m2 = 0;
  for (int c = 0; c < dim; ++c) {
    const Eigen::VectorXd r = rigidBodyField(s2, Eigen::Vector3d::Unit(c), Eigen::Vector3d::Zero());
    const Eigen::VectorXd M2r = s2.M * r;
    total_c_.row(c) = (red.phiTilde2.transpose() * M2r).transpose();
    if (model.m2() > 0) total_n_.row(c) = (red.phi2n.transpose() * M2r).transpose();
    m2 = std::max(m2, r.dot(M2r));
  }
  total_mass_ = fit_.mass + m2;
}

void RigidMotionColumns::addColumns(const ReducedModel& model, const RunSpec&, std::vector<std::string>& columns) {
  const int dim = model.dim();
  if (rigid_body_) {
    for (int c = 0; c < dim; ++c) columns.push_back(std::string("cm_") + kAxisNames[c] + " [m]");
    for (int c = dim == 2 ? 2 : 0; c < 3; ++c) columns.push_back(std::string("theta_") + kAxisNames[c] + " [rad]");
    for (int c = 0; c < dim; ++c) columns.push_back(std::string("cm_total_") + kAxisNames[c] + " [m]");
  }
  if (modal_) {
    for (int j = 0; j < model.m1(); ++j) columns.push_back("eta1_" + std::to_string(j + 1) + " [kg^1/2 m]");
    for (int j = 0; j < model.m2(); ++j) columns.push_back("eta2_" + std::to_string(j + 1) + " [kg^1/2 m]");
  }
}

// r^T (M_1 q_1 + M_2 q_2) along each axis, q_2 = phi~_2 q_2b + phi_2n eta_2 with the travel in q_2b.
void RigidMotionColumns::totalMoment(const RunState& x, Eigen::Ref<Eigen::VectorXd> out) const {
  const int m1 = model_.m1(), m2 = model_.m2();
  for (int a = 0; a < model_.dim(); ++a) {
    out(a) = fit_.moment.row(a).dot(x.eta.head(m1)) + total_c_.row(a).dot(x.rec.q2b);
    if (m2 > 0) out(a) += total_n_.row(a).dot(x.eta.tail(m2));
  }
}

void RigidMotionColumns::start(const RunState& x) {
  if (!rigid_body_) return;
  total0_.resize(model_.dim());
  totalMoment(x, total0_);
}

void RigidMotionColumns::fill(const RunState& x, Eigen::Ref<Eigen::VectorXd> own) {
  const int dim = model_.dim(), m1 = model_.m1(), m2 = model_.m2();
  int c = 0;
  if (rigid_body_) {
    const auto e1 = x.eta.head(m1);
    for (int a = 0; a < dim; ++a) own(c++) = fit_.moment.row(a).dot(e1) / fit_.mass;
    for (int a = dim; a < fit_.fit.rows(); ++a) own(c++) = fit_.fit.row(a).dot(e1);
    totalMoment(x, own.segment(c, dim));
    own.segment(c, dim) = (own.segment(c, dim) - total0_) / total_mass_;
    c += dim;
  }
  if (modal_) own.segment(c, m1 + m2) = x.eta;
}

}  // namespace flextrack::detail
