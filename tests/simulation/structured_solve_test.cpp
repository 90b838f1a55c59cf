// The arrow-structured solve of Eq. (62) (algorithm/arrow_solve.hpp, ReducedSystem's
// StructuredSolve; docs/theory.md, "Structured solve of the step") against the dense n x n
// matrices of evaluate(): its products and solves at one s of a coach train, and the whole
// generalized-alpha run of the train with and without it (IntegratorOptions::structured_solve).

#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "algorithm/arrow_solve.hpp"
#include "flextrack/algorithm/evaluate.hpp"
#include "flextrack/algorithm/velocity_jump.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

const char* kScene = "reference_models/studies/hslm_bridge_15m_coaches.json";

// The coach train of kScene with `coaches` car bodies (coaches + 1 articulated bogies, 2
// (coaches + 1) axles), m1 structure modes, output every step.
nlohmann::json coachTrain(int coaches, int m1) {
  std::ifstream in(std::string(FLEXTRACK_SOURCE_DIR) + "/" + kScene);
  BOOST_REQUIRE_MESSAGE(in, "cannot read " << kScene);
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j = nlohmann::json::parse(text.str());
  j["vehicle"]["count"] = coaches;
  j["structure"]["modes"]["count"] = m1;
  j["output"]["dt"] = j["integrator"]["dt"];
  return j;
}

double maxAbs(const Eigen::VectorXd& x) { return x.cwiseAbs().maxCoeff(); }

}  // namespace

// At an s with the first bogie's two axles on the bridge, moving and braking (every term of
// Eqs. (51)-(57) on):
// the structured products equal M0 a + C v + K d of evaluate(), and its solve of
// S = cm M0 + a C + b K has the residual of a backward-stable solve.
BOOST_AUTO_TEST_CASE(products_and_solves_match_the_dense_matrices) {
  const Scene scene = parseScene(coachTrain(3, 8).dump(), kScene);
  const ReducedModel model(scene.model);
  const int n = model.size();
  BOOST_REQUIRE_GT(model.m2(), 0);
  Workspace ws(model);
  BOOST_REQUIRE(detail::ArrowSolver::covers(model, ws.terms));
  // The axles at s + offset: s = 16 puts them at 6, 4, -12, -14, ... m along the rail.
  const double s = 16.0, s_dot = 40.0, s_ddot = -0.8;
  evaluate(model, ws, s, s_dot, s_ddot, 0.0, Side::kAhead);
  detail::ArrowSolver solver(model, ws.terms);
  solver.bind(ws);
  BOOST_TEST_MESSAGE("n = " << n << ", wheel rows on the structure: " << solver.rowsOnStructure());
  BOOST_REQUIRE_GE(solver.rowsOnStructure(), 2);

  std::srand(7);
  const Eigen::VectorXd a = Eigen::VectorXd::Random(n), v = Eigen::VectorXd::Random(n), d = Eigen::VectorXd::Random(n);
  Eigen::VectorXd y(n);
  const double cm = 0.9, cc = 1.3e-4, ck = 1.1e-7;
  solver.multiply(cm, a, cc, v, ck, d, y);
  const Eigen::VectorXd dense = cm * (ws.M0 * a) + cc * (ws.C * v) + ck * (ws.K * d);
  // Both are sums of the same products in another order: each entry to within
  // n eps (|cm M0| |a| + |cc C| |v| + |ck K| |d|), with the factor 4 for the sums of the
  // row-combined terms (B^T Mcc B a from B a, Mcc, B^T) against the dense matrix's products.
  const Eigen::VectorXd bound = 4 * n * std::numeric_limits<double>::epsilon() *
                                (cm * (ws.M0.cwiseAbs() * a.cwiseAbs()) + cc * (ws.C.cwiseAbs() * v.cwiseAbs()) +
                                 ck * (ws.K.cwiseAbs() * d.cwiseAbs()));
  for (int i = 0; i < n; ++i) BOOST_CHECK_LE(std::abs(y(i) - dense(i)), bound(i));

  // The step's S of generalized-alpha (cm = 1, c gamma h, c beta h^2 at h = 5e-4) and M alone.
  const double coefficients[2][3] = {{1.0, 6e-4, 1.4e-7}, {1.0, 0.0, 0.0}};
  for (int slot = 0; slot < 2; ++slot) {
    const double* k = coefficients[slot];
    const Eigen::MatrixXd S = k[0] * ws.M0 + k[1] * ws.C + k[2] * ws.K;
    BOOST_REQUIRE(solver.factor(slot, k[0], k[1], k[2]));
    const Eigen::VectorXd rhs = Eigen::VectorXd::Random(n);
    Eigen::VectorXd x(n);
    solver.solve(slot, rhs, x);
    const Eigen::VectorXd x_dense = S.partialPivLu().solve(rhs);
    // Backward stability: |S x - rhs| <= c n eps |S| |x| (Higham, Thm 9.4, with the Schur
    // complement's two solves and products: c = 8); the forward difference from the dense LU
    // is then within cond(S) times it.
    const double res = maxAbs(S * x - rhs);
    const double scale = std::numeric_limits<double>::epsilon() * n * maxAbs(S.cwiseAbs() * x.cwiseAbs());
    const double cond = S.norm() * S.inverse().norm();
    BOOST_TEST_MESSAGE("slot " << slot << ": residual " << res << ", n eps |S||x| " << scale << ", cond " << cond
                               << ", |x - x_dense| " << maxAbs(x - x_dense));
    BOOST_CHECK_LE(res, 8 * scale);
    BOOST_CHECK_LE(maxAbs(x - x_dense), 8 * cond * n * std::numeric_limits<double>::epsilon() * maxAbs(x_dense));
  }
}

