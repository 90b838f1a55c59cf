// Element deformations measured from the geometry (element_rigidity.hpp).

#include "fe/element_rigidity.hpp"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace flextrack::detail {
namespace {

// Column i of U at (node, component), 0 if that DOF is fixed or absent.
double at(const FeModel& m, const Eigen::Ref<const Eigen::MatrixXd>& U, int node, int c, Eigen::Index i) {
  const int d = m.dof(node, c);
  return d >= 0 ? U(d, i) : 0.0;
}

// A beam element from a to b: X holds the scaled nodal displacements of U's columns
// (translations, then h times the rotations, per node), R the span of its rigid motions. With
// R = Q [S; 0] (Householder), the part of x orthogonal to R is Q times the last N - R rows of
// Q^T x, whose dot products are those of the deformations: D += Y^T Y with Y those rows.
template <int N, int C>
void addBeam(const Eigen::Matrix<double, N, C>& rigid, const Eigen::Matrix<double, N, Eigen::Dynamic>& X,
             Eigen::MatrixXd& D) {
  const Eigen::HouseholderQR<Eigen::Matrix<double, N, C>> qr(rigid);
  const Eigen::Matrix<double, N, Eigen::Dynamic> Y = qr.householderQ().adjoint() * X;
  D.noalias() += Y.template bottomRows<N - C>().transpose() * Y.template bottomRows<N - C>();
}

// 3D: a translation t moves both nodes by t; a small rotation omega about node a turns both
// sections by omega (h omega scaled) and moves node b by omega x (x_b - x_a).
void beam3d(const FeModel& m, const Eigen::Ref<const Eigen::MatrixXd>& U, const Element& e, Eigen::MatrixXd& D) {
  const Eigen::Vector3d delta = (m.nodes.row(e.b) - m.nodes.row(e.a)).transpose();
  const double h = delta.norm();
  Eigen::Matrix<double, 12, 6> rigid = Eigen::Matrix<double, 12, 6>::Zero();
  for (int k = 0; k < 3; ++k) {
    rigid(k, k) = rigid(6 + k, k) = 1;
    rigid(3 + k, 3 + k) = rigid(9 + k, 3 + k) = h;
    rigid.block<3, 1>(6, 3 + k) = Eigen::Vector3d::Unit(k).cross(delta);
  }
  Eigen::Matrix<double, 12, Eigen::Dynamic> X(12, U.cols());
  for (Eigen::Index i = 0; i < U.cols(); ++i)
    for (int s = 0; s < 2; ++s)
      for (int c = 0; c < 3; ++c) {
        X(6 * s + c, i) = at(m, U, s == 0 ? e.a : e.b, c, i);
        X(6 * s + 3 + c, i) = h * at(m, U, s == 0 ? e.a : e.b, 3 + c, i);
      }
  addBeam<12, 6>(rigid, X, D);
}

// 2D: the same with Ux, Uy, Rz per node; theta_z moves node b by theta_z (z x delta).
void beam2d(const FeModel& m, const Eigen::Ref<const Eigen::MatrixXd>& U, const Element& e, Eigen::MatrixXd& D) {
  const Eigen::Vector3d delta = (m.nodes.row(e.b) - m.nodes.row(e.a)).transpose();
  const double h = delta.norm();
  Eigen::Matrix<double, 6, 3> rigid;
  rigid << 1, 0, 0,  //
      0, 1, 0,       //
      0, 0, h,       //
      1, 0, -delta.y(),
      0, 1, delta.x(),  //
      0, 0, h;
  Eigen::Matrix<double, 6, Eigen::Dynamic> X(6, U.cols());
  for (Eigen::Index i = 0; i < U.cols(); ++i)
    for (int s = 0; s < 2; ++s) {
      const int node = s == 0 ? e.a : e.b;
      X(3 * s, i) = at(m, U, node, Ux, i);
      X(3 * s + 1, i) = at(m, U, node, Uy, i);
      X(3 * s + 2, i) = h * at(m, U, node, Rz, i);
    }
  addBeam<6, 3>(rigid, X, D);
}

// A bar's stiffness is (EA / h) a a^T with a = [-e; e] on its 2 dim translations: its only
// deformation is the component along a / sqrt 2, elongation / sqrt 2.
void bar(const FeModel& m, const Eigen::Ref<const Eigen::MatrixXd>& U, const Element& e, Eigen::MatrixXd& D) {
  const Eigen::Vector3d axis = (m.nodes.row(e.b) - m.nodes.row(e.a)).transpose().normalized();
  Eigen::RowVectorXd y = Eigen::RowVectorXd::Zero(U.cols());
  for (Eigen::Index i = 0; i < U.cols(); ++i)
    for (int c = 0; c < 3; ++c) y(i) += axis(c) * (at(m, U, e.b, c, i) - at(m, U, e.a, c, i));
  D.noalias() += 0.5 * y.transpose() * y;
}

}  // namespace

DeformationGram elementDeformationGram(const FeModel& model, const Eigen::Ref<const Eigen::MatrixXd>& U) {
  if (U.rows() != model.numDofs())
    throw std::invalid_argument("elementDeformationGram: " + std::to_string(U.rows()) + " rows for a model of " +
                                std::to_string(model.numDofs()) + " DOFs");
  const Eigen::Index c = U.cols();
  DeformationGram g{Eigen::MatrixXd::Zero(c, c), Eigen::MatrixXd::Zero(c, c)};
  std::vector<double> scale(model.numNodes(), 0.0);  // the longest element at each node [m]
  double longest = 0;
  for (const Element& e : model.elements) {
    const double h = (model.nodes.row(e.b) - model.nodes.row(e.a)).norm();
    scale[e.a] = std::max(scale[e.a], h);
    scale[e.b] = std::max(scale[e.b], h);
    longest = std::max(longest, h);
    if (e.kind == ElementKind::Bar) bar(model, U, e, g.deformation);
    else if (model.dim == 3) beam3d(model, U, e, g.deformation);
    else beam2d(model, U, e, g.deformation);
  }
  if (longest == 0) longest = 1;
  Eigen::RowVectorXd v(c);
  for (int k = 0; k < model.numNodes(); ++k)
    for (int comp = 0; comp < 6; ++comp) {
      const int d = model.dof(k, comp);
      if (d < 0) continue;
      v = (comp < 3 ? 1.0 : scale[k] > 0 ? scale[k] : longest) * U.row(d);
      g.norm.noalias() += v.transpose() * v;
    }
  return g;
}

double elementDeformationRatio(const FeModel& model, const Eigen::Ref<const Eigen::VectorXd>& u) {
  const DeformationGram g = elementDeformationGram(model, u);
  return g.norm(0, 0) > 0 ? std::sqrt(std::max(0.0, g.deformation(0, 0)) / g.norm(0, 0)) : 0.0;
}

}  // namespace flextrack::detail
