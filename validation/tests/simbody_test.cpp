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
  // The unsupported beam's mass matrix (3 DOFs per node, the supports not yet removed) for
  // rigid_load: its rigid-translation load M_full r, of which the supported model keeps the
  // free rows. (M r over the free DOFs alone leaves out the weight that the consistent mass
  // couples into the supported DOFs' neighbours.)
  Eigen::MatrixXd Mfull = Eigen::MatrixXd::Zero(3 * nn, 3 * nn);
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
    const int full[6] = {3 * e, 3 * e + 1, 3 * e + 2, 3 * e + 3, 3 * e + 4, 3 * e + 5};
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) Mfull(full[r], full[c]) += mk(r, c);
  }
  m.K = K.sparseView();
  m.M = M.sparseView();
  m.rigid_load = Eigen::MatrixX3d::Zero(n, 3);
  for (int dir = 0; dir < 2; ++dir) {
    Eigen::VectorXd r = Eigen::VectorXd::Zero(3 * nn);
    for (int i = 0; i < nn; ++i) r(3 * i + dir) = 1;
    const Eigen::VectorXd f = Mfull * r;
    const int comp[3] = {0, 1, 5};
    for (int i = 0; i < nn; ++i)
      for (int c = 0; c < 3; ++c)
        if (m.dof(i, comp[c]) >= 0) m.rigid_load(m.dof(i, comp[c]), dir) = f(3 * i + c);
  }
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
      // Tolerance: nodal values are exact for Hermite elements (point load at a node, or inside an
      // element through the consistent load G^T lambda), so only rounding and the Newton stop
      // remain. The linear solve of a 31 x 31 system with condition ~1e6 leaves ~1e-16 x 1e6 =
      // 1e-10 relative; the stop |udot| < 1e-9 m/s^2 bounds the remaining force residual by
      // m_max udot < 1e-6 N, i.e. < 1e-11 m of deflection (flexibility L^3 / (48 EI) = 1.2e-5
      // m/N): 1e-9 of wmax (~3e-3 m) covers both with margin.
      const double tol = 1e-9 * wmax;
      for (int node = 1; node < ne; ++node) {
        const double x = node * b.L / ne;
        BOOST_TEST(std::abs(st.structure_q[beam.dof(node, 1)] - pointLoadDeflection(b, -m * g, a, x)) <= tol,
                   "node " << node << ": " << st.structure_q[beam.dof(node, 1)] << " vs "
                           << pointLoadDeflection(b, -m * g, a, x));
        BOOST_TEST(std::abs(st.structure_q[beam.dof(node, 0)]) <= tol);
      }
      // Force on the structure = the weight, downward (-y): the multiplier is the exact static
      // reaction, the same rounding argument as above.
      BOOST_TEST(std::abs(st.contact_forces[0].y() + m * g) <= 1e-9 * m * g);
      BOOST_TEST(std::abs(st.contact_forces[0].x()) <= 1e-9 * m * g);
      BOOST_TEST(st.constraint_error <= 1e-9 * wmax);
    }
  }
}

