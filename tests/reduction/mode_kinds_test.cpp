// Mode kinds (mode_kinds.hpp) against the closed-form spectra of straight beams, and the
// choice of modes by kind (structure.modes = {"count", "kind"}).

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "flextrack/reduction/mode_kinds.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"

using namespace flextrack;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A 10 m pinned-pinned beam along x (40 elements) under a point mass; `extra` sets the
/// structure's remaining keys (dimension, sections, modes).
Scene beamScene(const std::string& structure, const std::string& gravity) {
  return parseScene(R"({
  "structure": {"type": "beam", "length": 10.0, "elements": 40, )" + structure + R"(},
  "vehicle": {"type": "point_mass", "mass": 100.0},
  "motion": {"type": "constant_speed", "speed": 10.0},
  "loads": {"gravity": )" + gravity + R"(},
  "integrator": {"type": "generalized_alpha", "dt": 1e-3},
  "time": {"end": 0.1}
})",
                    "mode_kinds_test.json");
}

/// The closed-form kinds of the lowest `count` modes, from (omega, kind) lists sorted together.
std::vector<ModeKind> expectedKinds(std::vector<std::pair<double, ModeKind>> spectrum, std::size_t count) {
  std::sort(spectrum.begin(), spectrum.end(), [](auto& a, auto& b) { return a.first < b.first; });
  std::vector<ModeKind> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(spectrum[i].second);
  return out;
}

std::string names(const std::vector<ModeKind>& k) {
  std::string s;
  for (ModeKind x : k) s += std::string(modeKindName(x)) + " ";
  return s;
}

}  // namespace

// Planar steel beam (E = 2e11, A = 0.01, I = 1e-4, rho = 7800): bending
// omega_j = (j pi / L)^2 sqrt(EI / rho A) = 49.98 j^2 rad/s, axial (pinned end, roller end: a
// fixed-free bar) omega_k = (2k - 1) pi / (2L) sqrt(E / rho) = 795.4 (2k - 1) rad/s. The
// nearest pair is bending j = 4 (799.6) against axial k = 1 (795.4): 0.5 % apart, while the
// 40-element mesh errs by less than 1e-4 on either, so the order is the closed-form one. Each
// of these modes is pure (the element decouples axial and bending motion): its share is 1.
BOOST_AUTO_TEST_CASE(planar_beam_axial_and_transverse) {
  const Scene scene = beamScene(R"("E": 2.0e11, "A": 0.01, "I": 1.0e-4, "rho": 7800.0, "modes": 12)", "[0, -9.81]");
  const ReducedModel model(scene.model);
  std::vector<std::pair<double, ModeKind>> sp;
  for (int j = 1; j <= 20; ++j) sp.push_back({std::pow(j * kPi / 10.0, 2) * std::sqrt(2e7 / 78.0), ModeKind::Transverse});
  for (int k = 1; k <= 5; ++k) sp.push_back({(2 * k - 1) * kPi / 20.0 * std::sqrt(2e11 / 7800.0), ModeKind::Axial});
  const std::vector<ModeKind> expected = expectedKinds(sp, 12);
  BOOST_TEST_MESSAGE("planar: library " << names(model.structureModeKinds()) << "; closed form " << names(expected));
  BOOST_TEST(names(model.structureModeKinds()) == names(expected));
  for (const ModeShares& s : model.structureModeShares())
    BOOST_TEST(std::max(s.axial, s.transverse) > 1 - 1e-9);  // decoupled: pure modes
}

// Spatial beam along x, gravity -y (normal y, lateral z): Iz = 1e-4 bends in the vertical x-y
// plane (transverse), Iy = 4e-4 in x-z (lateral, omega twice the transverse ones), torsion
// about x with GJ = 8e10 x 3e-5 and polar inertia rho (Iy + Iz) per length, fixed at node 0
// only (fixed-free): omega_k = (2k - 1) pi / (2L) sqrt(G J / (rho (Iy + Iz))) = 123.2 (2k - 1).
// Nearest pairs of the lowest 12: axial 795.4 against transverse 799.6 (0.5 %, as in the
// planar case), the others 4 % apart or more.
BOOST_AUTO_TEST_CASE(spatial_beam_four_kinds) {
  const Scene scene = beamScene(R"("dim": 3, "E": 2.0e11, "A": 0.01, "I": 1.0e-4, "Iy": 4.0e-4, "J": 3.0e-5,
                "G": 8.0e10, "rho": 7800.0, "modes": 12)",
                                "[0, -9.81, 0]");
  const ReducedModel model(scene.model);
  std::vector<std::pair<double, ModeKind>> sp;
  for (int j = 1; j <= 20; ++j) {
    const double b = std::pow(j * kPi / 10.0, 2) / std::sqrt(78.0);
    sp.push_back({b * std::sqrt(2e7), ModeKind::Transverse});
    sp.push_back({b * std::sqrt(8e7), ModeKind::Lateral});
  }
  for (int k = 1; k <= 20; ++k) {
    sp.push_back({(2 * k - 1) * kPi / 20.0 * std::sqrt(8e10 * 3e-5 / (7800.0 * 5e-4)), ModeKind::Torsion});
    sp.push_back({(2 * k - 1) * kPi / 20.0 * std::sqrt(2e11 / 7800.0), ModeKind::Axial});
  }
  const std::vector<ModeKind> expected = expectedKinds(sp, 12);
  BOOST_TEST_MESSAGE("spatial: library " << names(model.structureModeKinds()) << "; closed form " << names(expected));
  BOOST_TEST(names(model.structureModeKinds()) == names(expected));
}

// Choosing by kind: E = 1 with I = 2e7 (EI as the steel beam, a units slip) makes the 40 axial
// modes the lowest (more than 3 x 10 + 6: the search widens). {"count": 10, "kind": "transverse"} keeps the 10 lowest bending modes,
// whose frequencies are the closed-form (j pi / L)^2 sqrt(EI / rho A) (mesh error < 1e-4
// relative for j <= 10 with 40 elements, bound 1e-3).
BOOST_AUTO_TEST_CASE(modes_chosen_by_kind) {
  const Scene lowest = beamScene(R"("E": 1.0, "A": 0.01, "I": 2.0e7, "rho": 7800.0, "modes": 10)", "[0, -9.81]");
  const ReducedModel m_lowest(lowest.model);
  for (ModeKind k : m_lowest.structureModeKinds()) BOOST_TEST(modeKindName(k) == std::string("axial"));
  const Scene chosen = beamScene(R"("E": 1.0, "A": 0.01, "I": 2.0e7, "rho": 7800.0,
                "modes": {"count": 10, "kind": "transverse"})",
                                 "[0, -9.81]");
  const ReducedModel model(chosen.model);
  BOOST_REQUIRE_EQUAL(model.m1(), 10);
  const Eigen::VectorXd w = model.structureModes().omega();
  for (int j = 0; j < 10; ++j) {
    BOOST_TEST(modeKindName(model.structureModeKinds()[j]) == std::string("transverse"));
    BOOST_TEST(w(j) == std::pow((j + 1) * kPi / 10.0, 2) * std::sqrt(2e7 / 78.0), boost::test_tools::tolerance(1e-3));
  }
}
