#include "flextrack/fe/rigid_body.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace flextrack {

Eigen::VectorXd rigidBodyField(const FeModel& model, const Eigen::Vector3d& t, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& origin) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(model.numDofs());
  for (int node = 0; node < model.numNodes(); ++node) {
    const Eigen::Vector3d u = t + a.cross(Eigen::Vector3d(model.nodes.row(node).transpose()) - origin);
    for (int c = 0; c < 3; ++c) {
      if (model.dof(node, c) >= 0) r(model.dof(node, c)) = u(c);
      if (model.dof(node, 3 + c) >= 0) r(model.dof(node, 3 + c)) = a(c);
    }
  }
  return r;
}

RigidBodyModes rigidBodyModes(const FeModel& model) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  const int n = model.numDofs();
  RigidBodyModes out;
  out.basis.resize(n, 0);
  if (n == 0) return out;
  // The fields, about the centroid (rotations about a far origin would be nearly parallel to
  // the translations), each scaled to unit norm; an empty field (all its DOFs fixed) is dropped.
  const Eigen::Vector3d c = model.nodes.colwise().mean().transpose();
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  Eigen::MatrixXd R(n, model.dim == 2 ? 3 : 6);
  int k = 0;
  auto add = [&](const Eigen::VectorXd& f) {
    const double norm = f.norm();
    if (norm > 0) R.col(k++) = f / norm;
  };
  for (int d = 0; d < model.dim; ++d) add(rigidBodyField(model, Eigen::Vector3d::Unit(d), zero, c));
  if (model.dim == 2) add(rigidBodyField(model, zero, Eigen::Vector3d::UnitZ(), c));
  else for (int d = 0; d < 3; ++d) add(rigidBodyField(model, zero, Eigen::Vector3d::Unit(d), c));
  if (k == 0) return out;
  // Orthonormal basis Q of their span. The entries of R are exact to eps relative, so
  // dependent combinations (a rotation about the axis of a chain of nodes without rotation
  // DOFs: a zero field) have singular values of order sqrt(k) eps; 100 k eps separates them
  // from any real field (unit columns: the largest singular value is between 1 and sqrt(k)).
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd_r(R.leftCols(k), Eigen::ComputeThinU);
  int rank = 0;
  while (rank < k && svd_r.singularValues()(rank) > 100 * k * eps * svd_r.singularValues()(0)) ++rank;
  out.fields = rank;
  const Eigen::MatrixXd Q = svd_r.matrixU().leftCols(rank);
  // Null space of K Q, tested row by row against the round-off of the product. An exact
  // rigid motion q = Q v (|v| = 1) gives K q = 0 in exact arithmetic; computed, entry i is a
  // sum of at most w products (w = most nonzeros in a row) and errs by at most
  // gamma_w (|K| |Q| |v|)_i <= w eps d_i, d_i = (|K| |Q| 1)_i (Higham, Sec. 3.5). Q carries a few
  // eps of rounding per entry (coordinates, the SVD), which K multiplies in the same pattern.
  // So with the rows of K Q scaled by 1 / d_i, a rigid direction has every entry below
  // w eps and a 2-norm below w eps sqrt(n): tol = 10 w eps sqrt(n). The scaling matters: a
  // global ||K|| would compare a support's axial reaction EA / l with the bending stiffness
  // 12 EI / l^3 of the finest elements, a ratio that falls as l^2 on a refined beam. A
  // support makes the rows next to it the reactions -K_fs q_s, of the order of d_i there:
  // scaled entries of order one, ten orders above tol at 1e6 DOFs. (Row scaling by positive
  // factors does not change the null space.)
  const Eigen::SparseMatrix<double>& K = model.K;
  int w = 1;
  for (int col = 0; col < K.outerSize(); ++col) {
    int nnz = 0;
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it) ++nnz;
    w = std::max(w, nnz);
  }
  Eigen::MatrixXd KQ = K * Q;
  const Eigen::VectorXd d = (K.cwiseAbs() * Q.cwiseAbs()).rowwise().sum();
  for (int i = 0; i < n; ++i) KQ.row(i) *= d(i) > 0 ? 1.0 / d(i) : 0.0;  // d_i = 0: K q = 0 there
  const double tol = 10 * w * eps * std::sqrt(static_cast<double>(n));
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd_k(KQ, Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd_k.singularValues();  // descending
  int first_null = rank;
  while (first_null > 0 && s(first_null - 1) <= tol) --first_null;
  const int r = rank - first_null;
  out.basis = Q * svd_k.matrixV().rightCols(r);
  if (r > 0) out.rigid_residual = s(first_null) / tol;
  if (first_null > 0) out.nearest_other = s(first_null - 1) / tol;
  return out;
}

std::string RigidBodyModes::summary() const {
  std::ostringstream os;
  os.precision(2);
  os << count() << " of " << fields << " rigid-body fields strain free (null space of K over the rigid motions";
  if (count() > 0) os << ", residual " << rigid_residual << " of the round-off bound";
  if (std::isfinite(nearest_other)) os << ", next " << nearest_other << " times the bound";
  os << ")";
  return os.str();
}

}  // namespace flextrack