BOOST_AUTO_TEST_CASE(beam_weight_and_parked_mass_static_deflection_matches_beam_formula) {
  // The beam's own weight under gravity (consistent mass): the load is the rigid-translation
  // load of the unsupported beam, i.e. the work-equivalent load of the uniform weight q = rho A g
  // per length, for which Hermite elements again give exact nodal displacements. With a mass m
  // parked at x = a: w(x) = the uniform-load deflection plus the point-load deflection.
  const BeamData b;
  const int ne = 10;
  const double g = 9.81, m = 500.0, a = 4.5;
  const FeModel beam = pinnedBeam(b, ne, false);
  FullOrderScene sc = oneWheelScene(beam, m, 0.0);
  parkAt(sc, a);
  sc.gravity = Eigen::Vector3d(0, -g, 0);
  const double tol_udot = 1e-9;  // [m/s^2], as in the test above
  const FullOrderStatic st = solveStaticFullOrder(sc, 0.0, tol_udot);
  BOOST_TEST(st.residual_acceleration <= tol_udot);
  const double q = b.mpl() * g, L = b.L;
  auto uniform = [&](double x) { return -q * x * (L * L * L - 2 * L * x * x + x * x * x) / (24 * b.EI()); };
  const double wmax = std::abs(uniform(L / 2) + pointLoadDeflection(b, -m * g, a, L / 2));
  // Tolerance: the argument of the test above (exact nodal values, rounding of a 31 x 31 solve
  // with condition ~1e6, the Newton stop), 1e-9 of the peak. The load of M r over the free DOFs
  // alone would be off by the support rows' share: 0.41 % at midspan here (3.4e-4 m).
  for (int node = 1; node < ne; ++node) {
    const double x = node * L / ne, expected = uniform(x) + pointLoadDeflection(b, -m * g, a, x);
    BOOST_TEST(std::abs(st.structure_q[beam.dof(node, 1)] - expected) <= 1e-9 * wmax,
               "node " << node << ": " << st.structure_q[beam.dof(node, 1)] << " vs " << expected);
  }
  // The wheel carries the parked mass's weight alone (the beam's weight goes to the supports).
  BOOST_TEST(std::abs(st.contact_forces[0].y() + m * g) <= 1e-9 * m * g);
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
  // A mass parked on node 2 of a 6-element pinned-pinned beam (6, not 10: the explicit
  // integrator's step is bounded by the top FE frequency, ~ elements^2), no load. Released from the
  // exact eigenvector phi_i of the constrained FE system (beam M, K with the wheel mass added
  // to the node's Ux, Uy: the contact constraint at xi = 0 selects exactly those DOFs), the
  // Simbody model must oscillate in that single mode at omega_i (Eigen's dense
  // GeneralizedSelfAdjointEigenSolver). Lumped (nodal sliders) and consistent (modal sliders).
  const BeamData b;
  const int ne = 6, node = 2;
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
      o.accuracy = 1e-10;
      const int periods = 3, per = 200;
      for (int k = 1; k <= periods * per + per / 4; ++k) o.output_times.push_back(k * T / per);
      o.probes = {probe};
      const FullOrderResult r = runFullOrder(sc, o);
      BOOST_REQUIRE_MESSAGE(r.ok, r.message);
      const double Ts = upcrossingPeriod(r.times, r.probes.col(0));
      BOOST_TEST_MESSAGE("mode " << found << (lumped ? " lumped" : " consistent") << ": omega FE " << omega
                         << ", Simbody " << 2 * kPi / Ts << ", rel " << (Ts - T) / T << "; bodies " << r.num_bodies
                         << ", coordinates " << r.num_coordinates << ", constraints " << r.num_constraints
                         << ", steps " << r.steps << ", " << r.wall_seconds << " s");
      // Tolerance: (1) linear interpolation of a zero crossing of sin(omega t) between samples
      // h apart errs by at most 0.016 omega^2 h^3 (cubic term of the sine; 0.096 = max of
      // |x(1-x)(2x-1)| over the bracket, /6), with h = T/200 that is 8e-8 T per crossing, so
      // 2 x 8e-8 / (periods - 1) = 8e-8 on the mean period; (2) RKM's local error per step is
      // held below accuracy = 1e-10 (relative), phase errors add at most linearly over the
      // <= 5e3 steps of a run (the step is set by the top FE frequency, not by the accuracy):
      // 5e-7. Sum 6e-7 < 1e-6.
      BOOST_TEST(std::abs(Ts - T) <= 1e-6 * T);
      // Single mode: the amplitude stays 1 mm (no energy leaks to other modes or is lost).
      // Sampled every T/200, the largest sample is within cos(pi/200) = 1 - 1.2e-4 of the true
      // peak; the integration error allowance is the same 1e-6 as for the period (amplitude
      // errors accumulate like the phase errors).
      const double peak = r.probes.col(0).cwiseAbs().maxCoeff();
      BOOST_TEST(peak <= 1e-3 * (1 + 1e-6));
      BOOST_TEST(peak >= 1e-3 * (std::cos(kPi / per) - 1e-6));
    }
    BOOST_TEST(found == 3);
  }
}

