#include "common/core_fixtures.hpp"

#include <stdexcept>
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

void denseG(const ContactKinematics& ck, int n1, double s, Side side, Eigen::MatrixXd& G, Eigen::MatrixXd& G_s,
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

void denseGOffsetReference(const FeModel& structure, const FeModel& vehicle, const std::vector<Rail>& rails,
                           const std::vector<Wheel>& wheels, double s, Side side, Eigen::MatrixXd& G,
                           Eigen::MatrixXd& G_s, Eigen::MatrixXd& G_ss, double h) {
  std::vector<Rail> axis_rails = rails;
  for (Rail& r : axis_rails) r.offset.setZero();
  FeModel axis_vehicle = vehicle;
  for (const Wheel& w : wheels) axis_vehicle.nodes.row(w.node) -= rails[w.rail].offset.transpose();
  const ContactKinematics ck(structure, axis_vehicle, axis_rails, wheels);
  const int dim = ck.dim(), n1 = structure.numDofs();
  const Eigen::Vector3d e = ck.direction();
  Eigen::Matrix3d E;  // [e]x
  E << 0, -e.z(), e.y(), e.z(), 0, -e.x(), -e.y(), e.x(), 0;
  // G with the offset at s + k side h: the rows of each wheel.
  Eigen::MatrixXd f[5];
  std::vector<int> element(wheels.size());
  for (int k = 0; k < 5; ++k) {
    f[k] = Eigen::MatrixXd::Zero(ck.numContactDofs(), n1);
    WheelStencil st;
    for (int w = 0; w < ck.numWheels(); ++w) {
      ck.stencil(w, s + k * sign(side) * h, side, st);
      if (k == 0) element[w] = st.zone == TrackZone::Structure ? st.element : -1 - static_cast<int>(st.zone);
      const int here = st.zone == TrackZone::Structure ? st.element : -1 - static_cast<int>(st.zone);
      if (here != element[w]) throw std::invalid_argument("denseGOffsetReference: the samples leave the element");
      if (st.zone != TrackZone::Structure) continue;
      Eigen::Matrix3d C;  // -[c]x: theta x c = -c x theta
      const Eigen::Vector3d& c = rails[wheels[w].rail].offset;
      C << 0, c.z(), -c.y(), -c.z(), 0, c.x(), c.y(), -c.x(), 0;
      Eigen::Matrix<double, 3, 12> Theta = E * st.N_s;  // bending: e x (slope of the axis)
      Theta.block<3, 3>(0, 3) += (1 - st.xi) * e * e.transpose();  // twist, linear
      Theta.block<3, 3>(0, 9) += st.xi * e * e.transpose();
      const Eigen::Matrix<double, 3, 12> N = st.N + C * Theta;
      for (int col = 0; col < 12; ++col) {
        if (st.dof[col] < 0) continue;
        for (int i = 0; i < dim; ++i) f[k](w * dim + i, st.dof[col]) += N(i, col);
      }
    }
  }
  const double d = sign(side) * h;
  G = f[0];
  G_s = (-25 * f[0] + 48 * f[1] - 36 * f[2] + 16 * f[3] - 3 * f[4]) / (12 * d);
  G_ss = (35 * f[0] - 104 * f[1] + 114 * f[2] - 56 * f[3] + 11 * f[4]) / (12 * d * d);
}

}  // namespace flextrack::testing
