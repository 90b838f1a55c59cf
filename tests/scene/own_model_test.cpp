// Bring your own model (docs/own-model.md): the worked two-span continuous beam of
// reference_models/two_span.json, read from the Matrix Market files that tools/two_span_beam.py
// writes (full M and K, Uy and Rz per node, no Ux), supported at three nodes by the scene.
//   - its frequencies against the closed form of two equal continuous spans,
//   - rho l (the mass of the unsupported structure, for mu = m / (rho l)) of a model without
//     Ux DOFs, and the scene's own structure.rho_l.

#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "flextrack/common/errors.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"

using namespace flextrack;
using json = nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;
// The writer's defaults (tools/two_span_beam.py): span, elements per span, EI, mass per length.
constexpr double kSpan = 20.0, kEI = 2.1e9, kMass = 1000.0;
constexpr int kElementsPerSpan = 10;

std::string model(const std::string& name) {
  return std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/" + name;
}

json sceneJson() {
  std::ifstream in(model("two_span.json"));
  std::stringstream ss;
  ss << in.rdbuf();
  return json::parse(ss.str());
}

/// Root of tan x = tanh x near x0 by Newton's method: the eigenvalue condition lambda L of a
/// beam span pinned at one end and clamped at the other.
double pinnedClampedRoot(double x0) {
  double x = x0;
  for (int k = 0; k < 50; ++k) {
    const double f = std::tan(x) - std::tanh(x);
    const double df = 1 / std::pow(std::cos(x), 2) - 1 / std::pow(std::cosh(x), 2);
    x -= f / df;
  }
  return x;
}

}  // namespace

// Two equal continuous spans L (pinned at 0, L, 2L): the modes are antisymmetric (the middle
// support a node of zero moment: each span simply supported, lambda L = j pi) or symmetric
// (zero slope at the middle support: each span pinned-clamped, tan(lambda L) = tanh(lambda L),
// lambda L = 3.9266, 7.0686). omega = (lambda L / L)^2 sqrt(EI / m).
BOOST_AUTO_TEST_CASE(two_span_frequencies_match_the_closed_form) {
  const Scene scene = loadScene(model("two_span.json"));
  const ReducedModel rm(scene.model);
  const Modes& modes = rm.structureModes();
  BOOST_TEST(modes.rigid == 0);
  BOOST_REQUIRE(modes.lambda.size() >= 4);
  const double lL[4] = {kPi, pinnedClampedRoot(3.93), 2 * kPi, pinnedClampedRoot(7.07)};
  BOOST_TEST(lL[1] == 3.9266023, boost::test_tools::tolerance(1e-7));
  const Eigen::VectorXd w = modes.omega();
  const double h = kSpan / kElementsPerSpan;
  for (int j = 0; j < 4; ++j) {
    const double exact = std::pow(lL[j] / kSpan, 2) * std::sqrt(kEI / kMass);
    // Hermite cubics with the consistent mass are a Rayleigh-Ritz method: omega_h >= omega.
    // Their leading error is omega_h / omega - 1 = (lambda h)^4 / 1440 (the element's
    // eigenvalue error (lambda h)^4 / 720, halved for omega); the bound allows 1.5 times that
    // for the O(h^6) terms. For mode 1 (lambda h = 0.314) that is 1.0e-5, for mode 4
    // (lambda h = 0.707) 2.6e-4: a wrong mass or stiffness scale, a missing support or the
    // wrong boundary at the middle support are off by far more.
    const double kh = lL[j] / kSpan * h;
    const double rel = w(j) / exact - 1;
    BOOST_TEST_INFO("mode " << j + 1 << ": omega_h " << w(j) << ", closed form " << exact << ", rel " << rel
                            << ", leading FE error " << std::pow(kh, 4) / 1440);
    BOOST_TEST(rel > -1e-12);
    BOOST_TEST(rel < 1.5 * std::pow(kh, 4) / 1440);
  }
}

// rho l of a model without Ux DOFs: every node has Uy, so r^T M r with r the unit rigid
// translation along y is the whole mass, 2 L m = 40 000 kg (r^T M r is exact for Hermite
// consistent mass: the rows of M sum to the element mass). It was 0 (Ux only), and so mu.
BOOST_AUTO_TEST_CASE(two_span_rho_l_without_ux_dofs) {
  const Scene scene = loadScene(model("two_span.json"));
  BOOST_TEST(scene.scales.structure_mass == 2 * kSpan * kMass, boost::test_tools::tolerance(1e-12));
  // mu = m / (rho l): 2 x 10 t over 40 t.
  BOOST_TEST(scene.scales.mu == 0.5, boost::test_tools::tolerance(1e-12));
}

// The scene may give rho l itself (structure.rho_l): it replaces the computed value in mu and
// the reports say where it came from; a non-positive value is an error naming the field.
BOOST_AUTO_TEST_CASE(rho_l_given_by_the_scene) {
  json j = sceneJson();
  j["structure"]["rho_l"] = 35000.0;
  const Scene scene = parseScene(j.dump(), model("two_span.json"));
  BOOST_TEST(scene.scales.structure_mass == 35000.0);
  BOOST_TEST(scene.scales.structure_mass_source == "structure.rho_l");
  BOOST_TEST(scene.scales.mu == 20000.0 / 35000.0, boost::test_tools::tolerance(1e-12));
  j["structure"]["rho_l"] = 0.0;
  try {
    parseScene(j.dump(), model("two_span.json"));
    BOOST_FAIL("structure.rho_l = 0 was accepted");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    BOOST_TEST_INFO(msg);
    BOOST_TEST(msg.find("structure.rho_l: found 0") != std::string::npos);
    BOOST_TEST(msg.find("> 0") != std::string::npos);
  }
  // Computed: the source names the axis (no Ux DOFs: y).
  const Scene computed = loadScene(model("two_span.json"));
  BOOST_TEST(computed.scales.structure_mass_source.find("unit rigid translation along y") != std::string::npos);
}
