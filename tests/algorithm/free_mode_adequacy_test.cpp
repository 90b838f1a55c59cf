// The kept modes of a free structure under the vehicle's traction (inertia relief,
// free_mode_adequacy.hpp; docs/theory.md, "Kept modes of a free structure: inertia relief"):
//  - the full elastic response of a free-free bar under an axial point force against the
//    closed form from equilibrium (the bar's inertia takes the force: N(x) = F x / L before the
//    load, -F (L - x) / L after it);
//  - the kept modes' part against a dense eigen-solve of the same FE matrices in the test, with
//    every mode;
//  - the note of reportRun with one axial mode kept, and none with all of them.

#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>
#include <cmath>
#include <string>

#include "flextrack/algorithm/free_mode_adequacy.hpp"
#include "flextrack/fe/rigid_body.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/report/run_report.hpp"
#include "flextrack/scene/scene.hpp"

using namespace flextrack;
using nlohmann::json;

namespace {

// A 10 m free-free beam of 10 elements (EA = 2e9 N, EI = 2e7 N m^2, 78 kg/m) in zero gravity,
// a 500 kg one-wheel vehicle moving 2 m from s = 3 m on a trapezoidal profile.
constexpr double kL = 10.0, kEA = 2.0e9, kH = 1.0;

json freeBar(const json&) {
  return json::parse(R"({
    "structure": {"type": "beam", "length": 10.0, "elements": 10, "E": 2.0e11, "A": 0.01, "I": 1.0e-4,
                  "mass_per_length": 78.0, "ends": "free-free", "damping": {"modal_ratio": 0.01}},
    "vehicle": {"type": "wheels", "masses": [500], "offsets": [0]},
    "motion": {"type": "trapezoidal", "distance": 2.0, "v_max": 1.0, "accel": 0.5, "decel": 0.5, "s0": 3.0},
    "initial": {"type": "rest"},
    "integrator": {"dt": 1e-3},
    "time": {"end": 6.0}
  })");
}

json scene(const json& modes) {
  json j = freeBar(modes);
  j["structure"]["modes"] = modes;
  return j;
}

/// f^T u_e for a unit axial force at x = a (a node) from equilibrium: the FE bar under
/// consistent loads is exact at its nodes, so its axial force is the element mean of the exact
/// N(x) = x / L (x < a), -(L - x) / L (x > a), and the work is the sum of h N_mean^2 / EA. It is
/// the continuous (a^3 + (L - a)^3) / (3 EA L^2) less h^2 / (12 L EA), the elements' share of
/// the linear N about its mean.
double barWork(double a) {
  double w = 0;
  for (double x0 = 0; x0 < kL - 1e-9; x0 += kH) {
    const double xm = x0 + kH / 2, n = xm < a ? xm / kL : -(kL - xm) / kL;
    w += kH * n * n / kEA;
  }
  return w;
}

/// The kept flexible modes' part of f^T u_e from a dense eigen-solve of (K, M): every mode, the
/// lowest `kept` of them (the model's first m1) summed past the `rigid` zero ones.
double denseKeptWork(const FeModel& s, const Eigen::VectorXd& f, int rigid, const std::vector<double>& kept_lambda) {
  const Eigen::MatrixXd K(s.K), M(s.M);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
  BOOST_REQUIRE(es.info() == Eigen::Success);
  double w = 0;
  int used = 0;
  for (int j = rigid; j < K.rows(); ++j) {
    // the model's kept modes, matched by eigenvalue (the dense solve's are all distinct here)
    const double lam = es.eigenvalues()(j);
    const bool kept = std::any_of(kept_lambda.begin(), kept_lambda.end(),
                                  [&](double l) { return std::abs(l - lam) < 1e-8 * lam; });
    if (!kept) continue;
    const double c = es.eigenvectors().col(j).dot(f);
    w += c * c / lam;
    ++used;
  }
  BOOST_TEST(used == static_cast<int>(kept_lambda.size()));
  return w;
}

