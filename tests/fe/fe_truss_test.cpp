// Tests of the truss generators of fe_model.hpp (makePlanarTruss, makeBoxTruss) against
// independent computations: geometry, member-by-member stiffness sums, pin-jointed truss
// statics (method of joints and virtual work), rigid-body kinematics and member masses.
#include <boost/test/unit_test.hpp>

#include "common/fixtures.hpp"
#include "flextrack/fe/fe_model.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>

using namespace flextrack;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

BeamSection material(double A, double I) {
  BeamSection s;
  s.E = 70e9;
  s.G = 26e9;
  s.rho = 2700;
  s.A = A;
  s.Iz = s.Iy = I;
  s.J = 2 * I;
  return s;
}

Eigen::VectorXd eigenvalues(const FeModel& m) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(m.K), Eigen::MatrixXd(m.M),
                                                                Eigen::EigenvaluesOnly);
  BOOST_REQUIRE(es.info() == Eigen::Success);
  return es.eigenvalues();
}

// Rigid-body displacement of every DOF: translation t plus rotation w about the origin.
Eigen::VectorXd rigid(const FeModel& m, const Eigen::Vector3d& t, const Eigen::Vector3d& w) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(m.numDofs());
  for (int k = 0; k < m.numNodes(); ++k) {
    const Eigen::Vector3d u = t + w.cross(Eigen::Vector3d(m.nodes.row(k).transpose()));
    for (int c = 0; c < 6; ++c)
      if (m.dof(k, c) >= 0) r(m.dof(k, c)) = c < 3 ? u(c) : w(c - 3);
  }
  return r;
}

// Checks: exactly `nrigid` round-off eigenvalues (|lambda| <= 1000 eps lambda_max, the dense
// solver's absolute accuracy with margin) and a clear gap to the first flexible one; K r = 0
// for every rigid motion to 100 eps |K| |r| (sums of a few cancelling terms per entry).
void checkRigidModes(const FeModel& m, int nrigid) {
  const Eigen::VectorXd l = eigenvalues(m);
  const double floor = 1000 * kEps * l(l.size() - 1);
  for (int i = 0; i < nrigid; ++i) BOOST_TEST(std::abs(l(i)) <= floor, "eigenvalue " << i << " = " << l(i));
  BOOST_TEST(l(nrigid) > 1e3 * floor, "first flexible eigenvalue " << l(nrigid));
  const Eigen::MatrixXd K(m.K);
  const double kmax = K.cwiseAbs().maxCoeff();
  for (int a = 0; a < 6; ++a) {
    if (m.dim == 2 && (a == 2 || a == 3 || a == 4)) continue;  // planar: Ux, Uy, Rz only
    Eigen::Vector3d t = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
    (a < 3 ? t(a) : w(a - 3)) = 1;
    const Eigen::VectorXd r = rigid(m, t, w);
    BOOST_TEST((K * r).cwiseAbs().maxCoeff() <= 100 * kEps * kmax * r.cwiseAbs().maxCoeff(), "rigid motion " << a);
  }
}

// Mass of all members from the geometry: sum of (rho A + added) * length.
double memberMass(const FeModel& m, const BeamSection& chord, const BeamSection& web, int n_chord_elements) {
  double total = 0;
  for (int e = 0; e < static_cast<int>(m.elements.size()); ++e) {
    const double l = (m.nodes.row(m.elements[e].b) - m.nodes.row(m.elements[e].a)).norm();
    total += (e < n_chord_elements ? chord : web).massPerLength() * l;
  }
  return total;
}

