// The exact integrator of uncoupled modes (IntegratorKind::ModalExact) on small diagonal
// systems: against closed forms, against GSL rk8pd at tight tolerances for a piecewise cubic
// load with kinks (steps of any length, from 1e-7 s to 0.3 s), and its refusals.
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/linear_systems.hpp"
#include "flextrack/integrators/integrator.hpp"
#include "flextrack/algorithm/evaluate.hpp"

using namespace flextrack;

namespace {

constexpr double kPi = std::numbers::pi;

/// Diagonal M = I, C = diag(2 zeta omega), K = diag(omega^2), a load given per time; the
/// matrices report version 0 (constant), or -1 when `versioned` is false.
class DiagonalSystem final : public SecondOrderSystem {
 public:
  DiagonalSystem(Eigen::VectorXd omega, Eigen::VectorXd zeta, std::function<void(double, Eigen::Ref<Eigen::VectorXd>)> load)
      : omega_(std::move(omega)), zeta_(std::move(zeta)), load_(std::move(load)) {}
  int size() const override { return static_cast<int>(omega_.size()); }
  void evaluate(double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C, Eigen::Ref<Eigen::MatrixXd> K,
                Eigen::Ref<Eigen::VectorXd> F) override {
    M.setIdentity();
    C = (2 * zeta_.cwiseProduct(omega_)).asDiagonal();
    K = omega_.cwiseAbs2().asDiagonal();
    if (coupled) C(0, 1) = C(1, 0) = 0.1;
    load_(t, F);
  }
  long evaluateVersioned(double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C,
                         Eigen::Ref<Eigen::MatrixXd> K, Eigen::Ref<Eigen::VectorXd> F, long held) override {
    if (!versioned) return SecondOrderSystem::evaluateVersioned(t, M, C, K, F, held);
    if (held == 0) load_(t, F);
    else evaluate(t, M, C, K, F);
    return 0;
  }
  bool versioned = true;
  bool coupled = false;

 private:
  Eigen::VectorXd omega_, zeta_;
  std::function<void(double, Eigen::Ref<Eigen::VectorXd>)> load_;
};

std::unique_ptr<Integrator> exactIntegrator(double dt) {
  IntegratorOptions o;
  o.kind = IntegratorKind::ModalExact;
  o.dt = dt;
  return makeIntegrator(o);
}

// A piecewise cubic load with kinks (and a jump at 0.4 s) at these times; mode i gets
// (i + 1) times it. The piece is the one that holds `within` (a time inside the interval being
// integrated: the one-sided limit at its ends, as the stepper's side at a switch point).
const std::vector<double> kKinks{0.13, 0.4, 0.77};
double pieceLoad(double t, double within) {
  int piece = 0;
  for (double k : kKinks) piece += within > k;
  const double x = t - (piece == 0 ? 0.0 : kKinks[piece - 1]);
  switch (piece) {
    case 0: return 3.0 + 40 * x - 200 * x * x + 900 * x * x * x;
    case 1: return 1.0 - 10 * x + 80 * x * x - 300 * x * x * x;
    case 2: return -2.0 + 5 * x + 30 * x * x;
    default: return 4.0 - 12 * x * x * x;
  }
}

}  // namespace

