// Tests of the full-order Simbody reference model (validation/simbody/full_order.hpp).
// Every FE model here is assembled in this file (planar Hermite beam, below) so the reference
// does not depend on the library's generators; every expected value is computed independently
// (beam formulas, Eigen's dense generalized eigen solver, the closed-form moving-force series).

#define BOOST_TEST_MODULE simbody_full_order
#include <boost/test/unit_test.hpp>

#include "simbody/full_order.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

using flextrack::FeModel;
using namespace flextrack::validation;

namespace {

constexpr double kPi = std::numbers::pi;

struct BeamData {
  double L = 10.0;      // [m]
  double E = 2.1e11;    // [Pa]
  double I = 8.0e-6;    // [m^4]
  double A = 4.0e-3;    // [m^2]
  double rho = 7850.0;  // [kg/m^3]
  double mpl() const { return rho * A; }
  double EI() const { return E * I; }
  double omega(int n) const { return n * n * kPi * kPi / (L * L) * std::sqrt(EI() / mpl()); }
};

// Planar pinned-pinned Euler-Bernoulli beam along x, `ne` Hermite elements, DOFs (Ux, Uy, Rz)
// per node with Ux, Uy fixed at both ends. Consistent mass, or HRZ lumping (translations m_e/2,
// rotation m_e l^2/78 per element end: the consistent diagonal 156, 4 l^2 scaled so the
// translational diagonal sums to m_e).
FeModel pinnedBeam(const BeamData& b, int ne, bool lumped) {
  FeModel m;
  m.dim = 2;
  m.name = "test beam";
  const int nn = ne + 1;
  const double l = b.L / ne;
  m.nodes = Eigen::MatrixX3d::Zero(nn, 3);
  m.dof = Eigen::Matrix<int, Eigen::Dynamic, 6>::Constant(nn, 6, -1);
  int n = 0;
  for (int i = 0; i < nn; ++i) {
    m.nodes(i, 0) = i * l;
    if (i != 0 && i != ne) { m.dof(i, 0) = n++; m.dof(i, 1) = n++; }
    m.dof(i, 5) = n++;
  }
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n), M = K;
  const double EA = b.E * b.A, EI = b.EI(), me = b.mpl() * l;
  for (int e = 0; e < ne; ++e) {
    m.elements.push_back({e, e + 1, flextrack::ElementKind::Beam});
    // local order: u1 v1 t1 u2 v2 t2
    const int idx[6] = {m.dof(e, 0), m.dof(e, 1), m.dof(e, 5), m.dof(e + 1, 0), m.dof(e + 1, 1), m.dof(e + 1, 5)};
    Eigen::Matrix<double, 6, 6> ke = Eigen::Matrix<double, 6, 6>::Zero(), mk = ke;
    ke(0, 0) = ke(3, 3) = EA / l; ke(0, 3) = ke(3, 0) = -EA / l;
    const int bd[4] = {1, 2, 4, 5};
    const double kb[4][4] = {{12, 6 * l, -12, 6 * l}, {6 * l, 4 * l * l, -6 * l, 2 * l * l},
                             {-12, -6 * l, 12, -6 * l}, {6 * l, 2 * l * l, -6 * l, 4 * l * l}};
    const double mb[4][4] = {{156, 22 * l, 54, -13 * l}, {22 * l, 4 * l * l, 13 * l, -3 * l * l},
                             {54, 13 * l, 156, -22 * l}, {-13 * l, -3 * l * l, -22 * l, 4 * l * l}};
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) ke(bd[r], bd[c]) = EI / (l * l * l) * kb[r][c];
    if (lumped) {
      mk(0, 0) = mk(3, 3) = mk(1, 1) = mk(4, 4) = me / 2;
      mk(2, 2) = mk(5, 5) = me * l * l / 78;
    } else {
      mk(0, 0) = mk(3, 3) = me / 3; mk(0, 3) = mk(3, 0) = me / 6;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) mk(bd[r], bd[c]) = me / 420 * mb[r][c];
    }
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c)
        if (idx[r] >= 0 && idx[c] >= 0) { K(idx[r], idx[c]) += ke(r, c); M(idx[r], idx[c]) += mk(r, c); }
  }
  m.K = K.sparseView();
  m.M = M.sparseView();
  return m;
}