// Diagonal of K summed member by member from the textbook member stiffnesses (bar: EA/l
// along the axis; beam: EA/l axial, 12 EI/l^3 transverse, 4 EI/l and GJ/l for rotations),
// projected on the global axes. For 3D beams this uses that the local frame of a member
// along x is the global one (y, z) (fe_model.hpp convention): Iz bends in x-y, Iy in x-z.
Eigen::VectorXd memberDiagonal(const FeModel& m, const BeamSection& chord, const BeamSection& web,
                               int n_chord_elements) {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(m.numDofs());
  for (int e = 0; e < static_cast<int>(m.elements.size()); ++e) {
    const Element& el = m.elements[e];
    const BeamSection& s = e < n_chord_elements ? chord : web;
    const Eigen::Vector3d x = (m.nodes.row(el.b) - m.nodes.row(el.a)).transpose();
    const double l = x.norm();
    const Eigen::Vector3d c = x / l;
    for (int node : {el.a, el.b})
      for (int comp = 0; comp < 6; ++comp) {
        const int i = m.dof(node, comp);
        if (i < 0) continue;
        double k = 0;
        if (comp < 3) {
          k = s.E * s.A / l * c(comp) * c(comp);
          if (el.kind == ElementKind::Beam) {
            const double I = m.dim == 2 ? s.Iz : (comp == 1 ? s.Iz : s.Iy);
            if (m.dim == 3) BOOST_REQUIRE(std::abs(c.x()) == 1.0);  // only longerons are beams
            k += 12 * s.E * I / (l * l * l) * (1 - c(comp) * c(comp));
          }
        } else if (el.kind == ElementKind::Beam) {
          if (m.dim == 2) k = 4 * s.E * s.Iz / l;
          else k = comp == Rx ? s.G * s.J / l : 4 * s.E * (comp == Ry ? s.Iy : s.Iz) / l;
        }
        d(i) += k;
      }
  }
  return d;
}

}  // namespace

BOOST_AUTO_TEST_CASE(planar_truss_layout_is_the_documented_one) {
  const int bays = 5;
  const double a = 2.0, depth = 1.5;
  const FeModel t = makePlanarTruss(bays, a, depth, material(2e-3, 1e-6), material(1e-3, 0), MassKind::Consistent);
  BOOST_TEST(t.dim == 2);
  BOOST_TEST(t.numNodes() == 2 * (bays + 1));
  BOOST_TEST(t.numDofs() == 3 * t.numNodes());
  BOOST_TEST(t.elements.size() == std::size_t(4 * bays + 1));
  for (int i = 0; i <= bays; ++i) {
    BOOST_TEST((t.nodes.row(i) - Eigen::RowVector3d(i * a, 0, 0)).norm() == 0.0);
    BOOST_TEST((t.nodes.row(bays + 1 + i) - Eigen::RowVector3d(i * a, depth, 0)).norm() == 0.0);
  }
  for (int i = 0; i < bays; ++i) {
    // chords: consecutive elements along x, Beam
    BOOST_TEST(t.elements[i].a == i);
    BOOST_TEST(t.elements[i].b == i + 1);
    BOOST_TEST(t.elements[bays + i].a == bays + 1 + i);
    BOOST_TEST(t.elements[bays + i].b == bays + 2 + i);
    BOOST_TEST((t.elements[i].kind == ElementKind::Beam && t.elements[bays + i].kind == ElementKind::Beam));
    const Element& diag = t.elements[3 * bays + 1 + i];
    BOOST_TEST((diag.kind == ElementKind::Bar));
    if (i % 2 == 0) {
      BOOST_TEST(diag.a == i);
      BOOST_TEST(diag.b == bays + 2 + i);
    } else {
      BOOST_TEST(diag.a == bays + 1 + i);
      BOOST_TEST(diag.b == i + 1);
    }
  }
  for (int i = 0; i <= bays; ++i) {
    BOOST_TEST(t.elements[2 * bays + i].a == i);
    BOOST_TEST(t.elements[2 * bays + i].b == bays + 1 + i);
  }
  const FeModel tb = makePlanarTruss(bays, a, depth, material(2e-3, 1e-6), material(1e-3, 1e-7),
                                     MassKind::Consistent, true);
  for (int e = 2 * bays; e < 4 * bays + 1; ++e) BOOST_TEST((tb.elements[e].kind == ElementKind::Beam));
}

BOOST_AUTO_TEST_CASE(planar_truss_stiffness_diagonal_is_the_member_sum) {
  // Sums of <= 8 member terms: 1e-13 relative is ~500 eps.
  const BeamSection chord = material(2e-3, 1e-6), web = material(1e-3, 2e-7);
  for (bool beams : {false, true}) {
    const FeModel t = makePlanarTruss(4, 1.2, 0.9, chord, web, MassKind::Consistent, beams);
    const Eigen::VectorXd expected = memberDiagonal(t, chord, web, 8);
    const Eigen::VectorXd got = Eigen::MatrixXd(t.K).diagonal();
    for (int i = 0; i < t.numDofs(); ++i)
      BOOST_TEST(got(i) == expected(i), boost::test_tools::tolerance(1e-13));
  }
}

