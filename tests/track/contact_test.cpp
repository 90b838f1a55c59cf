// Tests of lib/include/flextrack/track/contact.hpp: the interpolation G(s) of Eqs. (63)-(78).
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <random>

#include "common/core_fixtures.hpp"
#include "common/fixtures.hpp"
#include "flextrack/track/contact.hpp"

using namespace flextrack;

namespace {

// A single rail along a straight beam's elements 0..n-1 and one wheel at rail coordinate x.
struct BeamRail {
  FeModel beam;
  FeModel vehicle;
  std::vector<Rail> rails;
  std::vector<Wheel> wheels;
  BeamRail(FeModel b, double x) : beam(std::move(b)) {
    Rail r;
    for (int e = 0; e < static_cast<int>(beam.elements.size()); ++e) r.elements.push_back(e);
    r.approach_length = 2.0;
    r.exit_length = 2.0;
    rails = {r};
    const Eigen::Vector3d start = beam.nodes.row(0).transpose();
    const Eigen::Vector3d end = beam.nodes.row(beam.numNodes() - 1).transpose();
    vehicle = makePointMass(beam.dim, 1.0, start + x * (end - start).normalized());
    wheels = {Wheel{0, 0}};
  }
  ContactKinematics kinematics() const { return ContactKinematics(beam, vehicle, rails, wheels); }
};

// Nodal displacement vector of a rigid motion u = t + w x X, r = w (small rotation).
Eigen::VectorXd rigidMotion(const FeModel& m, const Eigen::Vector3d& t, const Eigen::Vector3d& w) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.numDofs());
  for (int node = 0; node < m.numNodes(); ++node) {
    const Eigen::Vector3d X = m.nodes.row(node).transpose();
    const Eigen::Vector3d u = t + w.cross(X);
    for (int c = 0; c < 3; ++c) {
      if (m.dof(node, c) >= 0) q(m.dof(node, c)) = u(c);
      if (m.dof(node, 3 + c) >= 0) q(m.dof(node, 3 + c)) = w(c);
    }
  }
  return q;
}

// Simply supported beam under a point load P at a: exact deflection at x (Euler-Bernoulli).
double pointLoadDeflection(double P, double a, double L, double EI, double x) {
  const double b = L - a;
  if (x <= a) return P * b * x * (L * L - b * b - x * x) / (6 * L * EI);
  const double xr = L - x;
  return P * a * xr * (L * L - a * a - xr * xr) / (6 * L * EI);
}

// Displacement of the rail point at x of a straight beam along the global x axis (node
// coordinates ascending in x), from the nodal displacements q, by the element shape
// functions written out here (independent of contact.cpp): axial linear, transverse cubic
// Hermite with v' = theta_z and w' = -theta_y (Euler-Bernoulli). `printed_sign`: the plus
// sign of the printed Eq. (71) for w (wrong: docs/theory.md, "Corrections to the paper",
// "Eq. (71): the z-row"), for a control.
Eigen::Vector3d hermiteRailPoint(const FeModel& beam, double x, const Eigen::VectorXd& q, bool printed_sign) {
  auto value = [&](int node, int c) { return beam.dof(node, c) >= 0 ? q(beam.dof(node, c)) : 0.0; };
  for (const Element& e : beam.elements) {
    const double xa = beam.nodes(e.a, 0), xb = beam.nodes(e.b, 0), l = xb - xa;
    if (x < xa || x >= xb) continue;  // the element ahead at a node (side +1)
    const double xi = (x - xa) / l;
    const double H1 = 1 - 3 * xi * xi + 2 * xi * xi * xi, H2 = xi - 2 * xi * xi + xi * xi * xi;
    const double H3 = 3 * xi * xi - 2 * xi * xi * xi, H4 = xi * xi * xi - xi * xi;
    const double zs = printed_sign ? 1 : -1;  // w' = -theta_y
    Eigen::Vector3d u;
    u.x() = (1 - xi) * value(e.a, Ux) + xi * value(e.b, Ux);
    u.y() = H1 * value(e.a, Uy) + l * H2 * value(e.a, Rz) + H3 * value(e.b, Uy) + l * H4 * value(e.b, Rz);
    u.z() = H1 * value(e.a, Uz) + zs * l * H2 * value(e.a, Ry) + H3 * value(e.b, Uz) + zs * l * H4 * value(e.b, Ry);
    return u;
  }
  BOOST_FAIL("x = " << x << " is not on the beam");
  return Eigen::Vector3d::Zero();
}

}  // namespace

