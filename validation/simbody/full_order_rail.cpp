// Rail kinematics of the full-order Simbody model (see full_order_rail.hpp).
//
// Notation: sigma = rail coordinate of a wheel = s + d_k, e = unit rail direction.
// Rail kinematics of one wheel on the rail element (alpha, beta) of length l_e, xi = (sigma -
// sigma_alpha) / l_e, written frame-free (equivalent to Eqs. (66)-(75) with C^gamma, and to
// docs/theory.md, "Corrections to the paper", "Eq. (71): the z-row": transverse y uses +theta_z,
// transverse z uses -theta_y):
//   t(xi) = E [(1-xi) t_a + xi t_b] + P [H1 t_a + H3 t_b] + l_e [H2 (r_a x e) + H4 (r_b x e)]
//   E = e e^T (axial, linear, Eq. 73), P = I - E (bending, cubic Hermite, Eqs. 74-75),
//   H1 = 1 - 3xi^2 + 2xi^3, H2 = xi - 2xi^2 + xi^3, H3 = 3xi^2 - 2xi^3, H4 = -xi^2 + xi^3.
// (r x e = theta_z z x x = theta_z y for e = x: +theta_z on y; theta_y y x x = -theta_y z.)

#include "simbody/full_order_rail.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flextrack::validation::detail {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("runFullOrder: " + what); }

// The contact point on a running line at h from the beam axis moves with the section: its
// displacement is t + Theta x h = (S - [h]x S_Theta) u, Theta the section rotation of the
// element, linear in torsion and, in bending, the Euler-Bernoulli rotation e x dw/dsigma of
// the Hermite transverse displacement w of the value above:
//   e x d/dsigma {P [H1 t_a + H3 t_b] + l [H2 (r_a x e) + H4 (r_b x e)]}
//     = (H1'/l) [e]x t_a + H2' P r_a + (H3'/l) [e]x t_b + H4' P r_b   (e x (r x e) = P r),
// plus E [(1 - xi) r_a + xi r_b] for torsion (prime: d/dxi). Its sigma-derivatives go into
// S1 and S2 (third xi-derivatives of H1..H4: 12, 6, -12, 6).
void addOffset(WheelKin& w, const RailGeometry& g, double xi, double l) {
  auto cross = [](const Eigen::Vector3d& v) {
    Eigen::Matrix3d X;
    X << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return X;
  };
  const Eigen::Matrix3d X = cross(g.e), C = cross(g.h);
  const Eigen::Matrix3d E = g.e * g.e.transpose(), P = Eigen::Matrix3d::Identity() - E;
  const double x2 = xi * xi;
  const double H1p = -6 * xi + 6 * x2, H2p = 1 - 4 * xi + 3 * x2, H3p = 6 * xi - 6 * x2, H4p = -2 * xi + 3 * x2;
  const double H1pp = -6 + 12 * xi, H2pp = -4 + 6 * xi, H3pp = 6 - 12 * xi, H4pp = -2 + 6 * xi;
  Mat3x12 T0, T1, T2;
  T0 << H1p / l * X, (1 - xi) * E + H2p * P, H3p / l * X, xi * E + H4p * P;
  T1 << H1pp / (l * l) * X, -E / l + H2pp / l * P, H3pp / (l * l) * X, E / l + H4pp / l * P;
  T2 << 12 / (l * l * l) * X, 6 / (l * l) * P, -12 / (l * l * l) * X, 6 / (l * l) * P;
  w.S -= C * T0;
  w.S1 -= C * T1;
  w.S2 -= C * T2;
}

}  // namespace

// ---- rails --------------------------------------------------------------------------------

RailGeometry buildRail(const FeModel& st, const FullOrderRail& rail, const Eigen::Vector3d& wheel_pos, int k) {
  const std::string who = "rails[" + std::to_string(k) + "]";
  if (rail.elements.empty()) fail(who + " has no elements");
  RailGeometry g;
  g.offset = rail.offset;
  const int ne = static_cast<int>(st.elements.size());
  auto elem = [&](int i) -> const Element& {
    const int id = rail.elements[i];
    if (id < 0 || id >= ne) fail(who + ".elements[" + std::to_string(i) + "] = " + std::to_string(id) + " is not an element of the structure (" + std::to_string(ne) + ")");
    const Element& el = st.elements[id];
    if (el.kind != ElementKind::Beam) fail(who + ".elements[" + std::to_string(i) + "] is a Bar; rails must be Beam elements");
    return el;
  };
  // Orientation of the chain: the first node of element 0 is the one not shared with element 1.
  const Element& e0 = elem(0);
  int start = e0.a;
  if (rail.elements.size() > 1) {
    const Element& e1 = elem(1);
    if (e0.a == e1.a || e0.a == e1.b) start = e0.b;
  }
  g.nodes.push_back(start);
  for (size_t i = 0; i < rail.elements.size(); ++i) {
    const Element& el = elem(static_cast<int>(i));
    const int cur = g.nodes.back();
    int next;
    if (el.a == cur) next = el.b;
    else if (el.b == cur) next = el.a;
    else fail(who + ".elements[" + std::to_string(i) + "] does not continue the chain at node " + std::to_string(cur));
    g.nodes.push_back(next);
  }
  g.origin = st.nodes.row(g.nodes.front()).transpose();
  const Eigen::Vector3d span = st.nodes.row(g.nodes.back()).transpose() - g.origin;
  if (span.norm() <= 0) fail(who + " has zero length");
  g.e = span.normalized();
  g.sigma.push_back(0);
  for (size_t i = 0; i + 1 < g.nodes.size(); ++i) {
    const Eigen::Vector3d d = st.nodes.row(g.nodes[i + 1]).transpose() - st.nodes.row(g.nodes[i]).transpose();
    const double l = d.norm();
    if (!(l > 0)) fail(who + " element " + std::to_string(i) + " has zero length");
    if ((d / l - g.e).norm() > 1e-9)
      fail(who + " is not straight at element " + std::to_string(i) + " (the track must be rectilinear, Sec. IV.A)");
    g.le.push_back(l);
    g.sigma.push_back(g.sigma.back() + l);
  }
  g.length = g.sigma.back();
  g.sigma_w0 = (wheel_pos - g.origin).dot(g.e);
  g.h = rail.contact_offset;
  if (!g.h.allFinite() || std::abs(g.h.dot(g.e)) > 1e-12 * std::max(1.0, g.h.norm()) ||
      (st.dim == 2 && g.h.z() != 0))
    fail(who + ".contact_offset must be finite and perpendicular to the rail" +
         std::string(st.dim == 2 ? " in the model's plane" : ""));
  return g;
}

