// The element deformation of a displacement field, from the geometry alone
// (lib/src/fe/element_rigidity.hpp): zero to round-off under rigid motions, the closed form
// under a constant curvature and a uniform stretch.

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>

#include "fe/element_rigidity.hpp"
#include "flextrack/fe/fe_model.hpp"
#include "flextrack/fe/rigid_body.hpp"
#include "common/core_fixtures.hpp"

using namespace flextrack;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

BeamSection section() { return testing::fineBeamSection(); }

// The field of a constant curvature kappa in the plane of `normal` (Uy or Uz) along a beam on
// the x axis: transverse displacement kappa x^2 / 2 and its slope as the section rotation
// (theta_z = v' in the x-y plane, theta_y = -w' in the x-z plane, fe_model.hpp).
Eigen::VectorXd bending(const FeModel& m, double kappa, Component normal) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.numDofs());
  for (int k = 0; k < m.numNodes(); ++k) {
    const double x = m.nodes(k, 0);
    if (m.dof(k, normal) >= 0) u(m.dof(k, normal)) = kappa * x * x / 2;
    const Component rot = normal == Uy ? Rz : Ry;
    if (m.dof(k, rot) >= 0) u(m.dof(k, rot)) = (normal == Uy ? 1 : -1) * kappa * x;
  }
  return u;
}

}  // namespace

BOOST_AUTO_TEST_CASE(rigid_motions_deform_no_element) {
  // Translations and rotations about a far point of a free 3D beam, a skewed 2D beam and a box
  // truss (beams and bars): the projections are backward stable, so each element's residual is
  // a few eps of its nodal vector; 1e3 eps leaves room for the coordinates' own rounding
  // (the rotation's displacements are omega x (x - origin), formed in double).
  const FeModel beam3 = makeBeam(3, 12.0, 40, section(), MassKind::Consistent, BeamEnds::FreeFree,
                                 Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, -2, 0.5));
  const FeModel beam2 = makeBeam(2, 8.0, 30, section(), MassKind::Consistent, BeamEnds::FreeFree,
                                 Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(3, 4, 0));
  BeamSection web = section();
  const FeModel truss = makeBoxTruss(5, 2.0, 1.5, section(), web, MassKind::Consistent);
  const Eigen::Vector3d origin(-20, 7, 4);
  for (const FeModel* m : {&beam3, &beam2, &truss}) {
    const bool planar = m->dim == 2;
    const Eigen::Vector3d t(0.3, -0.2, planar ? 0 : 0.7);
    const Eigen::Vector3d a = planar ? Eigen::Vector3d(0, 0, 0.01) : Eigen::Vector3d(0.01, -0.02, 0.015);
    const Eigen::VectorXd u = rigidBodyField(*m, t, a, origin);
    const double r = detail::elementDeformationRatio(*m, u);
    BOOST_TEST_MESSAGE(m->name << ": rigid motion, deformation ratio " << r);
    BOOST_TEST(r <= 1e3 * kEps);
  }
}

BOOST_AUTO_TEST_CASE(a_constant_curvature_deforms_each_element_by_kappa_h2_over_sqrt2) {
  // On an element of length h along x, the field kappa x^2 / 2 with slope kappa x is, less the
  // rigid motion of node a, (0, 0; kappa h^2 / 2, kappa h^2) in (v_a, h theta_a; v_b, h theta_b).
  // Its part orthogonal to the translation (1, 0, 1, 0) and the rotation (0, 1, 1, 1) (h
  // divided out) is kappa h^2 (0, -1/2, 0, 1/2): |d_e|^2 = kappa^2 h^4 / 2 for every element. The
  // norm: sum over the nodes of v^2 + (h theta)^2 (h the longest element at each node). Both
  // sums are of positive terms, so the computed ratio agrees with this one to a few eps per
  // element: 1e-12 relative.
  const double L = 10, kappa = 1e-3;
  for (int dim : {2, 3}) {
    const int n = 50;
    const FeModel m = makeBeam(dim, L, n, section(), MassKind::Consistent, BeamEnds::FreeFree);
    const double h = L / n;
    for (Component normal : {Uy, Uz}) {
      if (dim == 2 && normal == Uz) continue;
      double norm2 = 0;
      for (int k = 0; k <= n; ++k) {
        const double x = k * h;
        norm2 += std::pow(kappa * x * x / 2, 2) + std::pow(h * kappa * x, 2);
      }
      const double expected = std::sqrt(n * kappa * kappa * std::pow(h, 4) / 2 / norm2);
      const double r = detail::elementDeformationRatio(m, bending(m, kappa, normal));
      BOOST_TEST(r == expected, boost::test_tools::tolerance(1e-12));
    }
  }
}

BOOST_AUTO_TEST_CASE(a_bar_deforms_by_its_elongation_only) {
  // One bay of a box truss (2 m, 2 m square): moving the corner node 0 by delta along y
  // changes the length of each bar at it by the component of that move along its axis
  // (|d|^2 = elongation^2 / 2 each) and bends the longeron at it; the norm is delta^2 (one
  // translation).
  BeamSection web = section();
  const FeModel truss = makeBoxTruss(1, 2.0, 2.0, section(), web, MassKind::Consistent);
  // Node 0 is longeron 0 at station 0 (y, z = 0, 0); its bars: the batten to longeron 1 (along
  // y), the batten from longeron 3 (along z), the cross diagonal to longeron 2 (along (0,1,1)),
  // the face diagonal of bay 0 to (1, 1) (along (2, 2, 0)); and the longeron (a beam) along x.
  Eigen::VectorXd u = Eigen::VectorXd::Zero(truss.numDofs());
  const double delta = 1e-3;
  u(truss.dof(0, Uy)) = delta;
  // Elongations: batten 0-1: -delta (node 0 moves toward node 1); batten 3-0: 0; diagonal
  // 0-2: -delta / sqrt 2; face diagonal (2, 2, 0) / |.|: -delta / sqrt 2. The longeron (beam,
  // length 2) sees node 0 move sideways by delta: less the rigid motions, the transverse
  // displacement (delta, 0; 0, 0) in (v_a, h theta_a; v_b, h theta_b) has the residual of
  // the 2x2 problem of the curvature test: its projection on t = (1, 0, 1, 0), r = (0, 1, 1,
  // 1) with the Gram [2 1; 1 3] is a = 3/5, b = -1/5, residual (2/5, 1/5, -2/5, 1/5) delta,
  // squared norm 10/25 delta^2.
  const double expected2 = 0.5 * delta * delta * (1 + 0.5 + 0.5) + 0.4 * delta * delta;
  const double r = detail::elementDeformationRatio(truss, u);
  BOOST_TEST(r * r == expected2 / (delta * delta), boost::test_tools::tolerance(1e-12));
}