BOOST_AUTO_TEST_CASE(rigid_body_motion_is_reproduced_exactly_2d_and_3d) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int dim : {2, 3}) {
    const Eigen::Vector3d dir = dim == 2 ? Eigen::Vector3d(3, 4, 0).normalized() : Eigen::Vector3d(1, 2, -2).normalized();
    FeModel beam = makeBeam(dim, 7.0, 5, testBeamSection(), MassKind::Consistent, BeamEnds::FreeFree,
                            Eigen::Vector3d(0.5, -1, dim == 3 ? 2 : 0), dir);
    for (double x : {0.0, 0.3, 1.4, 2.8, 4.99, 7.0}) {
      BeamRail br(beam, x);
      const ContactKinematics ck = br.kinematics();
      Eigen::MatrixXd G, Gs, Gss;
      // At the far end the element behind is the one on the structure (side -1); ahead of
      // it lies the exit track.
      testing::denseG(ck, beam.numDofs(), 0.0, x == 7.0 ? Side::kBehind : Side::kAhead, G, Gs, Gss);
      Eigen::Vector3d t(u(rng), u(rng), u(rng)), w(u(rng), u(rng), u(rng));
      if (dim == 2) {
        t.z() = 0;
        w.x() = w.y() = 0;
      }
      const Eigen::VectorXd q = rigidMotion(beam, t, w);
      const Eigen::Vector3d X = br.vehicle.nodes.row(0).transpose();
      const Eigen::Vector3d expect = t + w.cross(X);
      // Exact reproduction: N1 + N2 = 1, H1 + H3 = 1, H2 + H3 + H4 = xi; the only error is
      // round-off of O(10) flops on values of O(10): 1e-13 absolute.
      BOOST_TEST((G * q - expect.head(dim)).norm() < 1e-13);
      // Along the element the rigid field has slope w x e and no curvature.
      BOOST_TEST((Gs * q - w.cross(dir).head(dim)).norm() < 1e-12);
      BOOST_TEST((Gss * q).norm() < 1e-11);
    }
  }
}

BOOST_AUTO_TEST_CASE(G_is_continuous_and_bending_slope_is_continuous_at_element_boundaries) {
  std::mt19937 rng(3);
  std::normal_distribution<double> nd;
  for (int dim : {2, 3}) {
    FeModel beam = makeBeam(dim, 6.0, 4, testBeamSection(), MassKind::Consistent, BeamEnds::FreeFree);
    Eigen::VectorXd q(beam.numDofs());
    for (int i = 0; i < q.size(); ++i) q(i) = nd(rng);
    for (double x : {1.5, 3.0, 4.5}) {  // the interior stations
      BeamRail br(beam, x);
      const ContactKinematics ck = br.kinematics();
      Eigen::MatrixXd Gm, Gsm, Gssm, Gp, Gsp, Gssp;
      testing::denseG(ck, beam.numDofs(), 0.0, Side::kBehind, Gm, Gsm, Gssm);
      testing::denseG(ck, beam.numDofs(), 0.0, Side::kAhead, Gp, Gsp, Gssp);
      // Both sides give the nodal displacement exactly (xi = 1 of one element, 0 of the next).
      BOOST_TEST((Gm * q - Gp * q).norm() < 1e-13 * q.norm());
      // Bending rows of G_s (transverse slope = r x e) are continuous; the axial row of a
      // linear interpolation jumps (docs/theory.md, "Corrections to the paper", "G(s) at element
      // boundaries"), so only the transverse rows are compared.
      const Eigen::VectorXd sm = Gsm * q, sp = Gsp * q;
      BOOST_TEST((sm.tail(dim - 1) - sp.tail(dim - 1)).norm() < 1e-12 * q.norm());
      BOOST_TEST(std::abs(sm(0) - sp(0)) > 1e-6);  // a random field has an axial strain jump
    }
  }
}

