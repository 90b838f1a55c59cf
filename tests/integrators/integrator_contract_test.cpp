// The Integrator contract (integrator.hpp) for every IntegratorKind: exact landing on output
// times, reset, determinism, a() from the equation of motion, failures as a status, option
// validation, misuse, and no allocation in the step.
#include <boost/test/unit_test.hpp>

#include <gsl/gsl_errno.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/linear_systems.hpp"
#include "flextrack/integrators/integrator.hpp"

using flextrack::Integrator;
using flextrack::IntegratorKind;
using flextrack::IntegratorOptions;
using flextrack::makeIntegrator;
using flextrack::testing::CallbackSystem;
using flextrack::testing::ConstantSystem;
using flextrack::testing::DampedSdof;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One options set per kind (and both generalized-alpha forms), moderate accuracy.
std::vector<IntegratorOptions> allKinds() {
  std::vector<IntegratorOptions> out;
  IntegratorOptions o;
  o.dt = 1e-2;
  o.kind = IntegratorKind::GeneralizedAlpha;
  o.rho_inf = 0.6;
  out.push_back(o);
  o.alpha_acceleration_form = true;
  out.push_back(o);
  o.alpha_acceleration_form = false;
  o.kind = IntegratorKind::Newmark;
  out.push_back(o);
  o.kind = IntegratorKind::RungeKutta;
  o.rtol = o.atol = 1e-9;
  out.push_back(o);
  o.kind = IntegratorKind::RungeKutta8;
  out.push_back(o);
  o.kind = IntegratorKind::Bdf;
  out.push_back(o);
  o.kind = IntegratorKind::Gauss;
  o.stages = 3;
  out.push_back(o);
  o.kind = IntegratorKind::Radau;
  out.push_back(o);
  return out;
}

/// A 2-DOF time-varying system with non-symmetric C (gyroscopic part), forcing and varying M.
CallbackSystem twoDofTimeVarying() {
  return CallbackSystem(2, [](double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C,
                              Eigen::Ref<Eigen::MatrixXd> K, Eigen::Ref<Eigen::VectorXd> F) {
    M << 2 + 0.5 * std::sin(t), 0.3, 0.3, 1.0;
    C << 0.1, 0.4, -0.4, 0.2;
    K << 40 * (1 + 0.3 * std::cos(2 * t)), -10, -10, 25;
    F << std::sin(3 * t), 0.5;
  });
}

std::string name(const IntegratorOptions& o) { return makeIntegrator(o)->describe(); }

}  // namespace

BOOST_AUTO_TEST_CASE(advance_lands_exactly_on_each_target) {
  for (const IntegratorOptions& o : allKinds()) {
    CallbackSystem sys = twoDofTimeVarying();
    auto integrator = makeIntegrator(o);
    integrator->initialize(sys, 0, Eigen::Vector2d(0.01, 0), Eigen::Vector2d(0, 0.1));
    for (double target : {0.1, 0.25, 0.3, 1.0 / 3, 0.7, 1.0}) {
      const auto status = integrator->advanceTo(target);
      BOOST_TEST_INFO(name(o) << " target " << target);
      BOOST_REQUIRE_MESSAGE(status.ok, status.message);
      BOOST_TEST(integrator->t() == target);  // bitwise: the last step ends on the target
    }
  }
}

