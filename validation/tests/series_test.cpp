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

namespace fs = flextrack_validation::series;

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
