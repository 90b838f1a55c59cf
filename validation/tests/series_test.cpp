// Tests of validation/series (the analytic and semi-analytic beam series of the harness).
// Every reference here is computed independently of the code under test: closed forms written
// out in this file, GSL integrations of the modal ODEs coded here, GSL quadrature, GSL roots of
// transcendental equations, and textbook constants. Each tolerance is derived in a comment.
#define BOOST_TEST_MODULE series
#include <boost/test/unit_test.hpp>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>

#include <Eigen/Dense>

#include <cfloat>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "series/series.hpp"
#include "flextrack/algorithm/evaluate.hpp"

namespace fs = flextrack::validation::series;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double eps = DBL_EPSILON;

/// A steel-like bridge beam with units that are not all 1 (catches a lost L, EI or rho).
fs::PinnedBeam bridge(double zeta = 0.01) {
  fs::PinnedBeam b;
  b.length = 12.0;
  b.EI = 3.5e7;
  b.rho = 800.0;
  b.zeta = zeta;
  return b;
}

// ---- independent reference: one modal oscillator integrated with GSL ---------------------
// Scaled by omega: s = omega t, u = omega^2 q:  u'' + 2 zeta u' + u = sin(r s) (forced), r = Omega/omega.
struct Oscillator {
  double zeta;
  double r;
  bool forced;
};

int oscillatorRhs(double s, const double y[], double f[], void* p) {
  const Oscillator& o = *static_cast<Oscillator*>(p);
  f[0] = y[1];
  f[1] = (o.forced ? std::sin(o.r * s) : 0.0) - 2.0 * o.zeta * y[1] - y[0];
  return GSL_SUCCESS;
}

/// q(t) of q'' + 2 zeta w q' + w^2 q = sin(W t) on [0, t_exit], free after, from rest, by rk8pd
/// at eps_abs = eps_rel = 1e-13 on the O(1) scaled state, restarted at t_exit.
std::vector<double> integrateOscillator(double w, double zeta, double W, double t_exit, const std::vector<double>& times) {
  Oscillator o{zeta, W / w, true};
  gsl_odeiv2_system sys{&oscillatorRhs, nullptr, 2, &o};
  gsl_odeiv2_driver* d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3, 1e-13, 1e-13);
  double y[2] = {0.0, 0.0};
  double s = 0.0;
  std::vector<double> out;
  for (double t : times) {  // times ascending
    if (o.forced && t > t_exit) {
      BOOST_REQUIRE_EQUAL(gsl_odeiv2_driver_apply(d, &s, w * t_exit, y), GSL_SUCCESS);
      o.forced = false;
      gsl_odeiv2_driver_reset(d);
    }
    BOOST_REQUIRE_EQUAL(gsl_odeiv2_driver_apply(d, &s, w * t, y), GSL_SUCCESS);
    out.push_back(y[0] / (w * w));
  }
  gsl_odeiv2_driver_free(d);
  return out;
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = a + (b - a) * i / (n - 1);
  return v;
}

Eigen::VectorXd toEigen(const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), v.size()); }

/// Brent on [lo, hi] for f(x) = 0, to 4 eps relative.
double brent(double (*f)(double, void*), void* p, double lo, double hi) {
  gsl_function F{f, p};
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &F, lo, hi);
  int status = GSL_CONTINUE;
  for (int i = 0; i < 200 && status == GSL_CONTINUE; ++i) {
    gsl_root_fsolver_iterate(s);
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0.0, 4 * eps);
  }
  const double r = gsl_root_fsolver_root(s);
  gsl_root_fsolver_free(s);
  BOOST_REQUIRE_EQUAL(status, GSL_SUCCESS);
  return r;
}

}  // namespace

// ============================================================================================
// (a) static deflection and the moving force
// ============================================================================================