BOOST_AUTO_TEST_CASE(fixed_step_merges_a_sub_ulp_remainder_instead_of_a_sliver_step) {
  // 0.1 + 0.1 + 0.1 = 0.30000000000000004 > 0.3 and 0.3 / 0.1 = 2.9999999999999996: either way
  // a naive loop takes a 4th sliver step or a short 3rd one; the contract is 3 steps of ~dt.
  ConstantSystem sys = DampedSdof{}.system();
  for (IntegratorKind kind : {IntegratorKind::GeneralizedAlpha, IntegratorKind::Newmark}) {
    IntegratorOptions o;
    o.kind = kind;
    o.dt = 0.1;
    auto integrator = makeIntegrator(o);
    integrator->initialize(sys, 0, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
    BOOST_REQUIRE(integrator->advanceTo(0.3).ok);
    BOOST_TEST(integrator->stats().steps == 3);
    BOOST_REQUIRE(integrator->advanceTo(0.55).ok);  // 2 full steps and one of 0.05
    BOOST_TEST(integrator->stats().steps == 6);
    BOOST_TEST(integrator->stats().evaluations >= 7);  // initialize + 1 per step at least
    // 100 steps of 0.01 to t = 1: accumulated sums of dt drift, k dt from the start does not.
    o.dt = 0.01;
    auto fine = makeIntegrator(o);
    fine->initialize(sys, 0, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
    for (int k = 1; k <= 10; ++k) BOOST_REQUIRE(fine->advanceTo(10 * k).ok);
    BOOST_TEST(fine->stats().steps == 10000);
  }
}

BOOST_AUTO_TEST_CASE(repeated_runs_are_identical) {
  for (const IntegratorOptions& o : allKinds()) {
    std::vector<Eigen::VectorXd> runs;
    std::vector<long> evaluations;
    for (int run = 0; run < 2; ++run) {
      CallbackSystem sys = twoDofTimeVarying();
      auto integrator = makeIntegrator(o);
      integrator->initialize(sys, 0, Eigen::Vector2d(0.01, 0), Eigen::Vector2d(0, 0.1));
      BOOST_REQUIRE(integrator->advanceTo(0.5).ok);
      BOOST_REQUIRE(integrator->advanceTo(1.5).ok);
      Eigen::VectorXd x(6);
      x << integrator->d(), integrator->v(), integrator->a();
      runs.push_back(x);
      evaluations.push_back(integrator->stats().evaluations);
    }
    BOOST_TEST_INFO(name(o));
    BOOST_TEST((runs[0].array() == runs[1].array()).all());  // bitwise, no tolerance
    BOOST_TEST(evaluations[0] == evaluations[1]);
  }
}

BOOST_AUTO_TEST_CASE(reset_restarts_from_the_new_state_like_a_fresh_integrator) {
  // After reset(d, v) at t1 the run must be the one a new integrator initialized at t1 with
  // (d, v) makes: both start from the same state with the same (restarted) method history,
  // so the results agree bitwise.
  for (const IntegratorOptions& o : allKinds()) {
    CallbackSystem sys = twoDofTimeVarying();
    auto integrator = makeIntegrator(o);
    integrator->initialize(sys, 0, Eigen::Vector2d(0.01, 0), Eigen::Vector2d(0, 0.1));
    BOOST_REQUIRE(integrator->advanceTo(0.4).ok);
    const Eigen::Vector2d d1(-0.02, 0.03), v1(0.5, -0.25);  // an "impulse"
    integrator->reset(d1, v1);
    BOOST_TEST(integrator->t() == 0.4);
    BOOST_TEST((integrator->d().array() == d1.array()).all());
    BOOST_TEST((integrator->v().array() == v1.array()).all());
    BOOST_REQUIRE(integrator->advanceTo(1.0).ok);

    CallbackSystem sys2 = twoDofTimeVarying();
    auto fresh = makeIntegrator(o);
    fresh->initialize(sys2, 0.4, d1, v1);
    BOOST_REQUIRE(fresh->advanceTo(1.0).ok);
    BOOST_TEST_INFO(name(o));
    BOOST_TEST((integrator->d().array() == fresh->d().array()).all());
    BOOST_TEST((integrator->v().array() == fresh->v().array()).all());
  }
}

BOOST_AUTO_TEST_CASE(acceleration_satisfies_the_equation_of_motion) {
  // a() must be M^-1 (F - C v - K d) at t(), not the algorithmic acceleration (which differs
  // by O(h) when alpha_m != alpha_f). Computed here with a separate LU of M; the residual of
  // a backward-stable solve is ~ n u ||M|| ||a|| + u (||C v|| + ||K d|| + ||F||), about
  // 1e-15 relative to the largest term. Bound 1e-12 relative to the sum of term norms.
  // Radau IIA's a() after a step is its last stage's acceleration (stiffly accurate: the stage
  // equation is the equation of motion at the step's end), which the stage iteration solves to
  // its stopping test only: it accepts a last change with h |dA|_max <= 1e-11 v_ref (the
  // stagnation floor; v_ref >= the largest |v| of the step ends, taken here), so M (a - a_ref)
  // is off by at most |M| sqrt(n) 1e-11 v_max / h more.
  for (const IntegratorOptions& o : allKinds()) {
    CallbackSystem sys = twoDofTimeVarying();
    auto integrator = makeIntegrator(o);
    integrator->initialize(sys, 0, Eigen::Vector2d(0.01, 0), Eigen::Vector2d(0, 0.1));
    double v_max = 0.1;
    for (double target : {0.0, 0.37, 1.2}) {
      if (target > 0) BOOST_REQUIRE(integrator->advanceTo(target).ok);
      v_max = std::max(v_max, integrator->v().cwiseAbs().maxCoeff());
      Eigen::MatrixXd M(2, 2), C(2, 2), K(2, 2);
      Eigen::VectorXd F(2);
      sys.evaluate(integrator->t(), M, C, K, F);
      const Eigen::VectorXd a_ref = M.partialPivLu().solve(F - C * integrator->v() - K * integrator->d());
      const double scale = (C * integrator->v()).norm() + (K * integrator->d()).norm() + F.norm();
      BOOST_TEST_INFO(name(o) << " t=" << integrator->t());
      const bool stage = o.kind == IntegratorKind::Radau && target > 0;
      const double iteration = stage ? M.norm() * std::sqrt(2.0) * 1e-11 * v_max / o.dt : 0.0;
      BOOST_TEST((M * (integrator->a() - a_ref)).norm() <= 1e-12 * scale + iteration);
    }
  }
}

BOOST_AUTO_TEST_CASE(non_finite_system_is_a_status_and_the_state_stays_good) {
  // F becomes NaN after t = 0.5: the step that reaches past it fails, the state stays at the
  // last good step (t <= 0.5), finite, with a() finite.
  for (const IntegratorOptions& o : allKinds()) {
    CallbackSystem sys(1, [](double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C,
                             Eigen::Ref<Eigen::MatrixXd> K, Eigen::Ref<Eigen::VectorXd> F) {
      M(0, 0) = 1;
      C(0, 0) = 0.1;
      K(0, 0) = 10;
      F(0) = t > 0.5 ? kNaN : 1.0;
    });
    auto integrator = makeIntegrator(o);
    integrator->initialize(sys, 0, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
    const auto status = integrator->advanceTo(1.0);
    BOOST_TEST_INFO(name(o) << ": " << status.message);
    BOOST_TEST(!status.ok);
    BOOST_TEST(integrator->t() <= 0.5);
    BOOST_TEST(integrator->t() > 0.3);  // it did advance up to the trouble
    BOOST_TEST(integrator->d().allFinite());
    BOOST_TEST(integrator->v().allFinite());
    BOOST_TEST(integrator->a().allFinite());
    BOOST_TEST(status.message.find("t=") != std::string::npos);
    if (o.kind == IntegratorKind::GeneralizedAlpha || o.kind == IntegratorKind::Newmark ||
        o.kind == IntegratorKind::Gauss || o.kind == IntegratorKind::Radau) {
      BOOST_TEST(status.message.find("non-finite state") != std::string::npos);
    } else {
      BOOST_TEST(status.message.find(gsl_strerror(GSL_EBADFUNC)) != std::string::npos);
    }
  }
}

BOOST_AUTO_TEST_CASE(adaptive_max_steps_is_a_status_not_an_abort) {
  for (IntegratorKind kind : {IntegratorKind::RungeKutta, IntegratorKind::RungeKutta8, IntegratorKind::Bdf}) {
    IntegratorOptions o;
    o.kind = kind;
    o.dt = 1e-3;
    o.max_steps = 10;
    ConstantSystem sys = DampedSdof{}.system();
    auto integrator = makeIntegrator(o);
    integrator->initialize(sys, 0, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
    const auto status = integrator->advanceTo(100.0);
    BOOST_TEST_INFO(status.message);
    BOOST_TEST(!status.ok);
    BOOST_TEST(status.message.find(gsl_strerror(GSL_EMAXITER)) != std::string::npos);
    BOOST_TEST(status.message.find("max_steps=10") != std::string::npos);
    BOOST_TEST(integrator->t() > 0);
    BOOST_TEST(integrator->t() < 100);
    BOOST_TEST(integrator->stats().steps == 10);
    BOOST_TEST(integrator->d().allFinite());
    // The integrator stays usable: an advance from the good state that fits in max_steps
    // succeeds (1e-6 s: below the last step size, so msbdf, restarted at order 1, needs only
    // a few steps).
    const double t_good = integrator->t();
    const auto again = integrator->advanceTo(t_good + 1e-6);
    BOOST_TEST_INFO(again.message);
    BOOST_TEST(again.ok);
    BOOST_TEST(integrator->t() == t_good + 1e-6);
  }
}

BOOST_AUTO_TEST_CASE(options_are_validated_with_the_field_in_the_message) {
  auto expectThrow = [](IntegratorOptions o, const std::string& field) {
    try {
      makeIntegrator(o);
      BOOST_ERROR("no exception for bad " << field);
    } catch (const std::invalid_argument& e) {
      BOOST_TEST_INFO(e.what());
      BOOST_TEST(std::string(e.what()).find(field) != std::string::npos);
    }
  };
  IntegratorOptions o;
  for (double dt : {0.0, -1e-3, kNaN, std::numeric_limits<double>::infinity()}) {
    o = {};
    o.dt = dt;
    expectThrow(o, "dt");
  }
  for (double rho : {-0.1, 1.1, kNaN}) {
    o = {};
    o.rho_inf = rho;
    expectThrow(o, "rho_inf");
  }
  o = {};
  o.kind = IntegratorKind::Newmark;
  o.gamma = 0.4;
  expectThrow(o, "gamma");
  o.gamma = 0.5;
  o.beta = -0.1;
  expectThrow(o, "beta");
  o.beta = 0.6;
  expectThrow(o, "beta");
  for (IntegratorKind kind : {IntegratorKind::RungeKutta, IntegratorKind::RungeKutta8, IntegratorKind::Bdf}) {
    o = {};
    o.kind = kind;
    o.rtol = 0;
    expectThrow(o, "rtol");
    o.rtol = 1e-6;
    o.atol = -1;
    expectThrow(o, "atol");
    o.atol = 1e-9;
    o.max_steps = 0;
    expectThrow(o, "max_steps");
  }
  // Newmark does not look at rho_inf, generalized-alpha not at beta/gamma.
  o = {};
  o.kind = IntegratorKind::Newmark;
  o.rho_inf = 5;
  BOOST_CHECK_NO_THROW(makeIntegrator(o));
}

BOOST_AUTO_TEST_CASE(misuse_throws) {
  for (const IntegratorOptions& o : allKinds()) {
    auto integrator = makeIntegrator(o);
    BOOST_CHECK_THROW(integrator->advanceTo(1.0), std::logic_error);
    ConstantSystem sys = DampedSdof{}.system();
    BOOST_CHECK_THROW(integrator->initialize(sys, 0, Eigen::VectorXd::Ones(2), Eigen::VectorXd::Zero(1)),
                      std::invalid_argument);
    BOOST_CHECK_THROW(integrator->initialize(sys, 0, Eigen::VectorXd::Constant(1, kNaN),
                                             Eigen::VectorXd::Zero(1)),
                      std::invalid_argument);
    integrator->initialize(sys, 1.0, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
    BOOST_CHECK_THROW(integrator->advanceTo(0.5), std::invalid_argument);
    BOOST_CHECK_THROW(integrator->advanceTo(kNaN), std::invalid_argument);
    BOOST_CHECK_THROW(integrator->reset(Eigen::VectorXd::Ones(3), Eigen::VectorXd::Zero(1)),
                      std::invalid_argument);
    BOOST_TEST(integrator->advanceTo(1.0).ok);  // t_target == t(): nothing to do
    BOOST_TEST(integrator->t() == 1.0);
    // A singular M at the start cannot give an initial acceleration.
    ConstantSystem singular(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1),
                            Eigen::MatrixXd::Ones(1, 1), Eigen::VectorXd::Zero(1));
    BOOST_CHECK_THROW(integrator->initialize(singular, 0, Eigen::VectorXd::Ones(1),
                                             Eigen::VectorXd::Zero(1)),
                      std::invalid_argument);
  }
}

BOOST_AUTO_TEST_CASE(describe_names_the_method_and_its_parameters) {
  IntegratorOptions o;
  o.rho_inf = 0.9;
  BOOST_TEST(makeIntegrator(o)->describe().find("generalized-alpha rho_inf=0.9") == 0u);
  o.kind = IntegratorKind::Newmark;
  BOOST_TEST(makeIntegrator(o)->describe().find("Newmark beta=0.25 gamma=0.5") == 0u);
  o.kind = IntegratorKind::RungeKutta;
  BOOST_TEST(makeIntegrator(o)->describe().find("rkf45") != std::string::npos);
  o.kind = IntegratorKind::Bdf;
  BOOST_TEST(makeIntegrator(o)->describe().find("msbdf") != std::string::npos);
  o.kind = IntegratorKind::RungeKutta8;
  BOOST_TEST(makeIntegrator(o)->describe().find("rk8pd") != std::string::npos);
}

#ifdef EIGEN_RUNTIME_NO_MALLOC
BOOST_AUTO_TEST_CASE(steps_do_not_allocate) {
  // Only meaningful when the library is built with EIGEN_RUNTIME_NO_MALLOC too
  // (-DFLEXTRACK_NO_MALLOC_CHECK=ON): then any Eigen allocation inside advanceTo asserts.
  for (const IntegratorOptions& o : allKinds()) {
    CallbackSystem sys = twoDofTimeVarying();
    auto integrator = makeIntegrator(o);
    integrator->initialize(sys, 0, Eigen::Vector2d(0.01, 0), Eigen::Vector2d(0, 0.1));
    BOOST_REQUIRE(integrator->advanceTo(0.05).ok);  // first calls may size GSL internals
    Eigen::internal::set_is_malloc_allowed(false);
    const bool ok = integrator->advanceTo(0.5).ok;
    Eigen::internal::set_is_malloc_allowed(true);
    BOOST_TEST_INFO(name(o));
    BOOST_TEST(ok);
  }
}
#endif
