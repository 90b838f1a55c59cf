// The contact offset of a rail (docs/theory.md, "Contact offset"): a wheel
// that runs on the rail's running line, at the offset c from the beam axis, touches the
// point u_c = u(xi) + theta(xi) x c of the rotating cross-section, so G gains -[c]x Theta(xi)
// and G_s, G_ss its s-derivatives. Theta is the rotation field of the element that goes with
// its displacement interpolation (contact.hpp): linear torsion about e, and the bending
// rotation e x dv/dx of the Hermite transverse displacement v (Euler-Bernoulli: the section
// stays normal to the axis):
//   Theta(xi) = (dH1/l) [e]x u_a + (N1 P|| + dH2 P_|_) r_a + (dH3/l) [e]x u_b + (N2 P|| + dH4 P_|_) r_b
// (e x (r x e) = P_|_ r, [e]x P|| = 0). At xi = 0 it is r_a, at xi = 1 r_b.

#include "track/contact_offset.hpp"

#include <sstream>
#include <stdexcept>
#include <string>

#include "flextrack/track/contact.hpp"

namespace flextrack {
namespace detail {

Eigen::Matrix3d crossMatrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d X;
  X << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return X;
}

void checkOffset(int rail, const Eigen::Vector3d& c, const Eigen::Vector3d& e, int dim,
                 const Eigen::Matrix<int, Eigen::Dynamic, 6>& dofs) {
  if (c.isZero(0.0)) return;
  std::ostringstream found;
  found.precision(12);
  found << "[" << c.x() << ", " << c.y() << ", " << c.z() << "] m";
  const std::string name = "rails[" + std::to_string(rail) + "].offset: found " + found.str();
  if (!c.allFinite()) throw std::invalid_argument(name + ", expected finite components");
  // The offset is a point of the cross-section: perpendicular to the rail to round-off of the
  // frame it was built in (an along-track part would be a shift of the wheel along the rail).
  if (std::abs(c.dot(e)) > 1e-9 * c.norm())
    throw std::invalid_argument(name + ", expected an offset perpendicular to the rail (its component along the "
                                "rail is " + std::to_string(c.dot(e)) + " m)");
  if (dim == 2 && c.z() != 0)
    throw std::invalid_argument(name + ", expected no out-of-plane (z, lateral) component on a planar (dim 2) model");
  // The offset acts through the rotations of the rail's cross-sections: 2D Rz, 3D Rx, Ry, Rz.
  for (int j = 0; j < dofs.rows(); ++j)
    for (int comp = dim == 2 ? 5 : 3; comp < 6; ++comp)
      if (dofs(j, comp) >= 0) return;
  throw std::invalid_argument(name + ", but no node of rail " + std::to_string(rail) +
                              " has a free rotational DOF, expected a rail whose sections can rotate (the "
                              "offset moves the contact point by theta x offset)");
}

}  // namespace detail

void ContactKinematics::addOffset(int r, double l, double xi, WheelStencil& out) const {
  const Rail& rail = rails_[r];
  const Eigen::Matrix3d& C = offset_cross_[r];  // theta x c = -[c]x theta
  const Eigen::Matrix3d Ppar = direction_ * direction_.transpose();
  const Eigen::Matrix3d Pperp = Eigen::Matrix3d::Identity() - Ppar;
  const Eigen::Matrix3d CE = C * cross_e_, CPpar = C * Ppar, CPperp = C * Pperp;
  const double xi2 = xi * xi;
  // Derivatives of Eqs. (73)-(75) in xi: first, second, third.
  const double N1 = 1 - xi, N2 = xi, dN1 = -1, dN2 = 1;
  const double dH1 = -6 * xi + 6 * xi2, dH2 = 1 - 4 * xi + 3 * xi2;
  const double dH3 = 6 * xi - 6 * xi2, dH4 = -2 * xi + 3 * xi2;
  const double ddH1 = -6 + 12 * xi, ddH2 = -4 + 6 * xi, ddH3 = 6 - 12 * xi, ddH4 = -2 + 6 * xi;
  const double dddH1 = 12, dddH2 = 6, dddH3 = -12, dddH4 = 6;
  // A += -[c]x Theta with Theta's blocks: translations t [e]x, rotations a P|| + b P_|_.
  auto add = [&](Eigen::Matrix<double, 3, 12>& A, double ta, double pa, double qa, double tb, double pb, double qb) {
    A.block<3, 3>(0, 0) += ta * CE;
    A.block<3, 3>(0, 3) += pa * CPpar + qa * CPperp;
    A.block<3, 3>(0, 6) += tb * CE;
    A.block<3, 3>(0, 9) += pb * CPpar + qb * CPperp;
  };
  // d/ds = (1/l) d/dxi.
  add(out.N, dH1 / l, N1, dH2, dH3 / l, N2, dH4);
  if (rail.offset_slope) add(out.N_s, ddH1 / (l * l), dN1 / l, ddH2 / l, ddH3 / (l * l), dN2 / l, ddH4 / l);
  if (rail.offset_curvature)
    add(out.N_ss, dddH1 / (l * l * l), 0, dddH2 / (l * l), dddH3 / (l * l * l), 0, dddH4 / (l * l));
}

}  // namespace flextrack
