// Tests of the fixed-step integrators (generalized-alpha, Newmark) and of makeIntegrator.
// The adaptive GSL integrators are tested in integrator_gsl_test.cpp.
#include <boost/test/unit_test.hpp>

#include <gsl/gsl_poly.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "common/linear_systems.hpp"
#include "flextrack/integrators/integrator.hpp"

using flextrack::IntegratorKind;
using flextrack::IntegratorOptions;
using flextrack::makeIntegrator;
using flextrack::testing::CallbackSystem;
using flextrack::testing::ConstantSystem;
using flextrack::testing::DampedSdof;
using flextrack::testing::referenceSolution;

namespace {


Eigen::VectorXd vec1(double x) { return Eigen::VectorXd::Constant(1, x); }

IntegratorOptions alphaOptions(double rho_inf, double dt) {
  IntegratorOptions o;
  o.kind = IntegratorKind::GeneralizedAlpha;
  o.rho_inf = rho_inf;
  o.dt = dt;
  return o;
}

IntegratorOptions newmarkOptions(double beta, double gamma, double dt) {
  IntegratorOptions o;
  o.kind = IntegratorKind::Newmark;
  o.beta = beta;
  o.gamma = gamma;
  o.dt = dt;
  return o;
}

/// Error at T = 2 s of the damped SDOF against its closed form: max(|d err|, |v err| / wn).
double sdofError(IntegratorOptions o) {
  const DampedSdof ex;
  ConstantSystem sys = ex.system();
  auto integrator = makeIntegrator(o);
  integrator->initialize(sys, 0, vec1(ex.d0), vec1(ex.v0));
  const double T = 2;
  const auto status = integrator->advanceTo(T);
  BOOST_REQUIRE_MESSAGE(status.ok, status.message);
  return std::max(std::abs(integrator->d()[0] - ex.d(T)),
                  std::abs(integrator->v()[0] - ex.v(T)) / ex.wn);
}

/// M = 1 (or M(t) = 1 + 0.3 sin 2t), C = 0.2, K(t) = k0 (1 + 0.5 sin t), F = sin 3t.
CallbackSystem timeVaryingSdof(bool mass_varies) {
  const double k0 = 4 * std::numbers::pi * std::numbers::pi;
  return CallbackSystem(1, [k0, mass_varies](double t, Eigen::Ref<Eigen::MatrixXd> M,
                                             Eigen::Ref<Eigen::MatrixXd> C,
                                             Eigen::Ref<Eigen::MatrixXd> K,
                                             Eigen::Ref<Eigen::VectorXd> F) {
    M(0, 0) = mass_varies ? 1 + 0.3 * std::sin(2 * t) : 1.0;
    C(0, 0) = 0.2;
    K(0, 0) = k0 * (1 + 0.5 * std::sin(t));
    F(0) = std::sin(3 * t);
  });
}

/// Error at T = 2 s of a time-varying SDOF against GSL rk8pd at 1e-13.
double timeVaryingError(IntegratorOptions o, bool mass_varies) {
  CallbackSystem sys = timeVaryingSdof(mass_varies);
  const double T = 2;
  const auto [d_ref, v_ref] = referenceSolution(sys, 0, vec1(1), vec1(0), T, 1e-13);
  auto integrator = makeIntegrator(o);
  integrator->initialize(sys, 0, vec1(1), vec1(0));
  const auto status = integrator->advanceTo(T);
  BOOST_REQUIRE_MESSAGE(status.ok, status.message);
  return std::max(std::abs(integrator->d()[0] - d_ref[0]),
                  std::abs(integrator->v()[0] - v_ref[0]) / (2 * std::numbers::pi));
}

/// Observed orders log2(e(h) / e(h/2)) for h = 1/50, 1/100, 1/200 s.
std::vector<double> observedOrders(const std::function<double(double)>& error_at) {
  std::vector<double> e;
  for (double dt : {1.0 / 50, 1.0 / 100, 1.0 / 200}) e.push_back(error_at(dt));
  return {std::log2(e[0] / e[1]), std::log2(e[1] / e[2])};
}

// Tolerance of the order checks, [1.8, 2.2]: the global error of a second-order method is
// C h^2 (1 + O((wn h)^2)); with wn h <= 2 pi / 50 = 0.126 the relative correction is below
// 0.016 per halving, so the observed order lies within 2 +- 0.03; the errors (>= 1e-6) are far
// above the round-off floor (~1e-14). [1.8, 2.2] then separates order 2 from orders 1 and 3.
void checkSecondOrder(const std::vector<double>& p, const std::string& what) {
  for (double order : p) {
    BOOST_TEST_INFO(what << ": observed order " << order);
    BOOST_TEST((order >= 1.8 && order <= 2.2));
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(generalized_alpha_is_second_order_on_damped_sdof) {
  for (double rho : {0.0, 0.5, 0.9, 1.0}) {
    checkSecondOrder(observedOrders([rho](double dt) { return sdofError(alphaOptions(rho, dt)); }),
                     "generalized-alpha rho_inf=" + std::to_string(rho));
  }
}

BOOST_AUTO_TEST_CASE(newmark_average_acceleration_is_second_order_and_gamma_above_half_first) {
  checkSecondOrder(
      observedOrders([](double dt) { return sdofError(newmarkOptions(0.25, 0.5, dt)); }),
      "Newmark average acceleration");
  // gamma = 0.6 adds numerical damping at first order (Hughes, The Finite Element Method,
  // Sec. 9.1.3): the observed order must be near 1 (the same 0.2 margin as above), which shows
  // the order check can fail.
  for (double p : observedOrders([](double dt) {
         return sdofError(newmarkOptions(0.3025, 0.6, dt));
       })) {
    BOOST_TEST_INFO("Newmark gamma=0.6 observed order " << p);
    BOOST_TEST((p >= 0.8 && p <= 1.2));
  }
}

BOOST_AUTO_TEST_CASE(generalized_alpha_is_second_order_on_time_varying_stiffness) {
  // K(t) and F(t) vary, M = 1: all time-varying terms are interpolated at t_{n+1-alpha_f}.
  for (double rho : {0.0, 0.5, 0.9, 1.0}) {
    checkSecondOrder(observedOrders([rho](double dt) {
                       return timeVaryingError(alphaOptions(rho, dt), false);
                     }),
                     "time-varying K, rho_inf=" + std::to_string(rho));
  }
  checkSecondOrder(observedOrders([](double dt) {
                     return timeVaryingError(newmarkOptions(0.25, 0.5, dt), false);
                   }),
                   "time-varying K, Newmark");
}

BOOST_AUTO_TEST_CASE(time_varying_mass_is_second_order_when_alpha_m_equals_alpha_f) {
  // With alpha_m = alpha_f (rho_inf = 1, Newmark) (M a) and the forces are interpolated at the
  // same time, so a time-varying M keeps the order.
  checkSecondOrder(observedOrders([](double dt) {
                     return timeVaryingError(alphaOptions(1.0, dt), true);
                   }),
                   "time-varying M, rho_inf=1");
  checkSecondOrder(observedOrders([](double dt) {
                     return timeVaryingError(newmarkOptions(0.25, 0.5, dt), true);
                   }),
                   "time-varying M, Newmark");
}

BOOST_AUTO_TEST_CASE(time_varying_mass_needs_the_acceleration_form_when_alpha_m_differs) {
  // The force-interpolated form interpolates (M a) at t_{n+1-alpha_m} and the forces at
  // t_{n+1-alpha_f}: with M(t) varying this is a first-order inconsistency (see
  // generalized_alpha.hpp). The acceleration form (Arnold & Bruls 2007) keeps order 2.
  for (double rho : {0.0, 0.5, 0.9}) {
    checkSecondOrder(observedOrders([rho](double dt) {
                       IntegratorOptions o = alphaOptions(rho, dt);
                       o.alpha_acceleration_form = true;
                       return timeVaryingError(o, true);
                     }),
                     "time-varying M, acceleration form, rho_inf=" + std::to_string(rho));
  }
  // The limitation documented for the force form is real: at h = 1/1600 and 1/3200 s the
  // first-order term dominates for rho_inf = 0.5 (orders measured 0.90 and 0.95). An order
  // in [0.7, 1.3] cannot be confused with 2.
  IntegratorOptions force1 = alphaOptions(0.5, 1.0 / 1600), force2 = alphaOptions(0.5, 1.0 / 3200);
  force1.alpha_acceleration_form = force2.alpha_acceleration_form = false;  // not the default
  const double e1 = timeVaryingError(force1, true);
  const double e2 = timeVaryingError(force2, true);
  const double p = std::log2(e1 / e2);
  BOOST_TEST_INFO("force form, time-varying M, rho_inf=0.5: observed order " << p);
  BOOST_TEST((p >= 0.7 && p <= 1.3));
}

namespace {

/// An undamped LTI 3-DOF system with non-diagonal, symmetric positive definite M and K.
ConstantSystem threeDof() {
  Eigen::MatrixXd M(3, 3), K(3, 3);
  M << 2.0, 0.5, 0.0,  //
      0.5, 1.5, 0.3,   //
      0.0, 0.3, 1.0;
  K << 300, -100, 0,  //
      -100, 250, -80,  //
      0, -80, 120;
  return ConstantSystem(M, Eigen::MatrixXd::Zero(3, 3), K, Eigen::VectorXd::Zero(3));
}

double energy(const ConstantSystem& s, const Eigen::VectorXd& d, const Eigen::VectorXd& v) {
  return 0.5 * v.dot(s.M_ * v) + 0.5 * d.dot(s.K_ * d);
}

}  // namespace

BOOST_AUTO_TEST_CASE(trapezoidal_rule_conserves_energy_of_undamped_lti_system) {
  // rho_inf = 1: alpha_m = alpha_f = 1/2, beta = 1/4, gamma = 1/2. With X_n = M a_n + K d_n,
  // the scheme gives X_{n+1} = -X_n, so X_n = 0 from the consistent start, and then
  //   d_{n+1} - d_n = h (v_n + v_{n+1})/2,  M (v_{n+1} - v_n) = -h K (d_n + d_{n+1})/2,
  // hence E_{n+1} - E_n = (v_{n+1}+v_n)' M (v_{n+1}-v_n)/2 + (d_{n+1}+d_n)' K (d_{n+1}-d_n)/2
  // = -h/4 (v_{n+1}+v_n)' K (d_n+d_{n+1}) + h/4 (d_{n+1}+d_n)' K (v_n+v_{n+1}) = 0 exactly.
  // Only round-off remains: each step perturbs the state by a few ulps relative (c u with
  // c ~ 10 for the 3x3 LU and the updates, u = 1.1e-16, kappa(S) ~ 10), a random walk in E
  // of size ~ 2 c kappa u sqrt(N) = 2*10*10*1.1e-16*316 ~ 7e-12 for N = 1e5 steps.
  // 1e-10 leaves a margin of ~15 and is 4 orders below the loss of the rho_inf = 0.9 scheme
  // on the same run (measured 1.3e-6; checked below to exceed 1e-8), so the check can fail.
  ConstantSystem sys = threeDof();
  const Eigen::Vector3d d0(0.01, -0.02, 0.015), v0(0.3, 0.1, -0.2);
  const double E0 = energy(sys, d0, v0);
  const long N = 100000;
  const double dt = 1e-3;  // h * omega_max ~ 0.02: accurate, so the comparison is meaningful
  double loss_dissipative = 0;
  for (double rho : {1.0, 0.9}) {
    auto integrator = makeIntegrator(alphaOptions(rho, dt));
    integrator->initialize(sys, 0, d0, v0);
    double worst = 0;
    for (int k = 1; k <= 100; ++k) {
      const auto status = integrator->advanceTo(k * (N * dt / 100));
      BOOST_REQUIRE(status.ok);
      const double E = energy(sys, integrator->d(), integrator->v());
      worst = std::max(worst, std::abs(E - E0) / E0);
    }
    BOOST_TEST(integrator->stats().steps == N);
    if (rho == 1.0) {
      BOOST_TEST_INFO("trapezoidal |E-E0|/E0 = " << worst);
      BOOST_TEST_MESSAGE("trapezoidal max |E-E0|/E0 over 1e5 steps = " << worst);
      BOOST_TEST(worst < 1e-10);
    } else {
      loss_dissipative = (E0 - energy(sys, integrator->d(), integrator->v())) / E0;
    }
  }
  // rho_inf = 0.9 has an algorithmic damping ratio of order (h omega)^3 at small h omega
  // (Chung & Hulbert, Fig. 2): at h omega ~ 0.01..0.02 over 1e5 steps the loss measured is
  // 1.3e-6; 1e-8 is a factor 100 below it and 100 above the conservation bound.
  BOOST_TEST_INFO("rho_inf=0.9 energy loss " << loss_dissipative);
  BOOST_TEST(loss_dissipative > 1e-8);
  BOOST_TEST_MESSAGE("rho_inf=0.9 energy loss " << loss_dissipative);
}

namespace {

/// Spectral radius of the one-step map of a scheme on the undamped mode a + Omega^2 d = 0
/// with h = 1 (so h omega = Omega), measured from the integrator's output alone: by
/// Cayley-Hamilton every component of the state sequence satisfies
/// x_{n+p} = sum_j c_j x_{n+j} with the characteristic polynomial of the p x p amplification
/// matrix; c is fitted by least squares to d_n and v_n / Omega of two trajectories, and the
/// spectral radius is the largest root modulus. p = 3 for generalized-alpha (d, v, a); p = 2
/// for rho_inf = 1, where the third mode (M a + K d) is not excited from a consistent start.
double measuredSpectralRadius(IntegratorOptions o, double Omega, int p, int steps) {
  Eigen::MatrixXd M(1, 1), K(1, 1);
  M << 1;
  K << Omega * Omega;
  ConstantSystem sys(M, Eigen::MatrixXd::Zero(1, 1), K, Eigen::VectorXd::Zero(1));
  o.dt = 1;
  std::vector<std::vector<double>> sequences;
  for (const auto& [d0, v0] : {std::pair{1.0, 0.0}, std::pair{0.0, Omega}}) {
    auto integrator = makeIntegrator(o);
    integrator->initialize(sys, 0, vec1(d0), vec1(v0));
    std::vector<double> xd{d0}, xv{v0 / Omega};
    for (int n = 1; n <= steps; ++n) {
      BOOST_REQUIRE(integrator->advanceTo(n).ok);
      xd.push_back(integrator->d()[0]);
      xv.push_back(integrator->v()[0] / Omega);
    }
    sequences.push_back(xd);
    sequences.push_back(xv);
  }
  const int rows_per = steps + 1 - p;
  Eigen::MatrixXd A(rows_per * static_cast<int>(sequences.size()), p);
  Eigen::VectorXd b(A.rows());
  int row = 0;
  for (const auto& x : sequences) {
    for (int n = 0; n < rows_per; ++n, ++row) {
      for (int j = 0; j < p; ++j) A(row, j) = x[n + j];
      b(row) = x[n + p];
    }
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  std::vector<double> poly(p + 1), z(2 * p);
  for (int j = 0; j < p; ++j) poly[j] = -c[j];
  poly[p] = 1;
  gsl_poly_complex_workspace* w = gsl_poly_complex_workspace_alloc(p + 1);
  gsl_poly_complex_solve(poly.data(), p + 1, w, z.data());
  gsl_poly_complex_workspace_free(w);
  double radius = 0;
  for (int j = 0; j < p; ++j) radius = std::max(radius, std::hypot(z[2 * j], z[2 * j + 1]));
  return radius;
}

}  // namespace

BOOST_AUTO_TEST_CASE(spectral_radius_at_high_frequency_approaches_rho_inf) {
  // As Omega -> infinity the amplification matrix tends to A_inf with the triple eigenvalue
  // -rho_inf (Chung & Hulbert choose alpha_m, alpha_f so that the principal pair merges there,
  // and the spurious root alpha_f/(alpha_f-1) is -rho_inf too), a single Jordan block. Since
  // A(Omega) = A_inf + O(Omega^-2), the eigenvalues move by O((Omega^-2)^(1/3)) = O(Omega^-2/3):
  // 1e-2 at Omega = 1e3 (measured 0.0101, 0.0078, 0.0066 for rho_inf = 0, 0.5, 0.9) and a
  // factor 100^(2/3) = 21.5 less at Omega = 1e5. Checks: |r - rho_inf| <= 2 Omega^-2/3 at
  // 1e3, and the deviation shrinks by more than 10 from 1e3 to 1e5 (the predicted 21.5 with a
  // factor 2 of margin), which a wrong alpha_m, alpha_f (a different limit) would fail.
  // The fit's own error is far below these deviations: the measured ratios 1e3 -> 1e5 are
  // 21.7, 21.6, 21.3, the predicted 21.5 to 1%.
  for (double rho : {0.0, 0.5, 0.9}) {
    const double r3 = measuredSpectralRadius(alphaOptions(rho, 1), 1e3, 3, 8);
    const double r5 = measuredSpectralRadius(alphaOptions(rho, 1), 1e5, 3, 8);
    BOOST_TEST_INFO("rho_inf=" << rho << ": radius " << r3 << " at 1e3, " << r5 << " at 1e5");
    BOOST_TEST(std::abs(r3 - rho) <= 2 * std::pow(1e3, -2.0 / 3));
    BOOST_TEST(std::abs(r5 - rho) < std::abs(r3 - rho) / 10);
  }
  // rho_inf = 1: the trapezoidal rule's amplification is a Cayley transform with |lambda| = 1
  // at every Omega. Its roots exp(+-i theta), theta = pi - 4/Omega, are split by s = 8/Omega;
  // the two fitted columns are then nearly collinear (condition ~ 1/s), so the coefficients
  // carry ~u/s and the roots ~u/s^2 = u Omega^2/64: 2e-12 at Omega = 1e3 (measured 7e-8 at
  // 1e5, consistent with this growth, so 1e5 is not used). Bound 1e-10 at Omega <= 1e3.
  for (double Omega : {1e1, 1e3}) {
    const double r = measuredSpectralRadius(alphaOptions(1, 1), Omega, 2, 8);
    BOOST_TEST_INFO("rho_inf=1 Omega=" << Omega << " radius=" << r);
    BOOST_TEST(std::abs(r - 1) < 1e-10);
  }
}

BOOST_AUTO_TEST_CASE(force_and_acceleration_forms_coincide_for_constant_mass) {
  // For constant M the acceleration form is the force-interpolated scheme multiplied by M^-1
  // (generalized_alpha.hpp), so d, v agree in exact arithmetic. In floating point each step
  // differs by a few ulps (c u, c ~ 10, kappa(S) ~ 10) and the scheme does not amplify
  // (spectral radius <= 1), so after N = 2000 steps the difference is at most
  // N c kappa u ~ 2000 * 100 * 1.1e-16 = 2.2e-11 relative to max|d|; bound 1e-10.
  ConstantSystem sys = threeDof();
  sys.C_ = 0.01 * sys.K_ + 0.1 * sys.M_;  // Rayleigh damping
  sys.F_ = Eigen::Vector3d(1.0, -0.5, 0.25);
  const Eigen::Vector3d d0(0.01, -0.02, 0.015), v0(0.3, 0.1, -0.2);
  for (double rho : {0.0, 0.5, 0.9}) {
    IntegratorOptions force = alphaOptions(rho, 1e-3), accel = force;
    accel.alpha_acceleration_form = true;
    auto a = makeIntegrator(force), b = makeIntegrator(accel);
    a->initialize(sys, 0, d0, v0);
    b->initialize(sys, 0, d0, v0);
    BOOST_REQUIRE(a->advanceTo(2.0).ok);
    BOOST_REQUIRE(b->advanceTo(2.0).ok);
    const double scale = a->d().cwiseAbs().maxCoeff();
    BOOST_TEST_INFO("rho_inf=" << rho);
    BOOST_TEST((a->d() - b->d()).cwiseAbs().maxCoeff() <= 1e-10 * scale);
    BOOST_TEST((a->v() - b->v()).cwiseAbs().maxCoeff() <= 1e-10 * a->v().cwiseAbs().maxCoeff());
  }
}

BOOST_AUTO_TEST_CASE(one_evaluation_per_step) {
  // The n-level (M a)_n and R_n are kept, so a step evaluates the system once, at t_{n+1}:
  // evaluations = 1 (initialize) + steps. The force form factorizes S once per step, plus the
  // LDLT of M at initialize and at the end of each advanceTo (for a()); the acceleration form
  // has a() from its own solve and needs only the LDLT at initialize.
  ConstantSystem sys = threeDof();
  for (bool acceleration_form : {false, true}) {
    IntegratorOptions o = alphaOptions(0.8, 1e-2);
    o.alpha_acceleration_form = acceleration_form;
    auto integrator = makeIntegrator(o);
    integrator->initialize(sys, 0, Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d::Zero());
    const int calls = 7;
    for (int k = 1; k <= calls; ++k) BOOST_REQUIRE(integrator->advanceTo(0.13 * k).ok);
    const auto& s = integrator->stats();
    BOOST_TEST(s.steps == 7 * 13);
    BOOST_TEST(s.evaluations == 1 + s.steps);
    BOOST_TEST(s.factorizations == 1 + s.steps + (acceleration_form ? 0 : calls));
    BOOST_TEST(s.rejected == 0);
  }
}

// The method's description prints its parameters with the fewest digits that
// give the number back (0.9, not 0.90000000000000002), and still exactly.
BOOST_AUTO_TEST_CASE(the_description_prints_numbers_in_shortest_exact_form) {
  const std::string d = makeIntegrator(alphaOptions(0.9, 1e-3))->describe();
  BOOST_TEST_MESSAGE("describe(): " << d);
  BOOST_TEST(d.find("rho_inf=0.9 ") != std::string::npos, d);
  BOOST_TEST(d.find("dt=0.001") != std::string::npos, d);
  BOOST_TEST(d.find("0000000") == std::string::npos, d);
  // alpha_m = (2 rho - 1) / (rho + 1) = 0.8 / 1.9: no short form; the printed one reads back.
  const std::size_t at = d.find("alpha_m=");
  BOOST_REQUIRE(at != std::string::npos);
  BOOST_TEST(std::stod(d.substr(at + 8)) == (2 * 0.9 - 1) / (0.9 + 1));
}
