#include "common/core_fixtures.hpp"

#include <vector>

namespace flextrack::testing {

FeModel springVehicle(int dim, const Eigen::MatrixX3d& wheel_positions, const Eigen::Vector3d& body, double k,
                      double wheel_mass, double body_mass) {
  const int nw = static_cast<int>(wheel_positions.rows());
  FeModel v;
  v.dim = dim;
  v.name = "spring vehicle";
  v.nodes.resize(nw + 1, 3);
  v.nodes.topRows(nw) = wheel_positions;
  v.nodes.row(nw) = body.transpose();
  v.dof = Eigen::Matrix<int, Eigen::Dynamic, 6>::Constant(nw + 1, 6, -1);
  int n = 0;
  for (int node = 0; node <= nw; ++node)
    for (int c = 0; c < dim; ++c) v.dof(node, c) = n++;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n), M = Eigen::MatrixXd::Zero(n, n);
  for (int w = 0; w < nw; ++w) {
    const Eigen::Vector3d d = body - wheel_positions.row(w).transpose();
    const Eigen::VectorXd e = (d / d.norm()).head(dim);
    const Eigen::MatrixXd ke = k * e * e.transpose();
    const int a = w * dim, b = nw * dim;
    K.block(a, a, dim, dim) += ke;
    K.block(b, b, dim, dim) += ke;
    K.block(a, b, dim, dim) -= ke;
    K.block(b, a, dim, dim) -= ke;
    M.block(a, a, dim, dim).diagonal().setConstant(wheel_mass);
  }
  M.block(nw * dim, nw * dim, dim, dim).diagonal().setConstant(body_mass);
  v.K = K.sparseView();
  v.M = M.sparseView();
  return v;
}

void denseG(const ContactKinematics& ck, int n1, double s, int side, Eigen::MatrixXd& G, Eigen::MatrixXd& G_s,
            Eigen::MatrixXd& G_ss) {
  const int dim = ck.dim();
  G = Eigen::MatrixXd::Zero(ck.numContactDofs(), n1);
  G_s = G;
  G_ss = G;
  WheelStencil st;
  for (int k = 0; k < ck.numWheels(); ++k) {
    ck.stencil(k, s, side, st);
    for (int c = 0; c < 12; ++c) {
      if (st.dof[c] < 0) continue;
      for (int i = 0; i < dim; ++i) {
        G(k * dim + i, st.dof[c]) += st.N(i, c);
        G_s(k * dim + i, st.dof[c]) += st.N_s(i, c);
        G_ss(k * dim + i, st.dof[c]) += st.N_ss(i, c);
      }
    }
  }
}

}  // namespace flextrack::testing