BOOST_AUTO_TEST_CASE(planar_truss_is_free_free_with_three_rigid_modes) {
  checkRigidModes(testTruss2d(6), 3);
  checkRigidModes(makePlanarTruss(5, 1, 1, material(2e-3, 1e-6), material(1e-3, 1e-7), MassKind::Lumped, true), 3);
  checkRigidModes(makePlanarTruss(1, 1, 1, material(2e-3, 1e-6), material(1e-3, 0), MassKind::Lumped), 3);
}

BOOST_AUTO_TEST_CASE(planar_truss_mass_is_the_member_mass) {
  // r^T M r for a unit translation; sums of ~100 positive terms: 1e-13 relative.
  BeamSection chord = material(2e-3, 1e-6), web = material(1e-3, 0);
  chord.added_mass_per_length = 4;
  for (MassKind mk : {MassKind::Consistent, MassKind::Lumped}) {
    const FeModel t = makePlanarTruss(6, 1.3, 0.8, chord, web, mk);
    const double expected = memberMass(t, chord, web, 12);
    for (int c = 0; c < 2; ++c) {
      Eigen::Vector3d u = Eigen::Vector3d::Zero();
      u(c) = 1;
      const Eigen::VectorXd r = rigid(t, u, Eigen::Vector3d::Zero());
      BOOST_TEST(r.dot(t.M * r) == expected, boost::test_tools::tolerance(1e-13));
    }
    const Eigen::VectorXd d = Eigen::MatrixXd(t.M).diagonal();
    BOOST_TEST(d.minCoeff() > 0);
    if (mk == MassKind::Lumped)  // bars and x-aligned beams lump to a diagonal
      BOOST_TEST((Eigen::MatrixXd(t.M) - Eigen::MatrixXd(d.asDiagonal())).cwiseAbs().maxCoeff() == 0.0);
  }
}

BOOST_AUTO_TEST_CASE(one_bay_cantilever_truss_matches_pin_jointed_statics) {
  // Nodes: bottom 0 (0,0), 1 (a,0); top 2 (0,d), 3 (a,d); diagonal 0-3. Clamp nodes 0 and 2,
  // load P down at node 1. Method of joints: N13 = -P (vertical, compression... sign below),
  // N01 = 0, N03 = P Ld / d, N23 = -P a / d with the load downward; virtual work with the
  // unit-load forces n = N / P: delta = sum N n L / (EA)
  //   = P / E [d / Aw + (Ld/d)^2 Ld / Aw + (a/d)^2 a / Ac]  (downward), Ld = sqrt(a^2 + d^2).
  // The chords are beams: their bending adds stiffness, to first order proportional to Iz,
  // relative size r ~ 24 E Iz delta_truss / (a^3 P) ~ 1e-5 for Iz = 1e-10. Richardson with Iz
  // and 2 Iz removes the first order: error O(r^2) = 1e-10; round-off kappa(K) eps ~ 1e-9
  // (kappa ~ 1e7 from 4 E Iz / a against E A / a). Tolerance 1e-8.
  const double a = 1.0, d = 1.0, P = 1e4, Ac = 2e-3, Aw = 1e-3, E = 70e9;
  const double Ld = std::hypot(a, d);
  const double delta = P / E * (d / Aw + std::pow(Ld / d, 2) * Ld / Aw + std::pow(a / d, 2) * a / Ac);
  double v[2];
  for (int k = 0; k < 2; ++k) {
    FeModel t = makePlanarTruss(1, a, d, material(Ac, 1e-10 * (k + 1)), material(Aw, 0), MassKind::Consistent);
    applySupports(t, {Support{0, {true, true, false, false, false, true}},
                      Support{2, {true, true, false, false, false, true}}});
    Eigen::VectorXd F = Eigen::VectorXd::Zero(t.numDofs());
    F(t.dof(1, Uy)) = -P;
    const Eigen::VectorXd u = Eigen::MatrixXd(t.K).ldlt().solve(F);
    v[k] = u(t.dof(1, Uy));
  }
  BOOST_TEST(v[0] == -delta, boost::test_tools::tolerance(1e-4));  // the frame is near the truss
  BOOST_TEST(2 * v[0] - v[1] == -delta, boost::test_tools::tolerance(1e-8));
}