WheelKin railKinematics(const RailGeometry& g, const Eigen::Matrix<int, Eigen::Dynamic, 6>& dof1, double sigma,
                      double s_dot, double s_ddot) {
  WheelKin w;
  w.sdot = s_dot;
  w.sddot = s_ddot;
  w.e = g.e;
  w.p = (sigma - g.sigma_w0) * g.e;
  w.S.setZero(); w.S1.setZero(); w.S2.setZero();
  w.dofs.fill(-1);
  const bool fwd = w.sdot >= 0;
  const int ne = static_cast<int>(g.le.size());
  int el = -1;
  if (fwd ? (sigma >= 0 && sigma < g.length) : (sigma > 0 && sigma <= g.length)) {
    // sigma_i <= sigma < sigma_{i+1} (forward) or sigma_i < sigma <= sigma_{i+1} (backward)
    auto it = fwd ? std::upper_bound(g.sigma.begin(), g.sigma.end(), sigma)
                  : std::lower_bound(g.sigma.begin(), g.sigma.end(), sigma);
    el = std::clamp(static_cast<int>(it - g.sigma.begin()) - 1, 0, ne - 1);
  }
  if (el < 0) return w;
  w.on = true;
  const double l = g.le[el];
  const double xi = (sigma - g.sigma[el]) / l;
  const int a = g.nodes[el], b = g.nodes[el + 1];
  for (int c = 0; c < 6; ++c) { w.dofs[c] = dof1(a, c); w.dofs[6 + c] = dof1(b, c); }
  const Eigen::Matrix3d E = g.e * g.e.transpose();
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - E;
  Eigen::Matrix3d R;  // R r = r x e = -[e x] r
  R << 0, g.e.z(), -g.e.y(),
      -g.e.z(), 0, g.e.x(),
       g.e.y(), -g.e.x(), 0;
  const double x2 = xi * xi, x3 = x2 * xi;
  const double H1 = 1 - 3 * x2 + 2 * x3, H2 = xi - 2 * x2 + x3, H3 = 3 * x2 - 2 * x3, H4 = -x2 + x3;
  const double H1p = -6 * xi + 6 * x2, H2p = 1 - 4 * xi + 3 * x2, H3p = 6 * xi - 6 * x2, H4p = -2 * xi + 3 * x2;
  const double H1pp = -6 + 12 * xi, H2pp = -4 + 6 * xi, H3pp = 6 - 12 * xi, H4pp = -2 + 6 * xi;
  // value
  w.S.block<3, 3>(0, 0) = (1 - xi) * E + H1 * P;
  w.S.block<3, 3>(0, 3) = l * H2 * R;
  w.S.block<3, 3>(0, 6) = xi * E + H3 * P;
  w.S.block<3, 3>(0, 9) = l * H4 * R;
  // d/dsigma = (1/l) d/dxi
  w.S1.block<3, 3>(0, 0) = (-E + H1p * P) / l;
  w.S1.block<3, 3>(0, 3) = H2p * R;
  w.S1.block<3, 3>(0, 6) = (E + H3p * P) / l;
  w.S1.block<3, 3>(0, 9) = H4p * R;
  // d2/dsigma2 = (1/l^2) d2/dxi2 (axial part linear: 0)
  w.S2.block<3, 3>(0, 0) = H1pp / (l * l) * P;
  w.S2.block<3, 3>(0, 3) = H2pp / l * R;
  w.S2.block<3, 3>(0, 6) = H3pp / (l * l) * P;
  w.S2.block<3, 3>(0, 9) = H4pp / l * R;
  if (g.h.squaredNorm() > 0) addOffset(w, g, xi, l);
  return w;
}

}  // namespace flextrack::validation::detail
