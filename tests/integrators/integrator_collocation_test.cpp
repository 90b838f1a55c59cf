// The collocation Runge-Kutta integrators (IntegratorKind::Gauss, IntegratorKind::Radau):
// their tableaux against Hairer & Wanner's tables and the order conditions, the order of
// convergence on a manufactured closed form with time-varying M, C, K and F, unconditional
// stability (omega h = 1e4), and a stiff two-mode system whose slow mode stays accurate at a
// step far beyond the fast mode's explicit stability limit.
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "integrators/collocation_tableau.hpp"
#include "linalg/woodbury.hpp"
#include "common/linear_systems.hpp"
#include "common/run_columns.hpp"
#include "flextrack/integrators/integrator.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using flextrack::IntegratorKind;
using flextrack::IntegratorOptions;
using flextrack::makeIntegrator;
using flextrack::detail::CollocationFamily;
using flextrack::detail::CollocationTableau;
using flextrack::detail::makeCollocationTableau;
using flextrack::testing::CallbackSystem;
using flextrack::testing::ConstantSystem;

namespace {

// The tableaux are computed in long double and rounded: every entry is within an ulp or two of
// the exact value (entries <= 1 in magnitude, so 1e-15 absolute is ~5 ulps).
constexpr double kTableTol = 1e-15;

void checkTable(const CollocationTableau& t, const std::vector<double>& c, const std::vector<std::vector<double>>& a,
                const std::vector<double>& b) {
  const int s = t.s;
  for (int i = 0; i < s; ++i) {
    BOOST_TEST(std::abs(t.c[i] - c[i]) < kTableTol, "c" << i << ": " << t.c[i] << " vs " << c[i]);
    BOOST_TEST(std::abs(t.b[i] - b[i]) < kTableTol, "b" << i << ": " << t.b[i] << " vs " << b[i]);
    for (int j = 0; j < s; ++j)
      BOOST_TEST(std::abs(t.a(i, j) - a[i][j]) < kTableTol, "a" << i << j << ": " << t.a(i, j) << " vs " << a[i][j]);
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(tableaux_match_hairer_wanner) {
  const double r3 = std::sqrt(3.0), r15 = std::sqrt(15.0), r6 = std::sqrt(6.0);
  // Gauss order 4 and 6 (Hairer & Wanner II, Table 5.1 and 5.2).
  checkTable(makeCollocationTableau(CollocationFamily::Gauss, 2), {0.5 - r3 / 6, 0.5 + r3 / 6},
             {{0.25, 0.25 - r3 / 6}, {0.25 + r3 / 6, 0.25}}, {0.5, 0.5});
  checkTable(makeCollocationTableau(CollocationFamily::Gauss, 3), {0.5 - r15 / 10, 0.5, 0.5 + r15 / 10},
             {{5.0 / 36, 2.0 / 9 - r15 / 15, 5.0 / 36 - r15 / 30},
              {5.0 / 36 + r15 / 24, 2.0 / 9, 5.0 / 36 - r15 / 24},
              {5.0 / 36 + r15 / 30, 2.0 / 9 + r15 / 15, 5.0 / 36}},
             {5.0 / 18, 4.0 / 9, 5.0 / 18});
  // Radau IIA order 3 and 5 (Table 5.5 and 5.6).
  checkTable(makeCollocationTableau(CollocationFamily::Radau, 2), {1.0 / 3, 1.0}, {{5.0 / 12, -1.0 / 12}, {0.75, 0.25}},
             {0.75, 0.25});
  checkTable(makeCollocationTableau(CollocationFamily::Radau, 3), {(4 - r6) / 10, (4 + r6) / 10, 1.0},
             {{(88 - 7 * r6) / 360, (296 - 169 * r6) / 1800, (-2 + 3 * r6) / 225},
              {(296 + 169 * r6) / 1800, (88 + 7 * r6) / 360, (-2 - 3 * r6) / 225},
              {(16 - r6) / 36, (16 + r6) / 36, 1.0 / 9}},
             {(16 - r6) / 36, (16 + r6) / 36, 1.0 / 9});
  // Backward Euler and the midpoint rule.
  checkTable(makeCollocationTableau(CollocationFamily::Radau, 1), {1.0}, {{1.0}}, {1.0});
  checkTable(makeCollocationTableau(CollocationFamily::Gauss, 1), {0.5}, {{0.5}}, {1.0});
}

BOOST_AUTO_TEST_CASE(tableaux_satisfy_the_order_conditions_up_to_five_stages) {
  // B(p): sum_j b_j c_j^(k-1) = 1/k for k <= p (p = 2s Gauss, 2s - 1 Radau), and C(s):
  // sum_j a_ij c_j^(k-1) = c_i^k / k for k <= s. Sums of s <= 5 terms of size <= 1, each
  // rounded: within 1e-14. And the decomposition: T diag(lambda) T^-1 = a to 1e-13 (T from
  // an eigen-solver, its condition number for these tableaux is below 100).
  for (CollocationFamily f : {CollocationFamily::Gauss, CollocationFamily::Radau})
    for (int s = 1; s <= 5; ++s) {
      const CollocationTableau t = makeCollocationTableau(f, s);
      for (int k = 1; k <= t.order(); ++k) {
        double sum = 0;
        for (int j = 0; j < s; ++j) sum += t.b[j] * std::pow(t.c[j], k - 1);
        BOOST_TEST(std::abs(sum - 1.0 / k) < 1e-14, "s=" << s << " B(" << k << "): " << sum);
      }
      for (int k = 1; k <= s; ++k)
        for (int i = 0; i < s; ++i) {
          double sum = 0;
          for (int j = 0; j < s; ++j) sum += t.a(i, j) * std::pow(t.c[j], k - 1);
          BOOST_TEST(std::abs(sum - std::pow(t.c[i], k) / k) < 1e-14, "s=" << s << " C(" << k << ") row " << i);
        }
      // One beyond: B(p + 1) fails (the order is exactly p).
      double sum = 0;
      for (int j = 0; j < s; ++j) sum += t.b[j] * std::pow(t.c[j], t.order());
      BOOST_TEST(std::abs(sum - 1.0 / (t.order() + 1)) > 1e-6);
      const Eigen::MatrixXcd back = t.T * t.lambda.asDiagonal() * t.Tinv;
      BOOST_TEST((back - t.a.cast<std::complex<double>>()).norm() < 1e-13);
      // One real eigenvalue when s is odd, the rest in conjugate pairs: (s + 1) / 2 systems.
      BOOST_TEST(static_cast<int>(t.solved.size()) == (s + 1) / 2);
    }
}

namespace {

// A manufactured closed form: the 2-DOF system with
//   M(t) = [[1 + 0.3 sin t, 0.2], [0.2, 1]], C(t) = [[0.1, 0.05 t], [0, 0.2]],
//   K(t) = [[9 + cos t, -1], [-1, 4]],
// and F(t) = M d'' + C d' + K d for the exact motion
//   d1 = exp(-t/2) cos 3t + 0.3 sin^2 t,   d2 = sin 2t - 0.5 t,
// so that the exact solution is known whatever the integrator (the coefficients vary with t,
// M included).
struct Manufactured {
  static Eigen::Vector2d d(double t) {
    return {std::exp(-t / 2) * std::cos(3 * t) + 0.3 * std::sin(t) * std::sin(t), std::sin(2 * t) - 0.5 * t};
  }
  static Eigen::Vector2d v(double t) {
    const double e = std::exp(-t / 2);
    return {e * (-0.5 * std::cos(3 * t) - 3 * std::sin(3 * t)) + 0.3 * std::sin(2 * t), 2 * std::cos(2 * t) - 0.5};
  }
  static Eigen::Vector2d a(double t) {
    const double e = std::exp(-t / 2);
    // d/dt of e (-0.5 cos 3t - 3 sin 3t) = e (0.25 cos 3t + 1.5 sin 3t + 1.5 sin 3t - 9 cos 3t)
    return {e * (-8.75 * std::cos(3 * t) + 3 * std::sin(3 * t)) + 0.6 * std::cos(2 * t), -4 * std::sin(2 * t)};
  }
  static void fill(double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C, Eigen::Ref<Eigen::MatrixXd> K,
                   Eigen::Ref<Eigen::VectorXd> F) {
    M << 1 + 0.3 * std::sin(t), 0.2, 0.2, 1;
    C << 0.1, 0.05 * t, 0, 0.2;
    K << 9 + std::cos(t), -1, -1, 4;
    F = M * a(t) + C * v(t) + K * d(t);
  }
};

// Max error of d and v over the ten output times 0.2, 0.4, ..., 2 with step dt.
double manufacturedError(IntegratorKind kind, int stages, double dt) {
  CallbackSystem sys(2, Manufactured::fill);
  IntegratorOptions o;
  o.kind = kind;
  o.stages = stages;
  o.dt = dt;
  auto integ = makeIntegrator(o);
  integ->initialize(sys, 0, Manufactured::d(0), Manufactured::v(0));
  double err = 0;
  for (int k = 1; k <= 10; ++k) {
    const double t = 0.2 * k;
    const auto st = integ->advanceTo(t);
    BOOST_REQUIRE_MESSAGE(st.ok, st.message);
    err = std::max({err, (integ->d() - Manufactured::d(t)).cwiseAbs().maxCoeff(),
                    (integ->v() - Manufactured::v(t)).cwiseAbs().maxCoeff()});
    // a() is the equation of motion's acceleration at t: exact given d, v, so it is off by the
    // state's error times |M^-1 [C K]| (<= 15 here).
    BOOST_TEST((integ->a() - Manufactured::a(t)).cwiseAbs().maxCoeff() <= 15 * err + 1e-12);
  }
  return err;
}

}  // namespace

BOOST_AUTO_TEST_CASE(order_of_convergence_with_time_varying_coefficients) {
  // Error ratios between dt and dt/2 approach 2^p, p = 2s (Gauss) or 2s - 1 (Radau IIA), at the
  // output times (superconvergence of collocation at the step ends, also for time-varying
  // coefficients: the method is a Runge-Kutta method of that order for any smooth ODE). The
  // steps are chosen so that the finest error is 1e-7..1e-12, above round-off (~1e-15 here) and
  // where the next term of the error expansion (relative size O(h) ~ 0.05) shifts the observed
  // order by at most log2(1 + 2 x 0.05) ~ 0.15: the measured order must be within 0.3 of p.
  struct Case {
    IntegratorKind kind;
    int s;
    double dt;
  };
  for (const Case& c : {Case{IntegratorKind::Gauss, 1, 0.01}, Case{IntegratorKind::Gauss, 2, 0.05},
                        Case{IntegratorKind::Gauss, 3, 0.1}, Case{IntegratorKind::Radau, 1, 0.005},
                        Case{IntegratorKind::Radau, 2, 0.02}, Case{IntegratorKind::Radau, 3, 0.05}}) {
    const int p = c.kind == IntegratorKind::Gauss ? 2 * c.s : 2 * c.s - 1;
    const double e1 = manufacturedError(c.kind, c.s, c.dt), e2 = manufacturedError(c.kind, c.s, c.dt / 2);
    const double observed = std::log2(e1 / e2);
    BOOST_TEST_MESSAGE((c.kind == IntegratorKind::Gauss ? "gauss" : "radau")
                       << " s=" << c.s << ": error " << e1 << " at dt " << c.dt << ", " << e2 << " at dt/2, order "
                       << observed);
    BOOST_TEST(std::abs(observed - p) < 0.3, "s=" << c.s << ": observed order " << observed << ", expected " << p);
    BOOST_TEST(e2 > 1e-13);  // still above round-off: the ratio measures truncation
  }
}

BOOST_AUTO_TEST_CASE(unconditionally_stable_at_omega_h_1e4) {
  // Undamped oscillator omega = 1e4 with h = 1 (omega h = 1e4), 50 steps. Gauss: |R(i y)| = 1,
  // so the energy (omega^2 d^2 + v^2) / 2 is kept to round-off: the stage solve has relative
  // error ~ eps times the condition of T (< 100), 50 steps: 1e-11 bounds it. Radau IIA s = 3:
  // R(z) = (1 + 2z/5 + z^2/20) / (1 - 3z/5 + 3z^2/20 - z^3/60) -> 3 / z, so |R(1e4 i)| ~ 3e-4 per
  // step: after one step the amplitude is below 1e-3 of the start.
  const double w = 1e4;
  Eigen::MatrixXd M(1, 1), C(1, 1), K(1, 1);
  M << 1;
  C << 0;
  K << w * w;
  for (IntegratorKind kind : {IntegratorKind::Gauss, IntegratorKind::Radau}) {
    ConstantSystem sys(M, C, K, Eigen::VectorXd::Zero(1));
    IntegratorOptions o;
    o.kind = kind;
    o.stages = 3;
    o.dt = 1.0;
    auto integ = makeIntegrator(o);
    integ->initialize(sys, 0, Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Zero(1));
    const double e0 = 0.5 * w * w;
    auto energy = [&] { return 0.5 * (w * w * integ->d()[0] * integ->d()[0] + integ->v()[0] * integ->v()[0]); };
    BOOST_REQUIRE(integ->advanceTo(1.0).ok);
    if (kind == IntegratorKind::Radau) BOOST_TEST(std::sqrt(energy() / e0) < 1e-3);
    for (int k = 2; k <= 50; ++k) {
      BOOST_REQUIRE(integ->advanceTo(k).ok);
      if (kind == IntegratorKind::Gauss) BOOST_TEST(std::abs(energy() / e0 - 1) < 1e-11, "step " << k);
      else BOOST_TEST(energy() <= e0);
    }
  }
}

BOOST_AUTO_TEST_CASE(stiff_two_mode_system_keeps_the_slow_mode_accurate) {
  // Two uncoupled modes omega = 1 and 1e5 (the spread of the 40-element beam's modes), forced
  // by F1 = cos(2t) on the slow one, from rest; h = 0.05, so omega_fast h = 5e3, 1400 times
  // rk8pd's stability limit. The slow mode's closed form (undamped, forced):
  // d1 = (cos t - cos 2t) / 3. Gauss s = 3, 40 steps to t = 2: error ~ t (wh)^6 / 1e5 (the
  // (3,3) Pade phase error per step), < 1e-9 for w = 2; bound 1e-8. The fast mode, never
  // excited, stays at zero to round-off.
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(2, 2), C = Eigen::MatrixXd::Zero(2, 2), K(2, 2);
  K << 1, 0, 0, 1e10;
  CallbackSystem sys(2, [&](double t, Eigen::Ref<Eigen::MatrixXd> m, Eigen::Ref<Eigen::MatrixXd> c,
                            Eigen::Ref<Eigen::MatrixXd> k, Eigen::Ref<Eigen::VectorXd> f) {
    m = M;
    c = C;
    k = K;
    f << std::cos(2 * t), 0;
  });
  IntegratorOptions o;
  o.kind = IntegratorKind::Gauss;
  o.stages = 3;
  o.dt = 0.05;
  auto integ = makeIntegrator(o);
  integ->initialize(sys, 0, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2));
  BOOST_REQUIRE(integ->advanceTo(2.0).ok);
  BOOST_TEST(std::abs(integ->d()[0] - (std::cos(2.0) - std::cos(4.0)) / 3) < 1e-8);
  BOOST_TEST(std::abs(integ->d()[1]) < 1e-15);
  BOOST_TEST(integ->stats().steps == 40);
  // Constant matrices and one step size: factorized once (one real + one complex LU), plus the
  // LDLT of M at the start and after the advance (a()).
  BOOST_TEST(integ->stats().factorizations == 4);
}

BOOST_AUTO_TEST_CASE(bad_stage_counts_are_refused) {
  for (int s : {0, 6}) {
    IntegratorOptions o;
    o.kind = IntegratorKind::Gauss;
    o.stages = s;
    BOOST_CHECK_THROW(makeIntegrator(o), std::invalid_argument);
  }
  IntegratorOptions o;
  o.kind = IntegratorKind::Radau;
  o.stages = 3;
  o.dt = 0.01;
  BOOST_TEST(makeIntegrator(o)->describe() == "Radau IIA collocation s=3 (order 5, L-stable) dt=0.01");
}

// ---- the reduced model of example 1 with every mode kept --------------------------------
namespace {

// Example 1 (alpha 0.5, mu 0.5, gamma 0.1: two wheels with inertia, M(s) moving) on a
// 12-element mesh with all 36 modes kept (top frequency 1.8e4 rad/s), run with `integrator`.
flextrack::RunResult example1AllModes(const nlohmann::json& integrator, bool low_rank = true) {
  const std::string path = std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/example1_alpha0.5_mu0.5_gamma0.1.json";
  std::ifstream in(path);
  nlohmann::json j = nlohmann::json::parse(in);
  j["structure"]["elements"] = 12;
  j["structure"]["modes"] = 36;
  j["integrator"] = integrator;
  j["output"]["energy"] = false;
  flextrack::Scene scene = flextrack::parseScene(j.dump(), path);
  scene.run.integrator.low_rank = low_rank;
  const flextrack::ReducedModel model(scene.model);
  flextrack::RunResult r = flextrack::simulate(model, scene.run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  return r;
}

// max_t |w - w_ref| / max_t |w_ref| of the midspan deflection.
double midspanError(const flextrack::RunResult& x, const flextrack::RunResult& ref) {
  const int cx = flextrack::column(x, "midspan"), cr = flextrack::column(ref, "midspan");
  BOOST_REQUIRE(x.rows.size() == ref.rows.size());
  double e = 0, peak = 0;
  for (std::size_t i = 0; i < ref.rows.size(); ++i) {
    e = std::max(e, std::abs(x.rows[i][cx] - ref.rows[i][cr]));
    peak = std::max(peak, std::abs(ref.rows[i][cr]));
  }
  return e / peak;
}

}  // namespace

BOOST_AUTO_TEST_CASE(all_modes_example1_crossing_agrees_with_rk8pd) {
  // Reference: rk8pd at tol 1e-13 (explicit, its step at the stability limit 3.7 / omega_max of
  // the top mode, 1.8e4 rad/s: every mode resolved; at tol 1e-11 the differences below change
  // by < 1e-14, so it is exact here). Gauss and Radau IIA s = 3 at 2000 and 4000 steps over the
  // 0.17 s crossing: omega_max h = 1.5 and 0.77. Measured (midspan, of the peak): Gauss 5.0e-10
  // and 9.2e-12, Radau 3.0e-9 and 1.4e-10 - order 6 and 5 where the top modes become resolved.
  // Bounds: 3x the 2000-step figures, and halving the step must cut the error by 4 (2^2 even
  // with the top modes' phase errors dominating, 2^5 to 2^6 measured). Generalized-alpha at
  // 2000 steps: second order, > 1e-6 of the peak (1e-5 measured in the validation matrix at
  // 1000 steps on this mesh; this checks that the test can tell the methods apart).
  const flextrack::RunResult ref = example1AllModes({{"type", "rk8pd"}, {"steps", 100}, {"rtol", 1e-13}, {"atol", 1e-13}});
  for (const char* type : {"gauss", "radau"}) {
    const flextrack::RunResult coarse = example1AllModes({{"type", type}, {"stages", 3}, {"steps", 2000}});
    const flextrack::RunResult fine = example1AllModes({{"type", type}, {"stages", 3}, {"steps", 4000}});
    const double e1 = midspanError(coarse, ref), e2 = midspanError(fine, ref);
    BOOST_TEST_MESSAGE(type << " s=3: midspan error vs rk8pd " << e1 << " at 2000 steps, " << e2 << " at 4000");
    BOOST_TEST(e1 < (std::string(type) == "gauss" ? 1.5e-9 : 9e-9));
    BOOST_TEST(e2 < e1 / 4);
  }
  const flextrack::RunResult ga = example1AllModes({{"type", "generalized_alpha"}, {"steps", 2000}});
  BOOST_TEST(midspanError(ga, ref) > 1e-6);  // the second-order method at the same step: far worse
}

// The Woodbury solve behind the low-rank path (woodbury.hpp) against a dense LU of
// diag(d) + L Y: real and complex d, Y (the collocation matrix's real and complex
// eigenvalues), n = 40, r = 0, 1, 4. Both are backward stable on these well-conditioned
// matrices (|d| in [1, 30], |L Y| <= ~4 r): the solutions agree to 1e-12 relative (cond ~ 1e2
// times eps times n, with margin).
BOOST_AUTO_TEST_CASE(woodbury_solve_equals_a_dense_lu) {
  using cd = std::complex<double>;
  std::srand(7);
  const int n = 40;
  for (int r : {0, 1, 4}) {
    const Eigen::MatrixXd L = Eigen::MatrixXd::Random(n, r);
    const Eigen::VectorXd d = (Eigen::VectorXd::Random(n).array() + 2.0) * 10.0;
    const Eigen::MatrixXd Y = Eigen::MatrixXd::Random(r, n);
    const Eigen::VectorXd g = Eigen::VectorXd::Random(n);
    flextrack::detail::WoodburyFactor<double> w;
    w.resize(n, r);
    BOOST_REQUIRE(w.factor(d, L, Y));
    Eigen::VectorXd x = g;
    w.solveInPlace(x);
    const Eigen::MatrixXd P = Eigen::MatrixXd(d.asDiagonal()) + L * Y;
    const Eigen::VectorXd ref = P.partialPivLu().solve(g);
    BOOST_TEST((x - ref).norm() <= 1e-12 * ref.norm(), "real r = " << r);
    const Eigen::VectorXcd dc = d.cast<cd>() + cd(0, 1) * (d.reverse());
    const Eigen::MatrixXcd Yc = Y.cast<cd>() + cd(0, 0.5) * Eigen::MatrixXd::Random(r, n).cast<cd>();
    flextrack::detail::WoodburyFactor<cd> wc;
    wc.resize(n, r);
    BOOST_REQUIRE(wc.factor(dc, L, Yc));
    Eigen::VectorXcd xc = g.cast<cd>();
    wc.solveInPlace(xc);
    const Eigen::MatrixXcd Pc = Eigen::MatrixXcd(dc.asDiagonal()) + L.cast<cd>() * Yc;
    const Eigen::VectorXcd refc = Pc.partialPivLu().solve(g.cast<cd>());
    BOOST_TEST((xc - refc).norm() <= 1e-12 * refc.norm(), "complex r = " << r);
  }
  // A singular capacitance is reported: diag(1) + u (-u^T / |u|^2) annihilates u.
  const Eigen::VectorXd u = Eigen::VectorXd::Ones(n);
  flextrack::detail::WoodburyFactor<double> s;
  s.resize(n, 1);
  BOOST_TEST(!s.factor(Eigen::VectorXd::Ones(n), Eigen::MatrixXd(u), Eigen::MatrixXd(-u.transpose() / n)));
}

// The low-rank path (the stages of Eq. 62 as diagonal + L Y, Woodbury iteration matrices)
// against the dense one on the all-modes example 1 (n = 36 + vehicle, r = n_c + m2): the same
// method, the same residuals, only the frozen iteration matrix differs, so the converged steps
// agree to the iteration's tolerance (1e-13 of the run's scales per step, kIterationTol, over
// 2000 steps: 1e-10 of the peak with margin for the iteration's different paths to it). And the
// run reports which path it took.
BOOST_AUTO_TEST_CASE(low_rank_and_dense_paths_agree) {
  for (const char* type : {"gauss", "radau"}) {
    const nlohmann::json opt = {{"type", type}, {"stages", 3}, {"steps", 2000}};
    const flextrack::RunResult lr = example1AllModes(opt, true);
    const flextrack::RunResult dense = example1AllModes(opt, false);
    BOOST_TEST(lr.integrator.find("low-rank r=") != std::string::npos, lr.integrator);
    BOOST_TEST(dense.integrator.find("low-rank") == std::string::npos, dense.integrator);
    const double e = midspanError(lr, dense);
    BOOST_TEST_MESSAGE(type << ": low-rank vs dense, midspan " << e << " of the peak; iterations "
                            << lr.stats.iterations << " vs " << dense.stats.iterations);
    BOOST_TEST(e < 1e-10);
    BOOST_TEST(lr.stats.steps == dense.stats.steps);
  }
}

// ---- a parked, statically indeterminate vehicle started from static equilibrium -----------
namespace {

// The transporter of reference_models/transporter3d.json (a frame vehicle on four wheels over
// two longerons of a box truss: statically indeterminate) parked at s = 10.4 m (speed 0) from
// its static state, with `modes` structure modes, `steps` steps of 2 ms, run with `integrator`.
flextrack::RunResult parkedTransporter(const nlohmann::json& integrator, int modes, int steps) {
  const std::string path = std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/transporter3d.json";
  std::ifstream in(path);
  nlohmann::json j = nlohmann::json::parse(in);
  j["structure"]["modes"] = modes;
  j["motion"] = {{"type", "constant_speed"}, {"speed", 0.0}, {"s0", 10.4}};
  j["integrator"] = integrator;
  j["integrator"]["dt"] = 0.002;
  j["time"] = {{"start", 0.0}, {"end", 0.002 * steps}};
  j["output"]["dt"] = 0.002 * steps / 10;
  j["output"]["energy"] = false;
  const flextrack::Scene scene = flextrack::parseScene(j.dump(), path);
  const flextrack::ReducedModel model(scene.model);
  return flextrack::simulate(model, scene.run);
}

// The largest change of the probes and wheel forces from their first row, each over its own
// largest magnitude.
double largestRelativeChange(const flextrack::RunResult& r) {
  double worst = 0;
  for (std::size_t c = 0; c < r.columns.size(); ++c) {
    const std::string& name = r.columns[c];
    if (name.rfind("truss_", 0) != 0 && name.rfind("payload_", 0) != 0 && name.rfind("F_w", 0) != 0) continue;
    double change = 0, peak = 0;
    for (const Eigen::VectorXd& row : r.rows) {
      change = std::max(change, std::abs(row(c) - r.rows.front()(c)));
      peak = std::max(peak, std::abs(row(c)));
    }
    if (peak > 0) worst = std::max(worst, change / peak);
  }
  return worst;
}

}  // namespace

// Nothing moves: the static state solves K d = F to round-off and the vehicle stands still, so
// every method must hold it. Each collocation step is accepted with a remaining change below
// 1e-11 of the run's scales at the most (the stagnation floor of the iteration; 1e-13 when it
// contracts), so N steps move the state by at most N 1e-11 of its scale: the bound, 1e-11
// times the steps. 20 structure modes (n = 26, rank r = 18 > n / 3: the dense path) over 50
// steps; 60 modes (n = 66: the low-rank path) over 50 and 400. Generalized-alpha (a direct
// linear solve per step, no stopping test) is the control.
BOOST_AUTO_TEST_CASE(a_parked_indeterminate_vehicle_stays_in_static_equilibrium) {
  for (const auto& [modes, steps] : {std::pair{20, 50}, std::pair{60, 50}, std::pair{60, 400}}) {
    for (const char* type : {"generalized_alpha", "gauss", "radau"}) {
      nlohmann::json integrator = {{"type", type}};
      if (std::string(type) != "generalized_alpha") integrator["stages"] = 3;
      const flextrack::RunResult r = parkedTransporter(integrator, modes, steps);
      BOOST_TEST_MESSAGE(type << ", " << modes << " modes, " << steps << " steps: " << (r.ok ? "ok" : r.message));
      BOOST_TEST(r.ok, type << ", " << modes << " modes: " << r.message);
      if (!r.ok) continue;
      const double change = largestRelativeChange(r);
      BOOST_TEST_MESSAGE("  largest relative change of the probes and wheel forces " << change);
      BOOST_TEST(change <= 1e-11 * steps, type << ", " << modes << " modes: " << change);
    }
  }
}

namespace {

// Checks every accepted step's end acceleration a() and interior stages against the equation of
// motion of the manufactured system, evaluated and solved here (an LDLT of M of its own).
class EomChecker final : public flextrack::StepListener {
 public:
  bool stepTaken(const flextrack::Integrator& integ) override { return check(integ), true; }
  void check(const flextrack::Integrator& integ) {
    worst_end = std::max(worst_end, residual(integ.t(), integ.d(), integ.v(), integ.a()));
    Eigen::VectorXd d(2), v(2), a(2);
    for (int i = 0; i < integ.interiorStages(); ++i) {
      const double t = integ.interiorStage(i, d, v, a);
      worst_stage = std::max(worst_stage, residual(t, d, v, a));
      v_max = std::max(v_max, v.cwiseAbs().maxCoeff());
      ++stages;
    }
    v_max = std::max(v_max, integ.v().cwiseAbs().maxCoeff());
  }
  double worst_end = 0, worst_stage = 0, v_max = 0;
  long stages = 0;

 private:
  // |a - M^-1 (F - C v - K d)| at t.
  static double residual(double t, const Eigen::VectorXd& d, const Eigen::VectorXd& v, const Eigen::VectorXd& a) {
    Eigen::MatrixXd M(2, 2), C(2, 2), K(2, 2);
    Eigen::VectorXd F(2);
    Manufactured::fill(t, M, C, K, F);
    const Eigen::VectorXd a_eom = M.ldlt().solve(F - C * v - K * d);
    return (a - a_eom).cwiseAbs().maxCoeff();
  }
};

}  // namespace

// Radau IIA's a() is its last stage's acceleration (stiffly accurate: the node c_s = 1 is the
// step's end and the stage equation is the equation of motion there), Gauss's the equation of
// motion solved at the step's end; and the interior stages (interiorStage) satisfy the
// equation of motion at their times. Each is checked against the equation of motion solved
// here at the same state. The stage iteration accepts a step whose last change moves the
// velocity by at most 1e-11 of the run's largest stage velocity (h |dA| <= 1e-11 v_max, the
// stagnation floor of its stopping test; 1e-13 for the predicted remaining change when it
// contracts), so a stage acceleration is off the equation of motion by at most 1e-11 v_max / h
// (1.3e-9 at h = 0.02, v_max ~ 2.5); the independent solve adds round-off of eps cond(M)
// |M^-1| (|F| + |C v| + |K d|) ~ 1e-14. Bound: 1e-11 v_max / h + 1e-13. Gauss's a() is the
// same solve as here: equal to the bit.
BOOST_AUTO_TEST_CASE(the_step_end_acceleration_and_the_stages_satisfy_the_equation_of_motion) {
  for (IntegratorKind kind : {IntegratorKind::Radau, IntegratorKind::Gauss}) {
    for (int s = 1; s <= 5; ++s) {
      CallbackSystem sys(2, Manufactured::fill);
      IntegratorOptions o;
      o.kind = kind;
      o.stages = s;
      o.dt = 0.02;
      auto integ = makeIntegrator(o);
      integ->initialize(sys, 0, Manufactured::d(0), Manufactured::v(0));
      EomChecker check;
      integ->setStepListener(&check);
      BOOST_TEST(integ->interiorStages() == 0);  // no step yet
      for (int k = 1; k <= 4; ++k) {
        const auto st = integ->advanceTo(0.5 * k);
        BOOST_REQUIRE_MESSAGE(st.ok, st.message);
        check.check(*integ);  // the step that lands on the target
      }
      const bool radau = kind == IntegratorKind::Radau;
      BOOST_TEST(integ->interiorStages() == (radau ? s - 1 : s));
      BOOST_TEST(check.stages == 100L * (radau ? s - 1 : s));
      const double bound = 1e-11 * check.v_max / o.dt + 1e-13;
      BOOST_TEST_MESSAGE((radau ? "radau" : "gauss") << " s=" << s << ": |a() - a_eom| " << check.worst_end
                                                     << ", stages " << check.worst_stage << " (bound " << bound << ")");
      BOOST_TEST(check.worst_end <= (radau ? bound : 0.0), "s=" << s);
      BOOST_TEST(check.worst_stage <= bound, "s=" << s);
      // After a reset: the equation of motion's acceleration, and no stages until the next step.
      integ->reset(integ->d(), integ->v());
      BOOST_TEST(integ->interiorStages() == 0);
    }
  }
}