std::vector<double> keptLambda(const ReducedModel& model) {
  const Modes& m = model.structureModes();
  std::vector<double> out;
  for (int j = m.firstFlexible(); j < m.lambda.size(); ++j) out.push_back(m.lambda(j));
  return out;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& n : v) s += n + "\n";
  return s;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_traction_load_is_the_unit_axial_force_at_the_wheel) {
  const Scene sc = parseScene(scene(33).dump(), "free_bar.json");
  const ReducedModel model(sc.model);
  const FeModel& s = sc.model.structure;
  const Eigen::VectorXd f = unitTractionLoad(model, 4.0);
  // One entry, 1 N on Ux of the node at x = 4 m.
  int node = -1;
  for (int i = 0; i < s.numNodes(); ++i)
    if (std::abs(s.nodes(i, 0) - 4.0) < 1e-12) node = i;
  BOOST_REQUIRE(node >= 0);
  BOOST_TEST(f(s.dof(node, 0)) == 1.0, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(f.cwiseAbs().sum() == 1.0, boost::test_tools::tolerance(1e-14));
  // Off the structure (s beyond the free end): nothing.
  BOOST_TEST(unitTractionLoad(model, 12.0).isZero(0));
}

BOOST_AUTO_TEST_CASE(inertia_relief_matches_the_bar_in_equilibrium_and_a_dense_modal_sum) {
  for (int kept_axial : {1, 3, 10}) {
    const Scene sc = parseScene(scene({{"count", kept_axial}, {"kind", "axial"}}).dump(), "free_bar.json");
    const ReducedModel model(sc.model);
    for (double a : {2.0, 4.0, 7.0}) {
      const FreeModeAdequacy r = freeModeAdequacy(model, {a});
      BOOST_REQUIRE_MESSAGE(r.available, r.reason);
      // The sparse solve and the projections against the hand sum: round-off of a factor of
      // condition about (EA / h) / (EA / L) x n = 1e3 on 33 DOFs, far below 1e-10.
      BOOST_TEST(r.work_full == barWork(a), boost::test_tools::tolerance(1e-10));
      BOOST_TEST(r.work_full == (std::pow(a, 3) + std::pow(kL - a, 3)) / (3 * kEA * kL * kL) - kH * kH / (12 * kL * kEA),
                 boost::test_tools::tolerance(1e-10));
      const double dense = denseKeptWork(sc.model.structure, unitTractionLoad(model, a), 3, keptLambda(model));
      // Two eigen-solves of the same 33 x 33 pencil agree to about 1e-12 in their vectors' dot
      // products; 1e-9 of the work.
      BOOST_TEST(r.work_kept == dense, boost::test_tools::tolerance(1e-9));
      // The works to 1e-9 relative: the share to 1e-9 absolute.
      BOOST_TEST(std::abs(r.missed - (1 - dense / barWork(a))) < 1e-9);
      BOOST_TEST_MESSAGE("axial modes " << kept_axial << ", a = " << a << ": missed " << r.missed);
      if (kept_axial == 10) BOOST_TEST(std::abs(r.missed) < 1e-10);  // every axial mode: nothing missed
    }
  }
}

BOOST_AUTO_TEST_CASE(the_note_appears_with_too_few_modes_and_not_with_enough) {
  for (int kept_axial : {1, 10}) {
    Scene sc = parseScene(scene({{"count", kept_axial}, {"kind", "axial"}}).dump(), "free_bar.json");
    const ReducedModel model(sc.model);
    RunResult result;
    const RunReport rep = reportRun(sc, model, result);
    const std::string all = joined(rep.warnings);
    BOOST_TEST_MESSAGE(all);
    double share = -1, at_s = -1;
    for (const auto& [k, v] : rep.extra.numbers) {
      if (k == "free_modes_missed_traction_share") share = v;
      if (k == "free_modes_missed_traction_at_s [m]") at_s = v;
    }
    const bool noted = all.find("of its elastic static response to the vehicle's traction") != std::string::npos;
    if (kept_axial == 1) {
      // The worst of the 11 positions from s = 3 to 5 m is the bar's middle, where its first
      // axial mode, cos(pi x / L), has a node: the one kept mode carries nothing there.
      BOOST_TEST(at_s == 5.0, boost::test_tools::tolerance(1e-12));
      BOOST_TEST(share == 1.0, boost::test_tools::tolerance(1e-12));
      BOOST_TEST(noted, all);
    } else {
      BOOST_TEST(std::abs(share) < 1e-10);
      BOOST_TEST(!noted, all);
    }
  }
}

namespace {

/// The bar's elastic axial displacement at x = L under a unit force at the node a: the FE nodal
/// values are the exact u(x) = int_0^x N / EA, and the rigid fit removes their mean in the
/// consistent mass, the integral of the linear interpolant (trapezoids between the nodes).
double barEndDisplacement(double a) {
  auto u = [&](double x) {
    return x <= a ? x * x / (2 * kL * kEA)
                  : a * a / (2 * kL * kEA) - ((kL - a) * (kL - a) - (kL - x) * (kL - x)) / (2 * kL * kEA);
  };
  double mean = 0;
  for (double x0 = 0; x0 < kL - 1e-9; x0 += kH) mean += kH * (u(x0) + u(x0 + kH)) / 2 / kL;
  return u(kL) - mean;
}

/// The same probe from a dense eigen-solve: sum over the kept flexible modes of
/// phi_j(dof) phi_j^T f / lambda_j.
double denseKeptDeflection(const FeModel& s, const Eigen::VectorXd& f, int dof, const std::vector<double>& kept_lambda) {
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es{Eigen::MatrixXd(s.K), Eigen::MatrixXd(s.M)};
  double w = 0;
  for (int j = 3; j < s.numDofs(); ++j) {
    const double lam = es.eigenvalues()(j);
    if (std::none_of(kept_lambda.begin(), kept_lambda.end(), [&](double l) { return std::abs(l - lam) < 1e-8 * lam; }))
      continue;
    w += es.eigenvectors()(dof, j) * es.eigenvectors().col(j).dot(f) / lam;
  }
  return w;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_probes_elastic_deflection_under_the_traction) {
  for (int kept_axial : {1, 3, 10}) {
    json j = scene({{"count", kept_axial}, {"kind", "axial"}});
    j["output"] = {{"probes", {{{"label", "end_ux"}, {"body", "structure"}, {"node", 10}, {"component", "Ux"}},
                               {{"label", "start_ux"}, {"rail", 0}, {"position", 0.0}, {"component", "Ux"}},
                               {{"label", "end_uy"}, {"body", "structure"}, {"node", 10}, {"component", "Uy"}}}}};
    const Scene sc = parseScene(j.dump(), "free_bar.json");
    const ReducedModel model(sc.model);
    const FeModel& s = sc.model.structure;
    const FreeModeAdequacy r = freeModeAdequacy(model, {4.0}, sc.run.probes);
    BOOST_REQUIRE_MESSAGE(r.available, r.reason);
    // end_uy: the axial force does not bend the straight bar, so no deflection and no entry.
    BOOST_REQUIRE(r.probes.size() == 2u);
    BOOST_TEST(r.probes[0].probe == 0);
    BOOST_TEST(r.probes[1].probe == 1);
    // x = 0 by the bar's mirror image x' = L - x: the force +1 at a becomes -1 at L - a, and
    // u(0) = -u'(L) = barEndDisplacement(L - a) (the response is linear in the force).
    BOOST_TEST(r.probes[0].full == barEndDisplacement(4.0), boost::test_tools::tolerance(1e-10));
    BOOST_TEST(r.probes[1].full == barEndDisplacement(kL - 4.0), boost::test_tools::tolerance(1e-10));
    const Eigen::VectorXd f = unitTractionLoad(model, 4.0);
    const std::vector<double> lam = keptLambda(model);
    const double dense0 = denseKeptDeflection(s, f, s.dof(10, 0), lam), dense1 = denseKeptDeflection(s, f, s.dof(0, 0), lam);
    // As the works: 1e-9 of the probe's deflection.
    BOOST_TEST(std::abs(r.probes[0].kept - dense0) < 1e-9 * std::abs(r.probes[0].full));
    BOOST_TEST(std::abs(r.probes[1].kept - dense1) < 1e-9 * std::abs(r.probes[1].full));
    BOOST_TEST_MESSAGE("axial modes " << kept_axial << ": end_ux missed " << r.probes[0].missed() << ", start_ux missed "
                                      << r.probes[1].missed());
    if (kept_axial == 10) BOOST_TEST(r.probes[0].missed() < 1e-10);

    // The report: one note naming the probes that miss more than 1 %, none with every axial mode,
    // and with probes no note on the work under the load.
    RunResult result;
    const std::string all = joined(reportRun(sc, model, result).warnings);
    BOOST_TEST_MESSAGE(all);
    BOOST_TEST((all.find("against what each probe reads: end_ux") != std::string::npos) == (kept_axial < 10), all);
    BOOST_TEST(all.find("of its elastic static response to the vehicle's traction") == std::string::npos, all);
  }
}

BOOST_AUTO_TEST_CASE(a_probe_is_judged_by_what_it_reads) {
  // The free bar with its first axial mode only: the kept modes miss 1.96 % of the end's elastic
  // static displacement per newton. The absolute probe end_ux reads the bar's rigid recoil too,
  // m_v / (m_s + m_v) of the 2 m travel (0.78 m), against which that static error under the
  // largest traction (1.8e-9 m) is 2e-9: no note. The elastic probe end_ux_el reads the elastic
  // part only (1.7e-7 m at most), so the same error is 1.07 % of it: noted. The share is
  //   |kept - full| F / max(peak, |full| F),  F = m* max|s''|,
  // with m* = m_s m_v / (m_s + m_v) = 780 * 500 / 1280 kg (the bar's 78 kg/m over 10 m, the
  // 500 kg wheel) and max|s''| = 0.5 m/s^2 (the trapezoid's ramps), the peak from the rows.
  json j = scene({{"count", 1}, {"kind", "axial"}});
  j["output"] = {{"probes", {{{"label", "end_ux"}, {"body", "structure"}, {"node", 10}, {"component", "Ux"}},
                             {{"label", "end_ux_el"}, {"body", "structure"}, {"node", 10}, {"component", "Ux"},
                              {"relative_to", "rigid"}}}}};
  const Scene sc = parseScene(j.dump(), "free_bar.json");
  const ReducedModel model(sc.model);
  RunResult result = simulate(model, sc.run);
  BOOST_REQUIRE_MESSAGE(result.ok, result.message);
  std::vector<double> peak(2, 0.0);
  for (const Eigen::VectorXd& row : result.rows)
    for (int k = 0; k < 2; ++k)
      peak[k] = std::max(peak[k], std::abs(row(std::find(result.columns.begin(), result.columns.end(),
                                                           k == 0 ? "end_ux [m]" : "end_ux_el [m]") -
                                               result.columns.begin())));
  const RunReport rep = reportRun(sc, model, result);
  const std::string all = joined(rep.warnings);
  BOOST_TEST_MESSAGE(all);
  std::map<std::string, double> n(rep.extra.numbers.begin(), rep.extra.numbers.end());
  const double F = 780.0 * 500.0 / 1280.0 * 0.5;
  BOOST_TEST(n.at("free_modes_peak_traction [N]") == F, boost::test_tools::tolerance(1e-12));
  for (int k = 0; k < 2; ++k) {
    const std::string lab = k == 0 ? "end_ux" : "end_ux_el";
    const double full = n.at(lab + ": traction static elastic deflection [m/N]");
    const double kept = n.at(lab + ": traction static elastic deflection, kept modes [m/N]");
    const double share = n.at(lab + ": traction static error share of the probe's peak [-]");
    // The one axial mode misses more than 1 % per newton (1.96 % at s = 3 m, where |full| is
    // largest): the share of its own static deflection would note both probes.
    BOOST_TEST(std::abs(kept - full) > 0.01 * std::abs(full));
    BOOST_TEST(share == std::abs(kept - full) * F / std::max(peak[k], std::abs(full) * F), boost::test_tools::tolerance(1e-12));
    BOOST_TEST_MESSAGE(lab << ": peak " << peak[k] << " m, static error " << std::abs(kept - full) * F << " m, share " << share);
  }
  BOOST_TEST(peak[0] > 0.5);  // the rigid recoil, 0.78 m at the end of the travel
  BOOST_TEST(n.at("end_ux: traction static error share of the probe's peak [-]") < 1e-6);
  BOOST_TEST(n.at("end_ux_el: traction static error share of the probe's peak [-]") > 0.01);
  BOOST_TEST(all.find("at the probes, against what each probe reads: end_ux_el") != std::string::npos, all);
  BOOST_TEST(all.find("end_ux ") == std::string::npos, all);
}
