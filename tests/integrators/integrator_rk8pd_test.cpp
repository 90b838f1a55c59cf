// The high-order adaptive integrator (IntegratorKind::RungeKutta8, GSL rk8pd) against the
// closed form of the damped oscillator: its error follows the tolerance down to 1e-12, and the
// cost of a tighter tolerance shows its order (8) - well above rkf45's (5) on the same problem.
#include <boost/test/unit_test.hpp>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "common/linear_systems.hpp"
#include "flextrack/integrators/integrator.hpp"

using flextrack::IntegratorKind;
using flextrack::IntegratorOptions;
using flextrack::makeIntegrator;
using flextrack::testing::ConstantSystem;
using flextrack::testing::DampedSdof;

namespace {

struct Run {
  double error;  // max over the output times of max(|d - d_exact|, |v - v_exact|)
  long steps;
};

// The damped SDOF (wn = 2 pi, zeta = 0.05, d0 = 1, v0 = 0.5) to T = 5 s (5 periods), checked
// at 50 output times against the closed form. Every output time is a restart-free target of
// advanceTo (GSL lands on it exactly).
Run sdofRun(IntegratorKind kind, double tol) {
  const DampedSdof ex;
  ConstantSystem sys = ex.system();
  IntegratorOptions o;
  o.kind = kind;
  o.rtol = o.atol = tol;
  o.dt = 1e-3;
  auto integrator = makeIntegrator(o);
  integrator->initialize(sys, 0, Eigen::VectorXd::Constant(1, ex.d0), Eigen::VectorXd::Constant(1, ex.v0));
  double error = 0;
  for (int k = 1; k <= 50; ++k) {
    const double t = 0.1 * k;
    const auto status = integrator->advanceTo(t);
    BOOST_REQUIRE_MESSAGE(status.ok, status.message);
    error = std::max({error, std::abs(integrator->d()[0] - ex.d(t)), std::abs(integrator->v()[0] - ex.v(t))});
  }
  return {error, integrator->stats().steps};
}

// Observed order between two runs: error ~ steps^-p.
double order(const Run& coarse, const Run& fine) {
  return std::log(coarse.error / fine.error) / std::log(static_cast<double>(fine.steps) / coarse.steps);
}

}  // namespace

BOOST_AUTO_TEST_CASE(rk8pd_error_follows_the_tolerance) {
  // The same bound as rkf45's in integrator_adaptive_test ("(B) 100 tol": the local errors of
  // an oscillator's phase largely cancel): y-control keeps each local error below
  // tol (1 + |y|), |y| <= wn = 6.3, and 5 periods at ~10-40 steps a period. Down to 1e-12 the
  // round-off floor (steps x eps x |y| ~ 1e3 x 2.2e-16 x 6.3 ~ 1.4e-12) stays below 100 tol.
  std::vector<Run> runs;
  for (double tol : {1e-6, 1e-8, 1e-10, 1e-12}) {
    const Run r = sdofRun(IntegratorKind::RungeKutta8, tol);
    BOOST_TEST_MESSAGE("rk8pd tol " << tol << ": error " << r.error << ", " << r.steps << " steps");
    BOOST_TEST(r.error < 100 * tol, "tol " << tol << ": error " << r.error);
    runs.push_back(r);
  }
  // Tighter is better at every level from 1e-8 on (a method that ignored the tolerance would
  // fail here). At 1e-6 the 50 output times, 0.1 s apart, limit the steps more than the
  // tolerance does (measured: 53 steps, error 2.3e-8, about the 1e-8 run's 1.9e-8).
  for (std::size_t i = 2; i < runs.size(); ++i) {
    BOOST_TEST(runs[i].error < runs[i - 1].error / 10);
    BOOST_TEST(runs[i].steps > runs[i - 1].steps);
  }
}

BOOST_AUTO_TEST_CASE(rk8pd_is_high_order_and_rkf45_is_not) {
  // Global error ~ N^-p for a p-th order pair under local error control. Over tol 1e-8 ->
  // 1e-12 (where the tolerance, not the output spacing, sets the step) the observed p of rk8pd must exceed 6.5: 8 minus an allowance of 1.5 for the
  // pre-asymptotic regime and the integer step counts (a 5th-order method gives ~5, which
  // the second check measures on rkf45 so that the first cannot pass by construction).
  const double p8 = order(sdofRun(IntegratorKind::RungeKutta8, 1e-8), sdofRun(IntegratorKind::RungeKutta8, 1e-12));
  const double p5 = order(sdofRun(IntegratorKind::RungeKutta, 1e-8), sdofRun(IntegratorKind::RungeKutta, 1e-12));
  BOOST_TEST_MESSAGE("observed order: rk8pd " << p8 << ", rkf45 " << p5);
  BOOST_TEST(p8 > 6.5);
  BOOST_TEST(p5 < 6.5);
  // At a tight tolerance the high order pays: fewer steps than rkf45 for the same tol.
  BOOST_TEST(sdofRun(IntegratorKind::RungeKutta8, 1e-10).steps < sdofRun(IntegratorKind::RungeKutta, 1e-10).steps / 4);
}


namespace {
/// |R(i y)| of one GSL rk8pd step: y' = [0 w; -w 0] y over h = 1 (so y = w h), started from a
/// unit vector; the amplification is the stability function's modulus on the imaginary axis.
double rk8pdAmplification(double y) {
  auto rhs = [](double, const double u[], double du[], void* p) -> int {
    const double w = *static_cast<double*>(p);
    du[0] = w * u[1];
    du[1] = -w * u[0];
    return GSL_SUCCESS;
  };
  gsl_odeiv2_system sys{rhs, nullptr, 2, &y};
  gsl_odeiv2_step* s = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 2);
  double u[2] = {1, 0}, err[2];
  gsl_odeiv2_step_apply(s, 0, 1.0, u, err, nullptr, nullptr, &sys);
  gsl_odeiv2_step_free(s);
  return std::hypot(u[0], u[1]);
}
}  // namespace

// The stability limit the library's explicit-step guard uses for rk8pd (run_setup.cpp:
// h < 3.7 / omega_max), measured on GSL's own stepper rather than taken from a table. Up to
// y = 3.7 the amplification stays at 1 within 1e-7 per step (it peaks at 1 + 8.6e-8 near
// y = 1.35: the amplitude error of an 8th-order method at a coarse step, which the adaptive
// error control bounds, not an instability; from y = 1.55 to 3.7 it is below 1); at y = 3.8 it
// is 1 + 1.4e-3, so 3.7 is the limit and not an arbitrary safe number.
BOOST_AUTO_TEST_CASE(rk8pd_imaginary_axis_stability_limit_is_3_7) {
  for (double y = 0.05; y <= 3.7 + 1e-12; y += 0.05) BOOST_TEST(rk8pdAmplification(y) <= 1 + 1e-7, "y = " << y);
  for (double y = 1.55; y <= 3.7 + 1e-12; y += 0.05) BOOST_TEST(rk8pdAmplification(y) < 1.0, "y = " << y);
  BOOST_TEST(rk8pdAmplification(3.8) > 1 + 1e-3);
}