BOOST_AUTO_TEST_CASE(static_closed_form_known_values) {
  const fs::PinnedBeam b = bridge();
  const double P = -5.0e4, L = b.length;
  // Central load: PL^3/(48 EI) at midspan (any strength-of-materials table). Both are a few
  // flops from exact data: relative rounding ~ 10 eps.
  BOOST_CHECK_CLOSE_FRACTION(fs::staticDeflection(b, P, L / 2, L / 2), P * L * L * L / (48 * b.EI), 10 * eps);
  // Maxwell reciprocity w(x; a) = w(a; x), and zero at the supports.
  BOOST_CHECK_CLOSE_FRACTION(fs::staticDeflection(b, P, 0.3 * L, 0.8 * L), fs::staticDeflection(b, P, 0.8 * L, 0.3 * L), 10 * eps);
  BOOST_CHECK_EQUAL(fs::staticDeflection(b, P, 0.3 * L, 0.0), 0.0);
  BOOST_CHECK_EQUAL(fs::staticDeflection(b, P, 0.3 * L, L), 0.0);
  BOOST_CHECK_THROW(fs::staticDeflection(b, P, 1.1 * L, 0.5 * L), std::invalid_argument);
  BOOST_CHECK_THROW(fs::staticDeflection(b, P, 0.5 * L, -0.1), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(static_series_converges_to_closed_form) {
  const fs::PinnedBeam b = bridge();
  const double P = -5.0e4, L = b.length;
  const double scale = std::abs(P) * L * L * L / b.EI;
  for (int N : {10, 40, 160}) {
    // Tail: sum_{n>N} 2|P|L^3/(EI pi^4 n^4) <= 2|P|L^3/(EI pi^4) * 1/(3 N^3) (integral bound);
    // rounding of N terms of size <= 2|P|L^3/(EI pi^4): N * 4 eps of that.
    const double bound = 2 * scale / std::pow(pi, 4) * (1.0 / (3.0 * N * N * N) + 4 * N * eps);
    for (double a : {0.1, 0.37, 0.5, 0.81})
      for (double x : {0.05, 0.3, 0.5, 0.77}) {
        const double exact = fs::staticDeflection(b, P, a * L, x * L);
        BOOST_CHECK_SMALL(fs::staticDeflectionSeries(b, P, a * L, x * L, N) - exact, bound);
      }
  }
}

BOOST_AUTO_TEST_CASE(moving_force_matches_ode_integration) {
  // Closed-form q_n against a GSL rk8pd integration of the same modal ODE, coded independently
  // here, for N = 6 terms, damped and undamped, during the crossing and after the exit.
  for (double zeta : {0.0, 0.02}) {
    const fs::PinnedBeam b = bridge(zeta);
    const double L = b.length, P = -1.0e4;
    const double v = b.speedForAlpha(0.37);
    const double t_exit = L / v;
    const std::vector<double> times = linspace(0.0, 2.0 * t_exit, 41);
    const int N = 6;
    Eigen::MatrixXd reference = Eigen::MatrixXd::Zero(times.size(), 2);
    const Eigen::Vector2d x(0.5 * L, 0.27 * L);
    double q_max = 0.0;
    for (int n = 1; n <= N; ++n) {
      const double w = b.omega(n), W = n * pi * v / L;
      const std::vector<double> q = integrateOscillator(w, zeta, W, t_exit, times);
      for (std::size_t i = 0; i < times.size(); ++i) {
        const double qc = fs::movingForceModalResponse(w, zeta, W, t_exit, times[i]).q;
        // The scaled ODE state is O(1): rk8pd at 1e-13 per step over <= ~2000 steps keeps the
        // global error below 2000 * 1e-13 = 2e-10 of the scale 1/w^2 of q.
        BOOST_CHECK_SMALL(qc - q[i], 2e-10 / (w * w));
        for (int j = 0; j < 2; ++j) reference(i, j) += 2 * P / (b.rho * L) * std::sin(n * pi * x[j] / L) * q[i];
        q_max = std::max(q_max, std::abs(q[i]) * w * w);
      }
    }
    BOOST_TEST_MESSAGE("zeta " << zeta << ": max |omega^2 q| " << q_max);
    const Eigen::MatrixXd w = fs::movingForceDeflection(b, P, v, x, toEigen(times), N);
    // Sum of N = 6 modal errors each <= 2e-10 * 2|P|/(rho L w_n^2) <= 2e-10 * 2|P|/(rho L w_1^2).
    const double tol = N * 2e-10 * 2 * std::abs(P) / (b.rho * L * b.omega(1) * b.omega(1));
    BOOST_CHECK_SMALL((w - reference).lpNorm<Eigen::Infinity>(), tol);
  }
}

BOOST_AUTO_TEST_CASE(resonance_limit_and_continuity) {
  const fs::PinnedBeam b = bridge(0.0);
  const double w = b.omega(1);
  const double t_exit = pi / w;  // alpha = 1: Omega_1 = omega_1, crossing = half a period
  // (1) The exact-resonance branch against the ODE integration (same bound as above).
  const std::vector<double> times = linspace(0.0, 3.0 * t_exit, 13);
  const std::vector<double> q = integrateOscillator(w, 0.0, w, t_exit, times);
  for (std::size_t i = 0; i < times.size(); ++i)
    BOOST_CHECK_SMALL(fs::movingForceModalResponse(w, 0.0, w, t_exit, times[i]).q - q[i], 2e-10 / (w * w));
  // (2) Continuity across alpha = 1: |dq/dOmega| <= int_0^t tau |sin w(t - tau)| / w dtau <= t^2/(2w)
  // (Duhamel), so |q(w(1+d)) - q(w)| <= t^2 d w / (2 w) = d t^2 / 2; plus rounding ~ 10 eps t/w.
  for (double d : {1e-9, -1e-9, 1e-6, -1e-6})
    for (double t : {0.3 * t_exit, t_exit, 2.5 * t_exit}) {
      const double t_in = std::min(t, t_exit);
      const double bound = std::abs(d) * t_in * t_in / 2 + 10 * eps * (t + 1 / w) / w;
      const double q0 = fs::movingForceModalResponse(w, 0.0, w, t_exit, t).q;
      const double q1 = fs::movingForceModalResponse(w, 0.0, w * (1 + d), t_exit, t).q;
      // After exit q = q_e cos + (q_e'/w) sin, and |dq'/dOmega| <= t_e^2/2 likewise, so the bound
      // doubles; the factor (1 + w t) >= 2 covers it.
      BOOST_CHECK_SMALL(q1 - q0, bound * (1 + w * t));
    }
  // (3) Away from resonance the textbook form (sin Wt - (W/w) sin wt)/(w^2 - W^2) is accurate: its
  // numerator carries ~ 4 eps absolute, divided by |w^2 - W^2| = 0.0201 w^2 at W = 1.01 w: 200 eps/w^2;
  // the stable form rounds to ~ 10 eps (t + 1/w)/w as above.
  for (double t : {0.2 * t_exit, 0.9 * t_exit}) {
    const double W = 1.01 * w;
    const double textbook = (std::sin(W * t) - W / w * std::sin(w * t)) / (w * w - W * W);
    BOOST_CHECK_SMALL(fs::movingForceModalResponse(w, 0.0, W, t_exit, t).q - textbook,
                      200 * eps / (w * w) + 10 * eps * (t + 1 / w) / w);
  }
  // (4) zeta -> 0 approaches the undamped response: e = q_d - q_u solves e'' + w^2 e = -2 zeta w q_d'
  // - 2 zeta w e' ~ -2 zeta w q', so by Duhamel |e| <= 2 zeta t max|q'| and max|q'| <= t/2 at resonance.
  const double zeta = 1e-7;
  for (double t : {0.5 * t_exit, t_exit}) {
    const double qu = fs::movingForceModalResponse(w, 0.0, w, t_exit, t).q;
    const double qd = fs::movingForceModalResponse(w, zeta, w, t_exit, t).q;
    // |e| <= zeta t^2 (first order in zeta; the neglected e' term is O(zeta^2)); rounding of the
    // damped formula ~ eps / zeta * (1/w^2): its terms are ~ 1/(2 zeta w^2) and cancel.
    BOOST_CHECK_SMALL(qd - qu, 1.01 * zeta * t * t + 10 * eps / zeta / (w * w));
  }
  BOOST_CHECK_THROW(fs::movingForceModalResponse(-1.0, 0.0, 1.0, 1.0, 0.5), std::invalid_argument);
  BOOST_CHECK_THROW(fs::movingForceModalResponse(1.0, 1.0, 1.0, 1.0, 0.5), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(quasi_static_limit) {
  // Undamped, alpha small. Per mode the exact response q = (sin Wt - r sin wt)/(w^2 - W^2), r = W/w,
  // gives q - sin(Wt)/w^2 = (r^2 sin Wt - r sin wt)/(w^2 - W^2), so
  //   |q_n - sin(Omega_n t)/w_n^2| <= (r + r^2)/(w_n^2 (1 - r^2)) = (1/w_n^2) r/(1 - r),  r = alpha/n <= alpha.
  // Summing with the weights 2|P|/(rho L) and sum_n 1/w_n^2 = L^4 rho/(EI pi^4) * pi^4/90:
  //   |w - w_static_series| <= alpha/(1 - alpha) * 2|P| L^3 / (90 EI) = alpha/(1-alpha) |P| L^3 / (45 EI),
  // and the static series differs from the closed form by the tail bound of the test above.
  const fs::PinnedBeam b = bridge(0.0);
  const double L = b.length, P = -2.0e4;
  const int N = 60;
  const double tail = 2 * std::abs(P) * L * L * L / (b.EI * std::pow(pi, 4)) * (1.0 / (3.0 * N * N * N) + 4 * N * eps);
  double previous = 1e300;
  for (double alpha : {1e-1, 1e-2, 1e-3}) {
    const double v = b.speedForAlpha(alpha);
    const double t_exit = L / v;
    std::vector<double> tv;
    for (double f : {0.1, 0.25, 0.5, 0.63, 0.9}) tv.push_back(f * t_exit);
    const Eigen::VectorXd x = (Eigen::VectorXd(3) << 0.25 * L, 0.5 * L, 0.7 * L).finished();
    const Eigen::MatrixXd w = fs::movingForceDeflection(b, P, v, x, toEigen(tv), N);
    double err = 0.0;
    for (std::size_t i = 0; i < tv.size(); ++i)
      for (int j = 0; j < 3; ++j)
        err = std::max(err, std::abs(w(i, j) - fs::staticDeflection(b, P, v * tv[i], x[j])));
    const double bound = alpha / (1 - alpha) * std::abs(P) * L * L * L / (45 * b.EI) + tail;
    BOOST_TEST_MESSAGE("alpha " << alpha << ": max |w - w_static| = " << err << " (bound " << bound << ")");
    BOOST_CHECK_LE(err, bound);
    BOOST_CHECK_LT(err, previous);  // the quasi-static error falls with alpha
    previous = err;
  }
}

BOOST_AUTO_TEST_CASE(moving_force_input_checks) {
  const fs::PinnedBeam b = bridge();
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 6.0), t = Eigen::VectorXd::Constant(1, 0.1);
  BOOST_CHECK_THROW(fs::movingForceDeflection(b, 1.0, 0.0, x, t, 4), std::invalid_argument);
  BOOST_CHECK_THROW(fs::movingForceDeflection(b, 1.0, 1.0, x, t, 0), std::invalid_argument);
  BOOST_CHECK_THROW(fs::movingForceDeflection(b, 1.0, 1.0, Eigen::VectorXd::Constant(1, 13.0), t, 4), std::invalid_argument);
  BOOST_CHECK_THROW(fs::movingForceDeflection(b, 1.0, 1.0, x, Eigen::VectorXd::Constant(1, -1.0), 4), std::invalid_argument);
  fs::PinnedBeam bad = b;
  bad.EI = -1.0;
  BOOST_CHECK_THROW(fs::movingForceDeflection(bad, 1.0, 1.0, x, t, 4), std::invalid_argument);
}

// ============================================================================================
// (b) moving masses on the pinned-pinned beam
// ============================================================================================

namespace {

/// q_ref of the integrator for a total load W_tot on a pinned beam (moving_mass.cpp): the first-mode
/// static response W_tot / (mu_b w_1^2), mu_b = rho L / 2. The driver holds each step's error to
/// 1e-11 of the O(1) scaled state; over the <= 1e4 steps of these runs the global error per modal
/// coordinate stays below 1e4 * 1e-11 = 1e-7 q_ref, and a deflection sums N of them.
double pinnedOdeTolerance(const fs::PinnedBeam& b, double W_tot, int N) {
  const double q_ref = W_tot / (0.5 * b.rho * b.length * b.omega(1) * b.omega(1));
  return N * 1e-7 * q_ref;
}

}  // namespace

BOOST_AUTO_TEST_CASE(massless_wheels_equal_moving_force_closed_form) {
  // m_k = 0 with loads W_k: the Galerkin integration must reproduce the closed form of (a) with
  // P = -W_k (z up, loads down), each wheel delayed by its entry time -d_k / v (superposition).
  const fs::PinnedBeam b = bridge(0.01);
  const double L = b.length;
  const int N = 8;
  const std::vector<fs::Wheel> wheels{{0.0, 3.0e4, 0.0}, {0.0, 2.0e4, -0.25 * L}};
  fs::MovingMassOptions o;
  o.n_modes = N;
  o.speed = b.speedForAlpha(0.3);
  const double v = o.speed;
  const std::vector<double> tv = linspace(0.0, 1.8 * L / v, 37);
  const Eigen::VectorXd x = (Eigen::VectorXd(3) << 0.5 * L, 0.2 * L, 0.9 * L).finished();
  const fs::MovingMassResult r = fs::simulatePinnedMovingMasses(b, wheels, o, toEigen(tv), x);
  Eigen::MatrixXd reference = Eigen::MatrixXd::Zero(tv.size(), x.size());
  for (std::size_t i = 0; i < tv.size(); ++i)
    for (const fs::Wheel& w : wheels) {
      const double t_local = tv[i] + w.offset / v;  // time since this wheel entered
      if (t_local < 0) continue;
      reference.row(i) += fs::movingForceDeflection(b, -w.load, v, x, Eigen::VectorXd::Constant(1, t_local), N);
    }
  const double err = (r.deflection - reference).lpNorm<Eigen::Infinity>();
  BOOST_TEST_MESSAGE("massless wheels vs closed form: max |dw| = " << err << " of max |w| "
                                                                  << reference.lpNorm<Eigen::Infinity>());
  BOOST_CHECK_SMALL(err, pinnedOdeTolerance(b, 5.0e4, N));
  // Massless: the wheel load is the load, on the beam and off it.
  BOOST_CHECK_SMALL((r.contact_force.col(0).array() - 3.0e4).matrix().lpNorm<Eigen::Infinity>(), 1e-9);
  // Wheel height on the beam is w at the wheel; on the approach track it is 0.
  for (std::size_t i = 0; i < tv.size(); ++i)
    if (tv[i] < 0.25 * L / v) BOOST_CHECK_EQUAL(r.wheel_height(i, 1), 0.0);
  // The same call twice gives the same numbers (no hidden state).
  const fs::MovingMassResult r2 = fs::simulatePinnedMovingMasses(b, wheels, o, toEigen(tv), x);
  BOOST_CHECK_EQUAL((r2.deflection - r.deflection).lpNorm<Eigen::Infinity>(), 0.0);
}

BOOST_AUTO_TEST_CASE(parked_mass_static_deflection) {
  // v = 0, a mass parked at a = 0.3 L under gravity. (1) Started in the static modal state
  // q_n = -2 W sin(n pi a/L) / (rho L w_n^2) (written out here), it must stay there with R = W.
  // (2) Started from rest undeformed with zeta = 0.5 it must settle to the same state.
  fs::PinnedBeam b = bridge(0.0);
  const double L = b.length, a = 0.3 * L;
  const double m = 0.5 * b.rho * L, g = 9.81, W = m * g;
  const int N = 12;
  Eigen::VectorXd q_static(N);
  for (int n = 1; n <= N; ++n) q_static[n - 1] = -2 * W * std::sin(n * pi * a / L) / (b.rho * L * b.omega(n) * b.omega(n));
  const Eigen::VectorXd x = (Eigen::VectorXd(3) << a, 0.5 * L, 0.8 * L).finished();
  fs::MovingMassOptions o;
  o.n_modes = N;
  o.speed = 0.0;
  o.q0 = q_static;
  const double T1 = 2 * pi / b.omega(1);
  const Eigen::VectorXd t = toEigen(linspace(0.0, 5 * T1, 11));
  const fs::MovingMassResult r = fs::simulatePinnedMovingMasses(b, {fs::Wheel::withGravity(m, g, a)}, o, t, x);
  const double tol = pinnedOdeTolerance(b, W, N);
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    BOOST_CHECK_SMALL((r.q.row(i).transpose() - q_static).lpNorm<Eigen::Infinity>(), tol);
    // Equilibrium: z'' = 0, R = W; the residual of M q'' = F - K q is rounding of K q ~ 1e-15 W
    // plus the ODE drift: R - W = m z'' with |z''| <= w_N^2 * tol.
    BOOST_CHECK_SMALL(r.contact_force(i, 0) - W, m * b.omega(N) * b.omega(N) * tol + 1e-12 * W);
    for (int j = 0; j < 3; ++j) {
      // Against the closed-form static deflection: the series tail bound of static_series_converges.
      const double tail = 2 * W * L * L * L / (b.EI * std::pow(pi, 4)) * (1.0 / (3.0 * N * N * N) + 4 * N * eps);
      BOOST_CHECK_SMALL(r.deflection(i, j) - fs::staticDeflection(b, -W, a, x[j]), tail + N * tol);
    }
  }
  // (2) Settling. The slowest coupled mode (frequency ~ w_1 / sqrt(1 + 2 mu sin^2(pi a/L)) = 0.78 w_1)
  // decays like exp(-zeta_eff w t) with zeta_eff w ~ zeta w_1 / 1.65 = 0.3 w_1: at w_1 t = 130 the
  // transient is ~ e^-39 ~ 1e-17 of its start, far below the ODE tolerance.
  b.zeta = 0.5;
  o.q0.resize(0);
  const double t_end = 130.0 / b.omega(1);
  const fs::MovingMassResult s = fs::simulatePinnedMovingMasses(b, {fs::Wheel::withGravity(m, g, a)}, o,
                                                                Eigen::VectorXd::Constant(1, t_end), x);
  BOOST_CHECK_SMALL((s.q.row(0).transpose() - q_static).lpNorm<Eigen::Infinity>(), tol);
  BOOST_CHECK_SMALL(s.contact_force(0, 0) - W, m * b.omega(N) * b.omega(N) * tol + 1e-12 * W);
}

namespace {
struct MassRatio {
  double mu;
};
// Symmetric modes of a pinned beam with a point mass M = mu rho L at midspan (derivation: half beam
// w = A sin bx + B sinh bx, w'(L/2) = 0, shear jump -2 EI w'''(L/2-) = M w^2 w(L/2)), c = b L / 2:
//   mu c (tan c - tanh c) = 2.
double midspanMassEquation(double c, void* p) {
  const double mu = static_cast<MassRatio*>(p)->mu;
  return mu * c * (std::tan(c) - std::tanh(c)) - 2.0;
}
}  // namespace

BOOST_AUTO_TEST_CASE(parked_mass_frequency_matches_exact_root) {
  // The inertial coupling M = mu_b I + m phi phi^T is checked against the exact frequency of a beam
  // with a midspan mass. Sine modes are a Ritz basis: omega_N >= omega_exact (Rayleigh-Ritz upper
  // bound, up to rounding ~ 1e-14), and the error falls like N^-3 (the exact mode has a jump in
  // w''' at the mass, so its sine coefficients fall like n^-4 and the energy error like N^-3).
  const fs::PinnedBeam b = bridge(0.0);
  const double L = b.length;
  for (double mu : {0.2, 1.0}) {
    MassRatio p{mu};
    const double c = brent(&midspanMassEquation, &p, 1e-3, pi / 2 - 1e-9);
    const double omega_exact = std::pow(2 * c / L, 2) * std::sqrt(b.EI / b.rho);
    std::vector<double> rel;
    for (int N : {25, 50, 100}) {
      const fs::ModalMatrices mm = fs::pinnedModalMatrices(b, {{mu * b.rho * L, 0.0, 0.5 * L}}, 0.0, 0.0, N);
      // At v = 0, K = mu_b diag(w_n^2). The smallest eigenvalue of (K, M) from a generalized solver
      // carries eps ||K|| ~ eps w_N^2 absolute error (1e-8 relative at N = 100, as large as the Ritz
      // error); instead take the LARGEST eigenvalue 1/w^2 of D M D, D = K^{-1/2}: ~ eps relative.
      BOOST_REQUIRE_EQUAL((mm.K - Eigen::MatrixXd(mm.K.diagonal().asDiagonal())).norm(), 0.0);
      const Eigen::VectorXd D = mm.K.diagonal().cwiseSqrt().cwiseInverse();
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(D.asDiagonal() * mm.M * D.asDiagonal(), Eigen::EigenvaluesOnly);
      BOOST_REQUIRE(es.info() == Eigen::Success);
      const double omega = 1.0 / std::sqrt(es.eigenvalues()[N - 1]);
      rel.push_back(omega / omega_exact - 1);
      BOOST_TEST_MESSAGE("mu " << mu << " N " << N << ": omega_1 / exact - 1 = " << rel.back());
      BOOST_CHECK_GE(rel.back(), -1e-13);
    }
    // Doubling N divides the error by 2^3 = 8 asymptotically; require at least 6 (pre-asymptotic
    // range: only odd modes couple, and the constant of the N^-3 law still drifts at N = 25).
    BOOST_CHECK_GT(rel[0] / rel[1], 6.0);
    BOOST_CHECK_GT(rel[1] / rel[2], 6.0);
    BOOST_CHECK_LT(rel[2], 1e-4);
  }
}

BOOST_AUTO_TEST_CASE(integrated_acceleration_matches_dense_matrices) {
  // The integrator solves M q'' = F - C q' - K q by Woodbury; here the same step is redone with the
  // dense M, C, K, F of pinnedModalMatrices and the sine shapes written out, and the contact force
  // R = W + m (phi.q'' + 2 v phi'.q' + v^2 phi''.q) compared. Both are direct solves of an SPD system
  // with condition <= 1 + 2 m/(rho L) * N: agreement to ~1e-12 relative of the force.
  const fs::PinnedBeam b = bridge(0.01);
  const double L = b.length;
  const int N = 10;
  const std::vector<fs::Wheel> wheels{fs::Wheel::withGravity(0.4 * b.rho * L, 9.81, 0.0),
                                      fs::Wheel::withGravity(0.2 * b.rho * L, 9.81, -0.3 * L)};
  fs::MovingMassOptions o;
  o.n_modes = N;
  o.speed = b.speedForAlpha(0.6);
  const double v = o.speed;
  const std::vector<double> tv{0.2 * L / v, 0.45 * L / v, 0.8 * L / v, 1.1 * L / v};
  const fs::MovingMassResult r = fs::simulatePinnedMovingMasses(b, wheels, o, toEigen(tv), Eigen::VectorXd::Constant(1, 0.5 * L));
  for (std::size_t i = 0; i < tv.size(); ++i) {
    const fs::ModalMatrices mm = fs::pinnedModalMatrices(b, wheels, v, tv[i], N);
    const Eigen::VectorXd q = r.q.row(i).transpose(), qd = r.q_dot.row(i).transpose();
    const Eigen::VectorXd qdd = mm.M.llt().solve(mm.F - mm.C * qd - mm.K * q);
    for (std::size_t k = 0; k < wheels.size(); ++k) {
      const double xk = v * tv[i] + wheels[k].offset;
      if (xk < 0 || xk > L) continue;
      double zdd = 0.0;
      for (int n = 1; n <= N; ++n) {
        const double kn = n * pi / L;
        zdd += std::sin(kn * xk) * qdd[n - 1] + 2 * v * kn * std::cos(kn * xk) * qd[n - 1] -
               v * v * kn * kn * std::sin(kn * xk) * q[n - 1];
      }
      const double R = wheels[k].load + wheels[k].mass * zdd;
      BOOST_CHECK_CLOSE_FRACTION(r.contact_force(i, k), R, 1e-11);
    }
  }
}

BOOST_AUTO_TEST_CASE(moving_mass_convergence_in_N) {
  // One heavy wheel (mu = 0.3, alpha = 0.5, gravity). Deflections: the modal loads are O(1) and
  // q_n ~ 1/w_n^2 ~ n^-4, so the truncation error falls like sum_{n>N} n^-4 ~ N^-3 (order 3).
  // Contact force at mid-crossing: z'' contains v^2 w_xx whose series at the load point has
  // coefficients ~ n^-2, error ~ N^-1 (order 1). Orders measured from N = 8, 16, 32.
  const fs::PinnedBeam b = bridge(0.01);
  const double L = b.length, m = 0.3 * b.rho * L;
  fs::MovingMassOptions o;
  o.speed = b.speedForAlpha(0.5);
  const double te = L / o.speed;
  const Eigen::VectorXd t = (Eigen::VectorXd(5) << 0.2, 0.4, 0.5, 0.6, 0.8).finished() * te;
  const Eigen::VectorXd x = (Eigen::VectorXd(2) << 0.5 * L, 0.25 * L).finished();
  const auto deflection = [&](int N) {
    fs::MovingMassOptions on = o;
    on.n_modes = N;
    return fs::simulatePinnedMovingMasses(b, {fs::Wheel::withGravity(m, 9.81, 0.0)}, on, t, x).deflection;
  };
  const fs::ConvergenceReport rd = fs::convergenceStudy(deflection, 8);
  BOOST_TEST_MESSAGE("deflection: diff(8,16) " << rd.diff_coarse << " diff(16,32) " << rd.diff_fine << " order "
                                               << rd.observed_order);
  // Order 3 expected; 2.5 allows the constant of the N^-3 law to drift between the levels.
  BOOST_CHECK_GT(rd.observed_order, 2.5);
  BOOST_CHECK_LT(rd.diff_fine, 1e-3 * rd.finest.lpNorm<Eigen::Infinity>());
  const auto force = [&](int N) {
    fs::MovingMassOptions on = o;
    on.n_modes = N;
    const fs::MovingMassResult r = fs::simulatePinnedMovingMasses(b, {fs::Wheel::withGravity(m, 9.81, 0.0)}, on, t, x);
    BOOST_CHECK(r.force_reliable.all());  // 0.2 .. 0.8 L is away from the supports
    return Eigen::MatrixXd(r.contact_force);
  };
  const fs::ConvergenceReport rf = fs::convergenceStudy(force, 8);
  BOOST_TEST_MESSAGE("force: diff(8,16) " << rf.diff_coarse << " diff(16,32) " << rf.diff_fine << " order "
                                          << rf.observed_order);
  BOOST_CHECK_GT(rf.observed_order, 0.5);  // order 1 expected, see above
  BOOST_CHECK_LT(rf.diff_fine, 1e-2 * m * 9.81);
}

BOOST_AUTO_TEST_CASE(contact_force_near_exit_is_flagged) {
  // The documented trap: near the exit support the series force does not settle with N (heavy,
  // fast wheel: mu = 1, alpha = 1). Deflections there still converge. Samples within the support
  // margin are flagged.
  const fs::PinnedBeam b = bridge(0.01);
  const double L = b.length, m = b.rho * L;
  fs::MovingMassOptions o;
  o.speed = b.speedForAlpha(1.0);
  const double te = L / o.speed;
  const Eigen::VectorXd t = (Eigen::VectorXd(3) << 0.5, 0.99, 0.999).finished() * te;
  std::vector<fs::MovingMassResult> r;
  for (int N : {8, 16, 32}) {
    o.n_modes = N;
    r.push_back(fs::simulatePinnedMovingMasses(b, {fs::Wheel::withGravity(m, 9.81, 0.0)}, o, t, Eigen::VectorXd::Constant(1, 0.5 * L)));
  }
  BOOST_CHECK(r[0].force_reliable(0, 0));
  BOOST_CHECK(!r[0].force_reliable(1, 0));
  BOOST_CHECK(!r[0].force_reliable(2, 0));
  const double W = m * 9.81;
  for (int i = 0; i < 3; ++i)
    BOOST_TEST_MESSAGE("x = " << t[i] / te << " L: R/W for N = 8, 16, 32: " << r[0].contact_force(i, 0) / W << ", "
                              << r[1].contact_force(i, 0) / W << ", " << r[2].contact_force(i, 0) / W);
  // Near the exit the N = 16 -> 32 change of R is larger than a tenth of the weight (it does not settle),
  // while at midspan it is below a few per cent (order-1 convergence, see the previous test).
  BOOST_CHECK_GT(std::abs(r[2].contact_force(1, 0) - r[1].contact_force(1, 0)), 0.1 * W);
  BOOST_CHECK_LT(std::abs(r[2].contact_force(0, 0) - r[1].contact_force(0, 0)), 0.05 * W);
  // Deflections converge at all three times: the N^-3 tail from 16 to 32, relative 1e-3.
  BOOST_CHECK_LT((r[2].deflection - r[1].deflection).lpNorm<Eigen::Infinity>(), 1e-3 * r[2].deflection.lpNorm<Eigen::Infinity>());
}

BOOST_AUTO_TEST_CASE(moving_mass_jacobi_integral_rate) {
  // Independent check of the moving-mass equations with v != 0 on the pinned beam: the Lagrangian
  // L(q, q', t) = T - V depends on t through x_k = v t + d_k, so the Jacobi integral
  //   h = (mu_b/2)|q'|^2 + (mu_b/2) sum w_j^2 q_j^2 + sum_k [ (m_k/2)((phi_k.q')^2 - (v phi'_k.q)^2) + W_k phi_k.q ]
  // obeys dh/dt = -dL/dt|explicit - dissipation
  //   = sum_k [ -m_k z_k' v (phi'_k.q' + v phi''_k.q) + W_k v phi'_k.q ] - mu_b sum_j 2 zeta w_j q_j'^2
  // (z_k' = phi_k.q' + v phi'_k.q). h is computed here from the output q, q' with the sine shapes
  // written out, its rate by a central difference over +-delta, and compared with the formula.
  const fs::PinnedBeam b = bridge(0.01);
  const double L = b.length, mu_b = 0.5 * b.rho * L;
  const int N = 8;
  const std::vector<fs::Wheel> wheels{fs::Wheel::withGravity(0.5 * b.rho * L, 9.81, 0.0),
                                      fs::Wheel::withGravity(0.3 * b.rho * L, 9.81, -0.2 * L)};
  fs::MovingMassOptions o;
  o.n_modes = N;
  o.speed = b.speedForAlpha(0.5);
  o.tolerance = 1e-13;
  const double v = o.speed, wN = b.omega(N);
  const double delta = 1e-3 / wN;
  std::vector<double> tv;
  for (double f : {0.35, 0.5, 0.62, 0.8, 1.1}) {  // wheels strictly inside or off: h is smooth there
    tv.push_back(f * L / v - delta);
    tv.push_back(f * L / v);
    tv.push_back(f * L / v + delta);
  }
  const fs::MovingMassResult r = fs::simulatePinnedMovingMasses(b, wheels, o, toEigen(tv), Eigen::VectorXd::Constant(1, 0.5 * L));
  auto evaluate = [&](std::size_t i, double& h, double& rate) {
    const Eigen::VectorXd q = r.q.row(i).transpose(), qd = r.q_dot.row(i).transpose();
    h = 0.5 * mu_b * qd.squaredNorm();
    rate = 0.0;
    for (int n = 1; n <= N; ++n) {
      h += 0.5 * mu_b * std::pow(b.omega(n) * q[n - 1], 2);
      rate -= mu_b * 2 * b.zeta * b.omega(n) * qd[n - 1] * qd[n - 1];
    }
    for (const fs::Wheel& w : wheels) {
      const double x = v * tv[i] + w.offset;
      if (x < 0 || x > L) continue;
      double pq = 0, pqd = 0, dpq = 0, dpqd = 0, ddpq = 0;
      for (int n = 1; n <= N; ++n) {
        const double k = n * pi / L;
        pq += std::sin(k * x) * q[n - 1];
        pqd += std::sin(k * x) * qd[n - 1];
        dpq += k * std::cos(k * x) * q[n - 1];
        dpqd += k * std::cos(k * x) * qd[n - 1];
        ddpq -= k * k * std::sin(k * x) * q[n - 1];
      }
      const double zd = pqd + v * dpq;
      h += 0.5 * w.mass * (pqd * pqd - v * v * dpq * dpq) + w.load * pq;
      rate += -w.mass * zd * v * (dpqd + v * ddpq) + w.load * v * dpq;
    }
  };
  double h_scale = 0, rate_scale = 0;
  std::vector<double> h(tv.size()), rate(tv.size());
  for (std::size_t i = 0; i < tv.size(); ++i) {
    evaluate(i, h[i], rate[i]);
    h_scale = std::max(h_scale, std::abs(h[i]));
    rate_scale = std::max(rate_scale, std::abs(rate[i]));
  }
  // Central difference error <= delta^2/6 |h'''|, |h'''| <= w_N^2 rate_scale (no content above
  // w_N): (w_N delta)^2/6 = 1.7e-7 of rate_scale. ODE error <= 1e4 steps * 1e-13 = 1e-9 of h_scale in
  // each h, so <= 2e-9 h_scale / (2 delta) in the difference quotient.
  const double tol = 1.7e-7 * rate_scale + 1e-9 * h_scale / delta;
  for (std::size_t i = 1; i < tv.size(); i += 3) {
    const double fd = (h[i + 1] - h[i - 1]) / (2 * delta);
    BOOST_TEST_MESSAGE("t v / L = " << tv[i] * v / L << ": dh/dt " << rate[i] << ", central difference " << fd
                                    << " (tol " << tol << ")");
    BOOST_CHECK_SMALL(fd - rate[i], tol);
  }
  BOOST_CHECK_GT(rate_scale, 100 * tol);  // the check is not empty: the rate is well resolved
}

BOOST_AUTO_TEST_CASE(moving_mass_input_checks) {
  const fs::PinnedBeam b = bridge();
  const Eigen::VectorXd t = Eigen::VectorXd::Constant(1, 0.1), x = Eigen::VectorXd::Constant(1, 6.0);
  fs::MovingMassOptions o;
  o.speed = -1.0;
  BOOST_CHECK_THROW(fs::simulatePinnedMovingMasses(b, {}, o, t, x), std::invalid_argument);
  o.speed = 1.0;
  o.n_modes = 0;
  BOOST_CHECK_THROW(fs::simulatePinnedMovingMasses(b, {}, o, t, x), std::invalid_argument);
  o.n_modes = 4;
  o.q0 = Eigen::VectorXd::Zero(3);
  BOOST_CHECK_THROW(fs::simulatePinnedMovingMasses(b, {}, o, t, x), std::invalid_argument);
  o.q0.resize(0);
  BOOST_CHECK_THROW(fs::simulatePinnedMovingMasses(b, {{-1.0, 0.0, 0.0}}, o, t, x), std::invalid_argument);
  BOOST_CHECK_THROW(fs::simulatePinnedMovingMasses(b, {}, o, t, Eigen::VectorXd::Constant(1, 20.0)), std::invalid_argument);
  BOOST_CHECK_THROW(fs::simulatePinnedMovingMasses(b, {}, o, Eigen::VectorXd::Constant(1, -0.1), x), std::invalid_argument);
}

// ============================================================================================
// (c) free-free beam: roots, shapes, moving mass in free space
// ============================================================================================

BOOST_AUTO_TEST_CASE(free_free_roots) {
  // Blevins, Formulas for Natural Frequency and Mode Shape (1979), Table 8-1, free-free beam:
  // lambda_1 = 4.73004074486, lambda_2 = 7.85320462410 (more digits: 4.730040744862704,
  // 7.853204624095838, e.g. Rao, Vibration of Continuous Systems, Table 11.x). Brent stops at a
  // 4 eps relative bracket: ~ 1e-15 * 8, far below the 1e-10 asked.
  BOOST_CHECK_SMALL(fs::freeFreeBetaL(1) - 4.7300407448627, 1e-10);
  BOOST_CHECK_SMALL(fs::freeFreeBetaL(2) - 7.8532046240958, 1e-10);
  for (int n = 1; n <= 30; ++n) {
    const double x = fs::freeFreeBetaL(n), x0 = (n + 0.5) * pi;
    // Residual of cos x - sech x (the scaled characteristic equation): |f'| ~ 1 at the root, so the
    // residual is ~ the root error 4 eps x plus the rounding of cos at argument x (~ eps x).
    BOOST_CHECK_SMALL(std::cos(x) - 1 / std::cosh(x), 8 * eps * x);
    // Asymptotics: cos(x0 + d) = -(-1)^n d = sech(x0) ~ 2 e^{-x0}, so |x - x0| ~ 2 e^{-x0}
    // (1% margin for the second-order terms, which are ~ e^{-2 x0}); plus the root tolerance.
    BOOST_CHECK_SMALL(x - x0, 2.01 * std::exp(-x0) + 8 * eps * x);
    if (n > 1) BOOST_CHECK_GT(x, fs::freeFreeBetaL(n - 1) + 3.0);  // one root per bracket, in order
  }
  BOOST_CHECK_THROW(fs::freeFreeBetaL(0), std::invalid_argument);
}

namespace {
struct ProductParams {
  const fs::FreeFreeModes* modes;
  int i, j, k;  // product of the k-th derivatives of modes i and j
};
double shapeProduct(double x, void* p) {
  const ProductParams& q = *static_cast<ProductParams*>(p);
  return q.modes->shape(q.i, x, q.k) * q.modes->shape(q.j, x, q.k);
}
/// int_0^L of the product, GSL QAG (61-point Gauss-Kronrod), absolute target 1e-13 L * scale.
double integrateProduct(const fs::FreeFreeModes& m, int i, int j, int k, double scale, gsl_integration_workspace* ws) {
  ProductParams p{&m, i, j, k};
  gsl_function f{&shapeProduct, &p};
  double result = 0, abserr = 0;
  const int status = gsl_integration_qag(&f, 0.0, m.beam().length, 1e-13 * m.beam().length * scale, 0.0, 1000,
                                         GSL_INTEG_GAUSS61, ws, &result, &abserr);
  BOOST_REQUIRE_EQUAL(status, GSL_SUCCESS);
  return result;
}
}  // namespace

BOOST_AUTO_TEST_CASE(free_free_modes_orthonormal_up_to_30) {
  // int phi_i phi_j = L delta_ij and int phi_i'' phi_j'' = beta_i^4 L delta_ij (the stiffness form
  // of the defining equation EI phi'''' = rho w^2 phi with free ends), i, j over 2 rigid + 30
  // flexible modes, by GSL quadrature. Error budget: quadrature 1e-13 relative (requested), shape
  // rounding: cos/sin of arguments up to bL ~ 95 carry ~ 95 eps ~ 2e-14; sum << 1e-10.
  fs::FreeBeam beam;
  beam.length = 30.48;
  beam.EI = 2.0e8;
  beam.rho = 967.3;
  const fs::FreeFreeModes modes(beam, 30);
  const double L = beam.length;
  gsl_integration_workspace* ws = gsl_integration_workspace_alloc(1000);
  double worst_mass = 0, worst_stiffness = 0;
  for (int i = 0; i < modes.size(); ++i)
    for (int j = i; j < modes.size(); ++j) {
      const double mass = integrateProduct(modes, i, j, 0, 1.0, ws) / L;
      worst_mass = std::max(worst_mass, std::abs(mass - (i == j ? 1.0 : 0.0)));
      if (i >= 2) {
        const double scale = std::pow(modes.beta(i) * modes.beta(j), 2);
        const double stiff = integrateProduct(modes, i, j, 2, scale, ws) / (L * scale);
        worst_stiffness = std::max(worst_stiffness, std::abs(stiff - (i == j ? 1.0 : 0.0)));
      }
    }
  gsl_integration_workspace_free(ws);
  BOOST_TEST_MESSAGE("free-free orthonormality: max |<phi_i, phi_j>/L - delta| = " << worst_mass
                     << ", stiffness " << worst_stiffness);
  BOOST_CHECK_SMALL(worst_mass, 1e-10);
  BOOST_CHECK_SMALL(worst_stiffness, 1e-10);
}

BOOST_AUTO_TEST_CASE(free_free_shapes_boundary_conditions_and_textbook_form) {
  fs::FreeBeam beam;
  beam.length = 2.5;
  const double L = beam.length;
  const fs::FreeFreeModes modes(beam, 60);  // beta L up to ~ 190: the textbook form has no digits left
  for (int j = 2; j < modes.size(); ++j) {
    const int n = j - 1;
    const double bt = modes.beta(j);
    // Free ends: phi'' = phi''' = 0 at x = 0 and x = L. The terms of phi'' / beta^2 are O(1) with
    // O(eps) rounding each; bL eps for the argument of cos/sin at x = L.
    for (double x : {0.0, L}) {
      BOOST_CHECK_SMALL(modes.shape(j, x, 2) / (bt * bt), 10 * eps * (1 + bt * L));
      BOOST_CHECK_SMALL(modes.shape(j, x, 3) / (bt * bt * bt), 10 * eps * (1 + bt * L));
    }
    // Tip values phi(0) = 2, phi(L) = 2 (-1)^(n+1) (the normalisation the tip amplitude relies on).
    BOOST_CHECK_CLOSE_FRACTION(modes.shape(j, 0.0), 2.0, 10 * eps);
    BOOST_CHECK_SMALL(modes.shape(j, L) - 2.0 * ((n % 2) ? 1.0 : -1.0), 10 * eps * (1 + bt * L));
    // Finite and bounded everywhere: |phi| <= |cos| + |sigma sin| + a + b <= 1 + 1 + 1 + 1 (sigma, a, b ~ 1).
    for (double x : linspace(0.0, L, 101)) BOOST_CHECK_LE(std::abs(modes.shape(j, x)), 4.0);
    // Textbook cosh + cos - sigma (sinh + sin), for n <= 4 (bL <= 14.1): it cancels terms of size
    // e^{bL}/2 so it carries ~ 10 e^{bL} eps absolute error; the scaled form is O(eps).
    if (n <= 4)
      for (double x : linspace(0.0, L, 11)) {
        const double bl = fs::freeFreeBetaL(n);
        BOOST_CHECK_SMALL(modes.shape(j, x) - fs::freeFreeShapeTextbook(bl, L, x), 10 * std::exp(bl) * eps);
      }
  }
  // evaluate() agrees with shape() (the integrator uses evaluate).
  Eigen::VectorXd phi(modes.size()), dphi(modes.size()), ddphi(modes.size());
  modes.evaluate(0.37 * L, phi, dphi, ddphi);
  for (int j = 0; j < modes.size(); ++j) {
    BOOST_CHECK_EQUAL(phi[j], modes.shape(j, 0.37 * L, 0));
    BOOST_CHECK_CLOSE_FRACTION(dphi[j] + 1.0, modes.shape(j, 0.37 * L, 1) + 1.0, 1e-14);
    BOOST_CHECK_CLOSE_FRACTION(ddphi[j] + 1.0, modes.shape(j, 0.37 * L, 2) + 1.0, 1e-14);
  }
  BOOST_CHECK_THROW(modes.shape(modes.size(), 0.0), std::invalid_argument);
  BOOST_CHECK_THROW(modes.shape(2, L * 1.01), std::invalid_argument);
}

namespace {
/// The paper's Example 2 beam equivalent: 100 ft, 65,000 lbm, first free-free frequency 0.66 rad/s.
fs::FreeBeam exampleTwoBeam(double zeta) {
  fs::FreeBeam b;
  b.length = 100 * 0.3048;
  b.rho = 65000 * 0.45359237 / b.length;
  const double bl = fs::freeFreeBetaL(1);
  b.EI = std::pow(0.66, 2) * b.rho * std::pow(b.length, 4) / std::pow(bl, 4);
  b.zeta = zeta;
  return b;
}
}  // namespace

BOOST_AUTO_TEST_CASE(free_free_without_mass_is_first_mode_vibration) {
  // Massless, unloaded wheel: no interaction, so the initial first-mode shape vibrates alone:
  // w(0, t) = w(L, t) = A e^{-zeta w t} (cos wd t + zeta w / wd sin wd t), the rigid modes stay 0.
  // ODE tolerance as for the pinned beam: <= 1e-7 q_ref per coordinate, q_ref = A / 2; N + 2 of them.
  const fs::FreeBeam b = exampleTwoBeam(0.01);
  const double L = b.length, A = 0.05;
  const int N = 6;
  fs::MovingMassOptions o;
  o.n_modes = N;
  o.speed = 0.2 * 0.66 * L / pi;  // alpha = 0.2
  o.q0 = fs::freeFreeFirstModeState(A, N);
  const Eigen::VectorXd t = toEigen(linspace(0.0, L / o.speed, 21));
  const Eigen::VectorXd x = (Eigen::VectorXd(2) << 0.0, L).finished();
  const fs::MovingMassResult r = fs::simulateFreeFreeMovingMasses(b, {{0.0, 0.0, 0.0}}, o, t, x);
  const double w = 0.66, wd = w * std::sqrt(1 - b.zeta * b.zeta);
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const double ref = A * std::exp(-b.zeta * w * t[i]) * (std::cos(wd * t[i]) + b.zeta * w / wd * std::sin(wd * t[i]));
    for (int j = 0; j < 2; ++j) {
      BOOST_CHECK_SMALL(r.deflection(i, j) - ref, (N + 2) * 1e-7 * A / 2 * 2);
      BOOST_CHECK_SMALL(r.elastic_deflection(i, j) - ref, (N + 2) * 1e-7 * A / 2 * 2);
    }
  }
  BOOST_CHECK_THROW(fs::simulateFreeFreeMovingMasses(b, {{1.0, 0.0, -1.0}}, o, t, x), std::invalid_argument);
  BOOST_CHECK_THROW(fs::simulateFreeFreeMovingMasses(b, {{1.0, 0.0, L}}, o, t, x), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(free_free_moving_mass_conserves_momentum) {
  // A point mass (mu = 0.5, alpha = 0.2 and 0.4, the paper's Fig. 4/5 cases) crosses the free beam
  // initially deformed in its first mode. No external vertical force: the total vertical momentum
  // rho L q_0' + m z' is constant, through the crossing and after the mass leaves at x = L.
  // Bound: each coordinate carries <= 1e-7 q_ref (q_ref = A/2) of position error and 1e-7 q_ref w_1 of
  // rate error; |dP| <= rho L 1e-7 q_ref w_1 + m sum_j (|phi_j| |dq_j'| + v |phi_j'| |dq_j|) with
  // |phi_j| <= 2 and |phi_j'| <= 2 beta_N (beta_N the highest), N + 2 terms.
  const fs::FreeBeam b = exampleTwoBeam(0.0);
  const double L = b.length, A = 0.05, w1 = 0.66;
  const int N = 6;
  const double m = 0.5 * b.rho * L;
  const fs::FreeFreeModes modes(b, N);
  for (double alpha : {0.2, 0.4}) {
    fs::MovingMassOptions o;
    o.n_modes = N;
    o.speed = alpha * w1 * L / pi;
    o.q0 = fs::freeFreeFirstModeState(A, N);
    const double te = L / o.speed;
    const Eigen::VectorXd t = toEigen(linspace(0.0, 1.5 * te, 31));
    const Eigen::VectorXd x = (Eigen::VectorXd(2) << 0.0, L).finished();
    const fs::MovingMassResult r = fs::simulateFreeFreeMovingMasses(b, {{m, 0.0, 0.0}}, o, t, x);
    // Initial momentum: beam at rest, the mass rides the slope at x = 0: m v phi_1'(0) q_1(0).
    const double p0 = m * o.speed * modes.shape(2, 0.0, 1) * A / 2;
    BOOST_CHECK_CLOSE_FRACTION(r.momentum[0], p0, 1e-14);
    const double q_ref = A / 2, bN = modes.beta(N + 1);
    const double tol = b.rho * L * 1e-7 * q_ref * w1 + m * (N + 2) * (2 * 1e-7 * q_ref * w1 + o.speed * 2 * bN * 1e-7 * q_ref);
    const double drift = (r.momentum.array() - p0).abs().maxCoeff();
    BOOST_TEST_MESSAGE("alpha " << alpha << ": momentum " << p0 << " kg m/s, max drift " << drift << " (bound " << tol
                                << "); tips at exit: left " << r.deflection(20, 0) << " right " << r.deflection(20, 1)
                                << " (elastic " << r.elastic_deflection(20, 0) << ", " << r.elastic_deflection(20, 1) << ")");
    BOOST_CHECK_SMALL(drift, tol);
    // Total minus elastic is the rigid motion q_0 + sqrt(3)(2x/L - 1) q_1 at the tips.
    for (Eigen::Index i = 0; i < t.size(); ++i) {
      BOOST_CHECK_SMALL(r.deflection(i, 0) - r.elastic_deflection(i, 0) - (r.q(i, 0) - std::sqrt(3.0) * r.q(i, 1)), 1e-15);
      BOOST_CHECK_SMALL(r.deflection(i, 1) - r.elastic_deflection(i, 1) - (r.q(i, 0) + std::sqrt(3.0) * r.q(i, 1)), 1e-15);
      // After the exit the mass is in free flight: no contact force.
      if (t[i] > te) BOOST_CHECK_EQUAL(r.contact_force(i, 0), 0.0);
    }
  }
}
BOOST_AUTO_TEST_CASE(free_free_contact_force_is_rate_of_wheel_momentum) {
  // Free space, W = 0: the only force on the mass is the contact force, R = m z'' = d(m z')/dt.
  // z' is output from the state (phi.q' + v phi'.q); its rate is taken here by a central difference
  // and compared with the reported R (which uses q'' from the equations of motion).
  const fs::FreeBeam b = exampleTwoBeam(0.0);
  const double L = b.length, A = 0.05;
  const int N = 6;
  const double m = 0.5 * b.rho * L;
  const fs::FreeFreeModes modes(b, N);
  fs::MovingMassOptions o;
  o.n_modes = N;
  o.speed = 0.4 * 0.66 * L / pi;
  o.q0 = fs::freeFreeFirstModeState(A, N);
  o.tolerance = 1e-13;
  const double te = L / o.speed, wN = modes.omega(N + 1);
  const double delta = 1e-3 / wN;
  std::vector<double> tv;
  for (double f : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    tv.push_back(f * te - delta);
    tv.push_back(f * te);
    tv.push_back(f * te + delta);
  }
  const fs::MovingMassResult r = fs::simulateFreeFreeMovingMasses(b, {{m, 0.0, 0.0}}, o, toEigen(tv), Eigen::VectorXd::Constant(1, 0.0));
  const double R_scale = r.contact_force.cwiseAbs().maxCoeff();
  // Central difference: (w_N delta)^2/6 = 1.7e-7 of R_scale (no content above w_N). Noise: z' errs by
  // <= (N + 2)(2 + 2 v beta_N / w_1) 1e-9 q_ref w_1 (1e4 steps at 1e-13, q_ref = A/2, |phi| <= 2,
  // |phi'| <= 2 beta_N), over 2 delta, times m, twice.
  const double zd_err = (N + 2) * (2 + 2 * o.speed * modes.beta(N + 1) / 0.66) * 1e-9 * (A / 2) * 0.66;
  const double tol = 1.7e-7 * R_scale + m * zd_err / delta;
  for (std::size_t i = 1; i < tv.size(); i += 3) {
    const double fd = m * (r.wheel_velocity(i + 1, 0) - r.wheel_velocity(i - 1, 0)) / (2 * delta);
    BOOST_CHECK_SMALL(fd - r.contact_force(i, 0), tol);
  }
  BOOST_TEST_MESSAGE("free-free contact force scale " << R_scale << " N, tolerance " << tol << " N");
  BOOST_CHECK_GT(R_scale, 100 * tol);  // not an empty check
}