// ---- moving force ---------------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(moving_force_matches_closed_form_series) {
  // A force P (downward) on a vehicle of negligible mass (mu = 1e-6) crosses a pinned-pinned
  // beam of 10 consistent-mass Hermite elements (modal sliders, ALL 29 modes) at constant
  // speed, alpha = pi v / (omega_1 L) = 0.4, undamped, beam at rest at t = 0. Midspan deflection
  // against the closed-form modal series of the continuous Euler-Bernoulli beam (Fryba):
  //   w(L/2, t) = -sum_n 2 P L^3 / (pi^4 EI n^4) sin(n pi/2)
  //               [sin(n Omega t) - (n Omega / omega_n) sin(omega_n t)] / (1 - (n Omega/omega_n)^2),
  //   Omega = pi v / L, omega_n = n^2 omega_1 (written here, independent of validation/series).
  const BeamData b;
  const int ne = 10;
  const FeModel beam = pinnedBeam(b, ne, false);
  const double P = 1e4, mu = 1e-6, alpha = 0.4;  // (0.5 would leave the continuous beam exactly at rest at t_exit)
  const double v = alpha * b.omega(1) * b.L / kPi, t_exit = b.L / v, Omega = kPi * v / b.L;
  FullOrderScene sc = oneWheelScene(beam, mu * b.mpl() * b.L, 0.0);
  sc.s = [v](double t) { return v * t; };
  sc.s_dot = [v](double) { return v; };
  sc.s_ddot = [](double) { return 0.0; };
  sc.vehicle_load = Eigen::Vector2d(0, -P);
  FullOrderOptions o;
  o.integrator = "rkm";
  o.accuracy = 1e-8;
  const int nout = 40;
  for (int k = 1; k <= nout + 4; ++k) o.output_times.push_back(k * t_exit / nout);  // to 1.1 t_exit
  const int mid = beam.dof(ne / 2, 1);
  o.probes = {mid};
  const FullOrderResult r = runFullOrder(sc, o);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  BOOST_TEST(r.structure_coordinates == "modal");
  BOOST_TEST(r.num_bodies == beam.numDofs() + 2);
  BOOST_TEST(r.num_constraints == 2);
  // The wheel crossed the interior nodes 1..9 and left over the support (node 10).
  BOOST_REQUIRE(r.events.size() == 10u);
  BOOST_TEST(r.events.back().rail_node == ne);
  BOOST_TEST(std::abs(r.events.back().time - t_exit) <= 1e-12 * t_exit);
  // Leaving over the support the wheel's vertical velocity jumps from v theta(L) to 0 (rigid
  // track): the reported jump against the series slope at x = L, t = t_exit:
  //   theta(L) = -sum_n 2 P L^2 / (pi^3 EI n^3) cos(n pi) [...](t_exit).
  double theta = 0;
  for (int n = 1; n <= 2000; ++n) {
    const double ratio = n * Omega / b.omega(n);
    theta -= 2 * P * b.L * b.L / (std::pow(kPi, 3) * b.EI() * std::pow(n, 3)) * std::cos(n * kPi) *
             (std::sin(n * Omega * t_exit) - ratio * std::sin(b.omega(n) * t_exit)) / (1 - ratio * ratio);
  }
  BOOST_TEST_MESSAGE("exit: velocity jump " << r.events.back().velocity_error << " m/s, v theta(L) " << v * std::abs(theta));
  // Tolerance: the FE end rotation carries the same modal phase errors as the deflection, with
  // slope weights (alpha/n)/n^3 (normalised by 2 P L^2 / (pi^3 EI) = 0.038 rad) and all n
  // (cos(n pi) != 0): 2.1e-5 n^2 for n = 1..5 (1.2e-3) and twice the weight for the FE-
  // unresolved n = 6..9 (1.3e-3), 2.5e-3 of 0.038 rad; theta(L) = 0.0185 rad here, so 5.2e-3 of
  // it, plus the slope-series truncation at 2000 terms (1/(2 2000^2) relative, 1.3e-7): 5.5e-3.
  BOOST_TEST(std::abs(r.events.back().velocity_error - v * std::abs(theta)) <= 5.5e-3 * v * std::abs(theta));
  double err = 0, peak = 0, ferr = 0;
  for (int i = 0; i < r.times.size(); ++i) {
    const double t = r.times[i];
    if (t >= t_exit) {  // off the beam: no force on the structure
      BOOST_TEST(r.contact_forces[0](i, 1) == 0.0);
      continue;
    }
    double w = 0;
    for (int n = 1; n <= 100; ++n) {
      const double ratio = n * Omega / b.omega(n);
      w -= 2 * P * std::pow(b.L, 3) / (std::pow(kPi, 4) * b.EI() * std::pow(n, 4)) * std::sin(n * kPi / 2) *
           (std::sin(n * Omega * t) - ratio * std::sin(b.omega(n) * t)) / (1 - ratio * ratio);
    }
    err = std::max(err, std::abs(r.probes(i, 0) - w));
    peak = std::max(peak, std::abs(w));
    ferr = std::max(ferr, std::abs(r.contact_forces[0](i, 1) + P));
  }
  BOOST_TEST_MESSAGE("moving force: max |w - series| = " << err << " m, peak " << peak << " m (rel " << err / peak
                     << "), max |F_y + P| = " << ferr << " N; bodies " << r.num_bodies << ", coordinates "
                     << r.num_coordinates << ", constraints " << r.num_constraints << ", steps " << r.steps
                     << ", segments " << r.segments << ", " << r.wall_seconds << " s");
  // Tolerance on the deflection, relative to its peak (~ 2 P L^3 / (pi^4 EI)): the FE beam
  // differs from the continuous one mainly through phase drift of the free-vibration part of
  // each mode. Mode n carries a free part of relative weight (alpha/n)/n^4, turns through
  // omega_n t_exit = n^2 pi / alpha radians during the crossing, and its Hermite frequency is
  // high by (n k1 h)^4 / 1440 (half the eigenvalue error (kh)^4/720, k1 h = pi/10), so its
  // error is about (alpha/n^5)(n^2 pi/alpha)(n^4 9.7e-3/1440) = 2.1e-5 n. At midspan only odd
  // n count: n = 1, 3, 5 give 1.9e-4; n = 7, 9 (FE phase error > 1 rad, so bounded by twice
  // their weight) 5e-5 + 1e-5. The quasi-static part is exact at the nodes (midspan is one).
  // Further: vehicle inertia mu = 1e-6, series truncation (sum_{n>100} 1/n^4 < 3.4e-7), RKM at
  // accuracy 1e-8 over ~1.1e4 steps (1.1e-4 at most, errors adding linearly). Sum 3.6e-4; the
  // estimate is an upper bound (the modal phase errors do not all add in phase).
  BOOST_TEST(err <= 3.6e-4 * peak);
  // Contact force = P up to the wheel's inertia mu rho L |y''| (|y''| <= omega_max^2 w... here
  // ~ (200 rad/s)^2 x 1e-2 m = 4e2 m/s^2 at most for the resolved modes) = 3e-4 x 4e2 = 0.13 N,
  // plus the integrator's constraint-projection noise; 1e-4 P = 1 N.
  BOOST_TEST(ferr <= 1e-4 * P);
}