// One planar point mass (Ux, Uy) at `x` on the beam axis.
FeModel pointMass(double mass, double x) {
  FeModel m;
  m.dim = 2;
  m.name = "test point mass";
  m.nodes = Eigen::MatrixX3d::Zero(1, 3);
  m.nodes(0, 0) = x;
  m.dof = Eigen::Matrix<int, Eigen::Dynamic, 6>::Constant(1, 6, -1);
  m.dof(0, 0) = 0;
  m.dof(0, 1) = 1;
  Eigen::MatrixXd M = mass * Eigen::MatrixXd::Identity(2, 2);
  m.M = M.sparseView();
  m.K = Eigen::MatrixXd::Zero(2, 2).sparseView();
  m.K.resize(2, 2);
  return m;
}

// A scene with one wheel (vehicle node 0) on the whole beam, the wheel at rail coordinate
// s(t) + 0, the vehicle's reference position at x0.
FullOrderScene oneWheelScene(const FeModel& beam, double mass, double x0) {
  FullOrderScene sc;
  sc.structure = beam;
  sc.vehicle = pointMass(mass, x0);
  sc.wheel_nodes = {0};
  FullOrderRail r;
  for (int e = 0; e < static_cast<int>(beam.elements.size()); ++e) r.elements.push_back(e);
  r.offset = 0;
  sc.rails = {r};
  return sc;
}

void parkAt(FullOrderScene& sc, double a) {
  sc.s = [a](double) { return a; };
  sc.s_dot = [](double) { return 0.0; };
  sc.s_ddot = [](double) { return 0.0; };
}

// Pinned-pinned beam under a point load P (positive up) at x = a: w(x) for any x.
double pointLoadDeflection(const BeamData& b, double P, double a, double x) {
  const double L = b.L;
  if (x > a) return pointLoadDeflection(b, P, L - a, L - x);  // mirror
  const double bb = L - a;
  return P * bb * x * (L * L - bb * bb - x * x) / (6 * b.EI() * L);
}

}  // namespace

// ---- statics ---------------------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(parked_mass_static_deflection_matches_beam_formula) {
  // A mass m parked on a pinned-pinned beam (10 elements), gravity -g y. Hermite elements give
  // exact nodal displacements for a point load, at a node and (consistent load N^T P, here
  // G^T lambda from the Simbody constraint) inside an element alike.
  const BeamData b;
  const int ne = 10;
  const double g = 9.81, m = 500.0;
  for (bool lumped : {true, false}) {
    for (double a : {3.0, 4.5}) {  // on node 3; mid-element 4
      FeModel beam = pinnedBeam(b, ne, lumped);
      FullOrderScene sc = oneWheelScene(beam, m, 0.0);
      parkAt(sc, a);
      // The vehicle's weight as a load on the wheel; the beam itself unloaded (the formula is
      // for the point load alone).
      sc.vehicle_load = Eigen::Vector2d(0, -m * g);
      const double tol_udot = 1e-9;  // [m/s^2] Newton stop; see the tolerance below
      const FullOrderStatic st = solveStaticFullOrder(sc, 0.0, tol_udot);
      BOOST_TEST_MESSAGE("static " << (lumped ? "lumped" : "consistent") << " a=" << a << ": bodies "
                         << st.num_bodies << ", coordinates " << st.num_coordinates << ", constraints "
                         << st.num_constraints << ", constraint error " << st.constraint_error
                         << ", max |udot| " << st.residual_acceleration << ", iterations " << st.iterations);
      BOOST_TEST(st.num_constraints == 2);
      BOOST_TEST(st.num_bodies == beam.numDofs() + 2);
      BOOST_TEST(st.residual_acceleration <= tol_udot);
      const double wmax = std::abs(pointLoadDeflection(b, -m * g, a, a));
      // Tolerance: TOL_STATIC
      const double tol = 1e-9 * wmax;
      for (int node = 1; node < ne; ++node) {
        const double x = node * b.L / ne;
        BOOST_TEST(std::abs(st.structure_q[beam.dof(node, 1)] - pointLoadDeflection(b, -m * g, a, x)) <= tol,
                   "node " << node << ": " << st.structure_q[beam.dof(node, 1)] << " vs "
                           << pointLoadDeflection(b, -m * g, a, x));
        BOOST_TEST(std::abs(st.structure_q[beam.dof(node, 0)]) <= tol);
      }
      // Force on the structure = the weight, downward (-y): the multiplier is the exact static
      // reaction; TOL_FORCE
      BOOST_TEST(std::abs(st.contact_forces[0].y() + m * g) <= 1e-9 * m * g);
      BOOST_TEST(std::abs(st.contact_forces[0].x()) <= 1e-9 * m * g);
      BOOST_TEST(st.constraint_error <= 1e-9 * wmax);
    }
  }
}

// ---- free vibration ---------------------------------------------------------------------------