BOOST_AUTO_TEST_CASE(G_transpose_is_the_consistent_load_of_a_point_force_eq8) {
  // Eq. (8): E_1b = G^T. Applying F_c through G^T must load the FE beam exactly as a point
  // force: Hermite elements with consistent loads give exact nodal deflections for
  // Euler-Bernoulli beams, so the nodal values must equal the closed form to round-off.
  const double L = 10, P = -1000;
  const BeamSection sec = testBeamSection();
  const double EI = sec.E * sec.Iz;
  for (int dim : {2, 3}) {
    FeModel beam = makeBeam(dim, L, 10, sec, MassKind::Consistent, BeamEnds::PinnedPinned);
    for (double a : {3.7, 5.0, 8.25}) {
      BeamRail br(beam, a);
      const ContactKinematics ck = br.kinematics();
      Eigen::MatrixXd G, Gs, Gss;
      testing::denseG(ck, beam.numDofs(), 0.0, Side::kAhead, G, Gs, Gss);
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(beam.K);
      BOOST_REQUIRE(ldlt.info() == Eigen::Success);
      for (int dir = 1; dir < dim; ++dir) {  // y, and in 3D also z (the minus-sign row)
        Eigen::VectorXd Fc = Eigen::VectorXd::Zero(dim);
        Fc(dir) = P;
        const Eigen::VectorXd q = ldlt.solve(G.transpose() * Fc);
        const double scale = std::abs(pointLoadDeflection(P, a, L, EI, a));
        for (int node = 0; node < beam.numNodes(); ++node) {
          const int d = beam.dof(node, dir);
          const double got = d >= 0 ? q(d) : 0.0;
          const double x = beam.nodes(node, 0);
          // Relative 1e-9: cond(K) of a 10-element beam ~ 1e6, times eps ~ 1e-10.
          BOOST_TEST(std::abs(got - pointLoadDeflection(P, a, L, EI, x)) < 1e-9 * scale);
        }
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(virtual_work_Tbar_transpose_Ebar_vanishes_eq18) {
  // Eq. (18): Tbar^T Ebar = 0, with Tbar of Eq. (17) built from the library's G and Ebar =
  // [E_1; E_2] (Eq. 13) built from the definitions, not from G: E_2 = [0; -I] (Eq. 11) and
  // E_1 = [0; E_1b] (Eq. 5), where E_1b F_c is the generalized force of the contact force F_c
  // on body 1 by virtual work (Eq. 6): F_c . delta u_c for every virtual nodal displacement
  // delta q_1 = e_m, u_c the displacement of the rail at the wheel, evaluated here by the
  // shape functions of the element under the wheel (hermiteRailPoint). Tbar^T Ebar =
  // [E_1 - G^T; 0]: it vanishes only if G is the interpolation that virtual work gives, i.e.
  // Eq. (8) E_1b = G^T. 2D and 3D (the minus sign of the z row: docs/theory.md, "Corrections to
  // the paper", "Eq. (71): the z-row").
  for (int dim : {2, 3}) {
    FeModel beam = makeBeam(dim, 6.0, 3, testBeamSection(), MassKind::Consistent, BeamEnds::PinnedPinned);
    Eigen::MatrixX3d wheels(2, 3);
    wheels << 1.3, 0, 0, 4.1, 0, 0;
    FeModel veh = testing::springVehicle(dim, wheels, Eigen::Vector3d(2.5, 1.0, dim == 3 ? 0.7 : 0), 1e5, 10, 50);
    Rail r;
    r.elements = {0, 1, 2};
    const ContactKinematics ck(beam, veh, {r}, {Wheel{0, 0}, Wheel{1, 0}});
    for (double s : {0.0, 0.4, 1.1}) {  // the wheels at x = 1.3 + s, 4.1 + s: inside elements
      Eigen::MatrixXd G, Gs, Gss;
      testing::denseG(ck, beam.numDofs(), s, Side::kAhead, G, Gs, Gss);
      const int n1 = beam.numDofs(), n2 = veh.numDofs(), nc = ck.numContactDofs(), n2i = n2 - nc;
      // Order qbar = [q1; q2i; q2b] (wheels are vehicle nodes 0, 1: their DOFs are 0..nc-1).
      Eigen::MatrixXd Tbar = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2i);
      Tbar.topLeftCorner(n1, n1).setIdentity();
      Tbar.block(n1, n1, n2i, n2i).setIdentity();
      Tbar.bottomLeftCorner(nc, n1) = G;
      // E_1 by virtual work, column by column of delta q_1 (u_c is linear in q_1, so unit
      // virtual displacements give the exact derivative), for both the correct slope sign of
      // the z row and the sign of the printed Eq. (71) (a control: the check must see it).
      for (bool printed_sign : {false, true}) {
        Eigen::MatrixXd E1 = Eigen::MatrixXd::Zero(n1, nc);
        for (int m = 0; m < n1; ++m) {
          const Eigen::VectorXd dq = Eigen::VectorXd::Unit(n1, m);
          for (int k = 0; k < 2; ++k)
            E1.block(m, k * dim, 1, dim) =
                hermiteRailPoint(beam, wheels(k, 0) + s, dq, printed_sign).head(dim).transpose();
        }
        Eigen::MatrixXd Ebar = Eigen::MatrixXd::Zero(n1 + n2, nc);
        Ebar.topRows(n1) = E1;                                      // E_1, Eq. (5)-(6)
        Ebar.bottomRows(nc) = -Eigen::MatrixXd::Identity(nc, nc);  // E_2, Eq. (11)
        const double residual = (Tbar.transpose() * Ebar).cwiseAbs().maxCoeff();
        if (!printed_sign) {
          // Entries are differences of two shape-function values of O(1) computed in
          // different orders: round-off of a few eps, 1e-14.
          BOOST_TEST(residual < 1e-14);
        } else if (dim == 3) {
          // The z row with the slope sign flipped differs by 2 l |H2|, 2 l |H4| >= 0.1 here.
          BOOST_TEST(residual > 0.1);
        }
      }
      BOOST_TEST(G.cwiseAbs().maxCoeff() > 0.1);  // and the test is not vacuous
    }
  }
}

BOOST_AUTO_TEST_CASE(zones_switch_points_and_track_limits) {
  FeModel beam = testBeam2d(4);  // stations 0, 2.5, 5, 7.5, 10
  BeamRail br(beam, 0.0);
  const ContactKinematics ck = br.kinematics();
  BOOST_TEST(static_cast<int>(ck.zone(0, -1.0)) == static_cast<int>(TrackZone::Approach));
  BOOST_TEST(static_cast<int>(ck.zone(0, 3.0)) == static_cast<int>(TrackZone::Structure));
  BOOST_TEST(static_cast<int>(ck.zone(0, 11.0)) == static_cast<int>(TrackZone::Exit));
  BOOST_TEST(static_cast<int>(ck.zone(0, 12.5)) == static_cast<int>(TrackZone::Beyond));
  const std::vector<double> sw = ck.switchPoints(-1.0, 6.0);
  BOOST_TEST(sw.size() == 3u);
  BOOST_TEST(sw[0] == 0.0);
  BOOST_TEST(sw[2] == 5.0);
  WheelStencil st;
  BOOST_CHECK_THROW(ck.stencil(0, 12.5, Side::kAhead, st), std::out_of_range);
  try {
    ck.stencil(0, 12.5, Side::kAhead, st);
  } catch (const std::out_of_range& e) {
    BOOST_TEST(std::string(e.what()).find("wheel 0") != std::string::npos);
  }
  // On the approach G = 0.
  ck.stencil(0, -0.5, Side::kAhead, st);
  BOOST_TEST(st.N.cwiseAbs().maxCoeff() == 0.0);
}

BOOST_AUTO_TEST_CASE(bad_rails_are_refused_with_the_reason) {
  FeModel truss = testTruss2d(3);
  FeModel v = makePointMass(2, 1.0, Eigen::Vector3d::Zero());
  // A web bar in a rail: no rotations, no usable G_s (paper, after Eq. 37).
  int bar = -1;
  for (int e = 0; e < static_cast<int>(truss.elements.size()); ++e)
    if (truss.elements[e].kind == ElementKind::Bar) bar = e;
  BOOST_REQUIRE(bar >= 0);
  Rail r;
  r.elements = {bar};
  try {
    ContactKinematics ck(truss, v, {r}, {Wheel{0, 0}});
    BOOST_FAIL("a bar rail was accepted");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()).find("axial-only bar") != std::string::npos);
  }
  // Elements not connected.
  FeModel beam = testBeam2d(4);
  Rail gap;
  gap.elements = {0, 2};
  BOOST_CHECK_THROW(ContactKinematics(beam, v, {gap}, {Wheel{0, 0}}), std::invalid_argument);
  // Wheel off the rail line.
  FeModel off = makePointMass(2, 1.0, Eigen::Vector3d(1, 0.2, 0));
  Rail ok;
  ok.elements = {0, 1, 2, 3};
  BOOST_CHECK_THROW(ContactKinematics(beam, off, {ok}, {Wheel{0, 0}}), std::invalid_argument);
}