// ---- misuse ------------------------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(bad_scenes_throw) {
  const BeamData b;
  const FeModel beam = pinnedBeam(b, 4, false);
  FullOrderOptions o;
  o.output_times = {0.01};
  auto scene = [&] {
    FullOrderScene sc = oneWheelScene(beam, 1.0, 0.0);
    parkAt(sc, 1.0);
    return sc;
  };
  {  // nodal sliders need a diagonal M
    FullOrderScene sc = scene();
    sc.structure_coordinates = FullOrderCoordinates::Nodal;
    BOOST_CHECK_THROW(runFullOrder(sc, o), std::invalid_argument);
  }
  {  // a rail element that does not continue the chain
    FullOrderScene sc = scene();
    sc.rails[0].elements = {0, 2};
    BOOST_CHECK_THROW(runFullOrder(sc, o), std::invalid_argument);
  }
  {  // a Bar cannot be a rail
    FullOrderScene sc = scene();
    sc.structure.elements[1].kind = flextrack::ElementKind::Bar;
    BOOST_CHECK_THROW(runFullOrder(sc, o), std::invalid_argument);
  }
  {  // one rail per wheel
    FullOrderScene sc = scene();
    sc.rails.push_back(sc.rails[0]);
    BOOST_CHECK_THROW(runFullOrder(sc, o), std::invalid_argument);
  }
  {  // unknown integrator
    FullOrderScene sc = scene();
    FullOrderOptions bad = o;
    bad.integrator = "euler-forward-please";
    BOOST_CHECK_THROW(runFullOrder(sc, bad), std::invalid_argument);
  }
  {  // wrong initial-condition length
    FullOrderScene sc = scene();
    sc.structure_q0 = Eigen::VectorXd::Zero(3);
    BOOST_CHECK_THROW(runFullOrder(sc, o), std::invalid_argument);
  }
}