BOOST_AUTO_TEST_CASE(box_truss_layout_stiffness_mass_and_rigid_modes) {
  const int bays = 4;
  const double a = 1.5, w = 1.0;
  const BeamSection lon = material(3e-3, 2e-6), web = material(1e-3, 0);
  const FeModel b = makeBoxTruss(bays, a, w, lon, web, MassKind::Consistent);
  BOOST_TEST(b.dim == 3);
  BOOST_TEST(b.numNodes() == 4 * (bays + 1));
  BOOST_TEST(b.numDofs() == 5 * b.numNodes());  // no longeron twist (fe_model.hpp)
  for (int k = 0; k < b.numNodes(); ++k) BOOST_TEST(b.dof(k, Rx) == -1);
  BOOST_TEST(b.elements.size() == std::size_t(13 * bays + 5));
  const double yz[4][2] = {{0, 0}, {w, 0}, {w, w}, {0, w}};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i <= bays; ++i)
      BOOST_TEST((b.nodes.row(j * (bays + 1) + i) - Eigen::RowVector3d(i * a, yz[j][0], yz[j][1])).norm() == 0.0);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < bays; ++i) {
      const Element& e = b.elements[j * bays + i];
      BOOST_TEST(e.a == j * (bays + 1) + i);
      BOOST_TEST(e.b == j * (bays + 1) + i + 1);
      BOOST_TEST((e.kind == ElementKind::Beam));
    }
  for (std::size_t e = 4 * bays; e < b.elements.size(); ++e) BOOST_TEST((b.elements[e].kind == ElementKind::Bar));
  // battens and cross-section diagonals lie in a station (same x), face diagonals span one bay
  for (int e = 4 * bays; e < 9 * bays + 5; ++e)
    BOOST_TEST(b.nodes(b.elements[e].a, 0) == b.nodes(b.elements[e].b, 0));
  for (int e = 9 * bays + 5; e < 13 * bays + 5; ++e)
    BOOST_TEST(std::abs(b.nodes(b.elements[e].b, 0) - b.nodes(b.elements[e].a, 0)) == a);

  const Eigen::VectorXd expected = memberDiagonal(b, lon, web, 4 * bays);
  const Eigen::VectorXd got = Eigen::MatrixXd(b.K).diagonal();
  for (int i = 0; i < b.numDofs(); ++i) BOOST_TEST(got(i) == expected(i), boost::test_tools::tolerance(1e-13));

  checkRigidModes(b, 6);  // also: no mechanism (racking is prevented by the section diagonals)
  for (MassKind mk : {MassKind::Consistent, MassKind::Lumped}) {
    const FeModel m = makeBoxTruss(bays, a, w, lon, web, mk);
    for (int c = 0; c < 3; ++c) {
      Eigen::Vector3d u = Eigen::Vector3d::Zero();
      u(c) = 1;
      const Eigen::VectorXd r = rigid(m, u, Eigen::Vector3d::Zero());
      BOOST_TEST(r.dot(m.M * r) == memberMass(m, lon, web, 4 * bays), boost::test_tools::tolerance(1e-13));
    }
    BOOST_TEST(Eigen::MatrixXd(m.M).diagonal().minCoeff() > 0);
  }
  checkRigidModes(makeBoxTruss(1, a, w, lon, web, MassKind::Lumped), 6);
}

BOOST_AUTO_TEST_CASE(truss_generators_reject_bad_input) {
  const BeamSection s = material(1e-3, 1e-6), bar = material(1e-3, 0);
  BOOST_CHECK_THROW(makePlanarTruss(0, 1, 1, s, bar, MassKind::Consistent), std::invalid_argument);
  BOOST_CHECK_THROW(makePlanarTruss(2, -1, 1, s, bar, MassKind::Consistent), std::invalid_argument);
  BOOST_CHECK_THROW(makePlanarTruss(2, 1, 0, s, bar, MassKind::Consistent), std::invalid_argument);
  BOOST_CHECK_THROW(makePlanarTruss(2, 1, 1, bar, bar, MassKind::Consistent), std::invalid_argument);  // chord Iz
  BOOST_CHECK_THROW(makePlanarTruss(2, 1, 1, s, bar, MassKind::Consistent, true), std::invalid_argument);  // web Iz
  BOOST_CHECK_NO_THROW(makePlanarTruss(2, 1, 1, s, bar, MassKind::Consistent, false));
  BOOST_CHECK_THROW(makeBoxTruss(0, 1, 1, s, bar, MassKind::Consistent), std::invalid_argument);
  BOOST_CHECK_THROW(makeBoxTruss(2, 1, -1, s, bar, MassKind::Consistent), std::invalid_argument);
  BeamSection noJ = s;
  noJ.J = 0;
  BOOST_CHECK_THROW(makeBoxTruss(2, 1, 1, noJ, bar, MassKind::Consistent), std::invalid_argument);
}