namespace {

RunResult runTrain(const ReducedModel& model, const Scene& scene, bool structured) {
  RunSpec spec = scene.run;
  spec.integrator.structured_solve = structured;
  const RunResult r = simulate(model, spec);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  return r;
}

}  // namespace

// The whole crossing of a 4-coach train (10 axles, 5 bogies, m2 = 18) at the scene's speed:
// the same steps and the same history as the dense path, to round-off.
BOOST_AUTO_TEST_CASE(train_history_equals_the_dense_path) {
  const Scene scene = parseScene(coachTrain(4, 8).dump(), kScene);
  const ReducedModel model(scene.model);
  const RunResult dense = runTrain(model, scene, false);
  const RunResult fast = runTrain(model, scene, true);
  BOOST_TEST_MESSAGE("dense: " << dense.integrator << "\nstructured: " << fast.integrator);
  BOOST_CHECK(fast.integrator.find("arrow-structured") != std::string::npos);
  BOOST_CHECK(dense.integrator.find("arrow-structured") == std::string::npos);
  BOOST_CHECK_EQUAL(fast.stats.steps, dense.stats.steps);
  BOOST_REQUIRE_EQUAL(fast.rows.size(), dense.rows.size());
  BOOST_REQUIRE_EQUAL(fast.columns.size(), dense.columns.size());
  // Per column: the largest difference against the column's largest value.
  double worst = 0;
  std::string worst_column;
  for (std::size_t c = 0; c < dense.columns.size(); ++c) {
    double diff = 0, scale = 0;
    for (std::size_t i = 0; i < dense.rows.size(); ++i) {
      diff = std::max(diff, std::abs(fast.rows[i](c) - dense.rows[i](c)));
      scale = std::max(scale, std::abs(dense.rows[i](c)));
    }
    const double rel = scale > 0 ? diff / scale : diff;
    if (rel > worst) {
      worst = rel;
      worst_column = dense.columns[c];
    }
  }
  // Each step's solve is backward stable in both paths (products_and_solves_match_the_dense_
  // matrices: 8 n eps |S| |x|), so each step's new acceleration differs by up to
  // 8 n eps cond(S), cond(S) <= 30 at this step (24 measured there); the damped scheme does
  // not amplify a step's error, so over N steps the history differs by at most their sum.
  const double n = model.size();
  const double tol = static_cast<double>(dense.stats.steps) * 8 * n * std::numeric_limits<double>::epsilon() * 30;
  BOOST_TEST_MESSAGE("largest relative history difference " << worst << " (" << worst_column << "), bound " << tol);
  BOOST_CHECK_LE(worst, tol);
}

// The velocity update at a switch point (a wheel entering the bridge over its support): the
// structured M0 gives velocityJump's update and dissipated energy.
BOOST_AUTO_TEST_CASE(velocity_jump_matches_the_dense_update) {
  const Scene scene = parseScene(coachTrain(3, 8).dump(), kScene);
  const ReducedModel model(scene.model);
  const int n = model.size();
  // The second bogie's first axle (offset -28 m: 18 m behind the first bogie's at -10 m)
  // entering at s = 28 m, with the first bogie's axles on the bridge at 18 m and 16 m.
  const std::vector<double> points = model.contact().switchPoints(27.9, 28.1);
  BOOST_REQUIRE_EQUAL(points.size(), 1u);
  const double s_e = points.front(), s_dot = 40.0;
  Workspace before(model), after(model);
  evaluate(model, before, s_e, s_dot, 0.0, 0.0, Side::kBehind);
  evaluate(model, after, s_e, s_dot, 0.0, 0.0, Side::kAhead);
  // This scene's slopes barely jump there (|d eta'| ~ 1e-30 for eta ~ 1): a jump of B_s of
  // order 1 in the rows of the wheels on the structure makes the update one to compare (both
  // functions read the same B_s-, B_s+, B+ and M0 of B+).
  std::srand(11);
  const int dim = model.contact().dim();
  for (int k = 0; k < model.contact().numWheels(); ++k)
    if (after.stencils[k].zone == TrackZone::Structure)
      for (int i = 0; i < dim; ++i) before.B_s.row(k * dim + i) += Eigen::RowVectorXd::Random(model.m1());
  // eta' = 0 before: the update itself is then what is compared (not lost in eta's round-off).
  const Eigen::VectorXd eta = Eigen::VectorXd::Random(n), eta_dot = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd v_dense = eta_dot, v_fast = eta_dot;
  const double loss_dense = velocityJump(model, before, after, s_dot, eta, v_dense);
  detail::ArrowSolver solver(model, after.terms);
  const double loss_fast = solver.velocityJump(before, after, s_dot, eta, v_fast);
  const double dv = maxAbs(v_dense - eta_dot);
  BOOST_TEST_MESSAGE("s_e = " << s_e << ": |d eta'| " << dv << ", |difference| " << maxAbs(v_fast - v_dense)
                              << "; dissipated " << loss_dense << " J, " << loss_fast << " J");
  BOOST_REQUIRE_GT(dv, 0.0);
  // Both solve M0 d = r backward-stably (cond(M0) ~ 24 at this s, as products_and_solves...):
  // the updates agree to 8 n eps cond |d|, the energies to the same relative size of the
  // larger of their two terms, s'^2 dBe^T Mcc dBe.
  const double rel = 8 * n * std::numeric_limits<double>::epsilon() * 30;
  BOOST_CHECK_LE(maxAbs(v_fast - v_dense), rel * dv);
  BOOST_CHECK_LE(std::abs(loss_fast - loss_dense), rel * std::max(loss_dense, 1e-30) + 1e-12 * loss_dense);
}