namespace {

// Mean period of a sampled signal from its first and last upward zero crossings (linear
// interpolation between samples).
double upcrossingPeriod(const Eigen::VectorXd& t, const Eigen::VectorXd& y) {
  std::vector<double> up;
  for (int i = 0; i + 1 < t.size(); ++i)
    if (y[i] < 0 && y[i + 1] >= 0) up.push_back(t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i]));
  BOOST_REQUIRE(up.size() >= 3);
  return (up.back() - up.front()) / static_cast<double>(up.size() - 1);
}

}  // namespace

BOOST_AUTO_TEST_CASE(free_vibration_periods_match_fe_eigenvalues) {
  // A mass parked on node 3 of a 10-element pinned-pinned beam, no load. Released from the
  // exact eigenvector phi_i of the constrained FE system (beam M, K with the wheel mass added
  // to the node's Ux, Uy: the contact constraint at xi = 0 selects exactly those DOFs), the
  // Simbody model must oscillate in that single mode at omega_i (Eigen's dense
  // GeneralizedSelfAdjointEigenSolver). Lumped (nodal sliders) and consistent (modal sliders).
  const BeamData b;
  const int ne = 10, node = 3;
  const double m = 0.2 * b.mpl() * b.L;
  for (bool lumped : {true, false}) {
    const FeModel beam = pinnedBeam(b, ne, lumped);
    Eigen::MatrixXd M(beam.M), K(beam.K);
    M(beam.dof(node, 0), beam.dof(node, 0)) += m;
    M(beam.dof(node, 1), beam.dof(node, 1)) += m;
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
    BOOST_REQUIRE(es.info() == Eigen::Success);
    // Bending modes: eigenvectors with Uy dominant (the axial ones have Ux only).
    int found = 0;
    for (int i = 0; i < es.eigenvalues().size() && found < 3; ++i) {
      Eigen::VectorXd phi = es.eigenvectors().col(i);
      double uy = 0, ux = 0;
      for (int nd = 1; nd < ne; ++nd) { uy = std::max(uy, std::abs(phi[beam.dof(nd, 1)])); ux = std::max(ux, std::abs(phi[beam.dof(nd, 0)])); }
      if (uy < ux) continue;
      ++found;
      const double omega = std::sqrt(es.eigenvalues()[i]);
      const double T = 2 * kPi / omega;
      // probe: the node with the largest Uy in this mode
      int probe = beam.dof(1, 1);
      for (int nd = 1; nd < ne; ++nd) if (std::abs(phi[beam.dof(nd, 1)]) > std::abs(phi[probe])) probe = beam.dof(nd, 1);
      phi *= 1e-3 / std::abs(phi[probe]);  // 1 mm amplitude
      FullOrderScene sc = oneWheelScene(beam, m, 0.0);
      parkAt(sc, node * b.L / ne);
      // Start at the zero crossing with velocity omega phi (q = phi sin(omega t)).
      sc.structure_q0 = Eigen::VectorXd::Zero(beam.numDofs());
      sc.structure_u0 = omega * phi;
      FullOrderOptions o;
      o.integrator = "rkm";
      o.accuracy = 1e-9;
      const int periods = 5, per = 200;
      for (int k = 1; k <= periods * per + per / 4; ++k) o.output_times.push_back(k * T / per);
      o.probes = {probe};
      const FullOrderResult r = runFullOrder(sc, o);
      BOOST_REQUIRE_MESSAGE(r.ok, r.message);
      const double Ts = upcrossingPeriod(r.times, r.probes.col(0));
      BOOST_TEST_MESSAGE("mode " << found << (lumped ? " lumped" : " consistent") << ": omega FE " << omega
                         << ", Simbody " << 2 * kPi / Ts << ", rel " << (Ts - T) / T << "; bodies " << r.num_bodies
                         << ", coordinates " << r.num_coordinates << ", constraints " << r.num_constraints
                         << ", steps " << r.steps << ", " << r.wall_seconds << " s");
      // Tolerance TOL_PERIOD
      BOOST_TEST(std::abs(Ts - T) <= 1e-6 * T);
      // Single mode: the amplitude stays 1 mm (no energy leaks to other modes or is lost).
      // Sampled every T/200, the largest sample is within cos(pi/200) = 1 - 1.2e-4 of the true
      // peak; the integration error allowance is the same 1e-6 as for the period.
      const double peak = r.probes.col(0).cwiseAbs().maxCoeff();
      BOOST_TEST(peak <= 1e-3 * (1 + 1e-6));
      BOOST_TEST(peak >= 1e-3 * (std::cos(kPi / per) - 1e-6));
    }
    BOOST_TEST(found == 3);
  }
}