// Undamped SDOF under a ramp f = r t from rest: q = r/omega^2 (t - sin(omega t)/omega), exact;
// one step of 0.9 s (omega h = 11: the closed form) and 900 steps of 1 ms (omega h = 0.012: the
// series) both reach it to round-off, a few ulp of the largest term r t / omega^2.
BOOST_AUTO_TEST_CASE(ramp_closed_form) {
  const double omega = 4 * kPi, r = 7.0;
  for (double dt : {0.9, 1e-3}) {
    DiagonalSystem sys(Eigen::VectorXd::Constant(1, omega), Eigen::VectorXd::Zero(1),
                       [r](double t, Eigen::Ref<Eigen::VectorXd> F) { F(0) = r * t; });
    auto in = exactIntegrator(dt);
    in->initialize(sys, 0.0, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
    const StepStatus st = in->advanceTo(0.9);
    BOOST_REQUIRE_MESSAGE(st.ok, st.message);
    const double t = 0.9;
    const double q = r / (omega * omega) * (t - std::sin(omega * t) / omega);
    const double qd = r / (omega * omega) * (1 - std::cos(omega * t));
    const double scale = r * t / (omega * omega);
    BOOST_TEST_MESSAGE("dt " << dt << ": |q - exact| " << std::abs(in->d()(0) - q));
    BOOST_CHECK_LE(std::abs(in->d()(0) - q), 1e-13 * scale);
    BOOST_CHECK_LE(std::abs(in->v()(0) - qd), 1e-13 * scale * omega);
    BOOST_CHECK_EQUAL(in->stats().factorizations, 0);
  }
}

// Three modes (1, 7, 40 Hz; zeta 0.02, 0, 0.1) under the piecewise cubic load: the integrator
// advanced to the kinks and to a grid, with steps from 1e-7 s to 0.3 s, against GSL rk8pd at
// rtol = atol = 1e-13 on the same targets (rk8pd restarts at each target, so it never steps
// across a kink). rk8pd's global error at that tolerance is below 1e-11 of the response
// (integrator_rk8pd_test: the error follows the tolerance to 1e-12 within a factor 100).
BOOST_AUTO_TEST_CASE(piecewise_cubic_against_rk8pd) {
  const Eigen::Vector3d omega(2 * kPi, 14 * kPi, 80 * kPi), zeta(0.02, 0.0, 0.1);
  double within = 0;  // the middle of the interval being integrated
  auto load = [&within](double t, Eigen::Ref<Eigen::VectorXd> F) {
    for (int i = 0; i < 3; ++i) F(i) = (i + 1) * pieceLoad(t, within);
  };
  DiagonalSystem exact_sys(omega, zeta, load);
  testing::CallbackSystem ref_sys(3, [&](double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C,
                                         Eigen::Ref<Eigen::MatrixXd> K, Eigen::Ref<Eigen::VectorXd> F) {
    exact_sys.evaluate(t, M, C, K, F);
  });
  auto ex = exactIntegrator(0.3);
  IntegratorOptions ro;
  ro.kind = IntegratorKind::RungeKutta8;
  ro.rtol = ro.atol = 1e-13;
  ro.dt = 1e-4;
  auto rk = makeIntegrator(ro);
  const Eigen::Vector3d d0(0.01, -0.002, 0.0005), v0(0.0, 0.03, -0.1);
  ex->initialize(exact_sys, 0.0, d0, v0);
  rk->initialize(ref_sys, 0.0, d0, v0);
  std::vector<double> targets{1e-7, 2e-7, 0.05, 0.1};
  for (double k : kKinks) targets.insert(targets.end(), {k, k + 1e-7, k + 0.02});
  targets.insert(targets.end(), {1.0, 1.3});
  std::sort(targets.begin(), targets.end());
  double err = 0, scale = 0;
  for (double t : targets) {
    // The load of the piece ahead, read again by both at the start (a restart at a kink).
    within = 0.5 * (ex->t() + t);
    ex->reset(ex->d(), ex->v());
    rk->reset(rk->d(), rk->v());
    const StepStatus a = ex->advanceTo(t), b = rk->advanceTo(t);
    BOOST_REQUIRE_MESSAGE(a.ok && b.ok, a.message << b.message);
    err = std::max(err, (ex->d() - rk->d()).cwiseAbs().maxCoeff());
    scale = std::max(scale, rk->d().cwiseAbs().maxCoeff());
  }
  BOOST_TEST_MESSAGE("modal_exact vs rk8pd: max |d difference| " << err << " of " << scale);
  BOOST_CHECK_LE(err, 1e-11 * scale);
}

// A load that is not a cubic in t within a step (sin) fails the step with a message and
// leaves the state at the last good time.
BOOST_AUTO_TEST_CASE(non_cubic_load_fails_the_step) {
  DiagonalSystem sys(Eigen::VectorXd::Constant(1, 2 * kPi), Eigen::VectorXd::Constant(1, 0.01),
                     [](double t, Eigen::Ref<Eigen::VectorXd> F) { F(0) = std::sin(3 * t); });
  auto in = exactIntegrator(0.1);
  in->initialize(sys, 0.0, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  const StepStatus st = in->advanceTo(0.5);
  BOOST_CHECK(!st.ok);
  BOOST_TEST_MESSAGE(st.message);
  BOOST_CHECK(st.message.find("not a cubic polynomial") != std::string::npos);
  BOOST_CHECK_EQUAL(in->t(), 0.0);
  BOOST_CHECK_EQUAL(in->d()(0), 0.0);
}

// Matrices that change (no version), coupled modes, and overdamping are refused up front.
BOOST_AUTO_TEST_CASE(refuses_what_it_cannot_integrate) {
  auto zero = [](double, Eigen::Ref<Eigen::VectorXd> F) { F.setZero(); };
  const Eigen::Vector2d d0 = Eigen::Vector2d::Zero();
  {
    DiagonalSystem sys(Eigen::Vector2d(1, 2), Eigen::Vector2d(0.01, 0.01), zero);
    sys.versioned = false;
    BOOST_CHECK_THROW(exactIntegrator(0.1)->initialize(sys, 0, d0, d0), std::invalid_argument);
  }
  {
    DiagonalSystem sys(Eigen::Vector2d(1, 2), Eigen::Vector2d(0.01, 0.01), zero);
    sys.coupled = true;
    BOOST_CHECK_THROW(exactIntegrator(0.1)->initialize(sys, 0, d0, d0), std::invalid_argument);
  }
  {
    DiagonalSystem sys(Eigen::Vector2d(1, 2), Eigen::Vector2d(0.01, 1.0), zero);  // zeta = 1
    BOOST_CHECK_THROW(exactIntegrator(0.1)->initialize(sys, 0, d0, d0), std::invalid_argument);
  }
}
