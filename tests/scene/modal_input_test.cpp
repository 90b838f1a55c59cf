// Modal input (modal_input.hpp, scene structure type "modal"): the modes of a built-in model,
// written with writeModalInput and read back as a "modal" structure, give that model's
// crossing. What differs between the two runs: the rows of phi_1, the eigenvalues and the rail
// node coordinates are written with 17 significant digits (exact round trip), so the only
// difference is the structure's gravity projection f_1 = phi^T F(g), summed as
// sum_k g_k (phi^T F_k) instead: a few eps relative. The response is linear in f_1 (the same
// integrator steps apply to both), so the histories differ by about that relative amount,
// amplified at most by the number of steps in the worst case: 1e-12 of each column's largest
// magnitude covers 4 eps x 1000 steps.

#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/bridge_scene.hpp"
#include "flextrack/common/errors.hpp"
#include "flextrack/io/matrix_market.hpp"
#include "flextrack/scene/modal_input.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::path(FLEXTRACK_BINARY_DIR) / "modal_input_test" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

RunResult runScene(const Scene& s) {
  const ReducedModel model(s.model);
  return simulate(model, s.run);
}

// Largest |a - b| of each column relative to the column's largest |a|, over all rows.
double worstRelative(const RunResult& a, const RunResult& b) {
  BOOST_REQUIRE(a.rows.size() == b.rows.size());
  BOOST_REQUIRE(a.columns == b.columns);
  const int nc = static_cast<int>(a.columns.size());
  double worst = 0;
  for (int c = 1; c < nc; ++c) {  // column 0 is t
    double scale = 0, diff = 0;
    for (std::size_t k = 0; k < a.rows.size(); ++k) {
      scale = std::max(scale, std::abs(a.rows[k](c)));
      diff = std::max(diff, std::abs(a.rows[k](c) - b.rows[k](c)));
    }
    // The energy-balance residual is itself a round-off-level difference of energies: its
    // error is relative to the energy scale of the run, not to its own (tiny) magnitude.
    if (a.columns[c].rfind("E_residual", 0) == 0) scale = std::max(scale, a.energy_scale);
    if (scale > 0 && diff > 1e-12 * scale) BOOST_TEST_MESSAGE("column " << a.columns[c] << ": " << diff / scale);
    if (scale > 0) worst = std::max(worst, diff / scale);
    else BOOST_TEST(diff == 0.0);
  }
  return worst;
}

Scene writeAndRead(const json& j, const std::string& name, const fs::path& dir) {
  const std::string text = j.dump();
  const Scene scene = parseScene(text, (dir / (name + ".json")).string());
  const ReducedModel model(scene.model);
  writeModalInput(text, scene, model, (dir / "modal").string());
  return loadScene((dir / "modal" / "scene.json").string());
}

void expectSameCrossing(const json& j, const std::string& name) {
  const fs::path dir = tempDir(name);
  const Scene built_in = parseScene(j.dump(), (dir / (name + ".json")).string());
  const Scene modal = writeAndRead(j, name, dir);
  BOOST_TEST(modal.structure_type == "modal");
  BOOST_TEST(modal.model.structure.numDofs() < built_in.model.structure.numDofs() + 1);
  const RunResult a = runScene(built_in), b = runScene(modal);
  BOOST_TEST_REQUIRE(a.ok);
  BOOST_TEST_REQUIRE(b.ok);
  BOOST_TEST(a.rows.size() > 100u);
  const double w = worstRelative(a, b);
  BOOST_TEST_MESSAGE(name << ": largest relative difference " << w);
  BOOST_TEST(w <= 1e-12, name << ": largest relative difference " << w);
}

json boxTrussScene() {
  return json::parse(R"({
    "structure": {"type": "box_truss", "bays": 12, "bay_length": 1.0, "width": 1.0,
                  "longeron": {"E": 7e10, "A": 2e-3, "Iz": 2e-6, "Iy": 2e-6, "J": 4e-6, "G": 2.6e10, "rho": 2700},
                  "web": {"E": 7e10, "A": 1e-3, "rho": 2700}, "modes": 12, "damping": {"modal_ratio": 0.01},
                  "supports": [{"node": 0, "fix": ["Ux", "Uy", "Uz"]}, {"node": 13, "fix": ["Uy", "Uz"]},
                               {"node": 12, "fix": ["Uy", "Uz"]}, {"node": 25, "fix": ["Uz"]}]},
    "rails": [{"longeron": 3}, {"longeron": 2}],
    "vehicle": {"type": "wheels", "masses": [200, 200], "offsets": [0, -1.5], "rails": [0, 1]},
    "motion": {"type": "constant_speed", "speed": 3.0},
    "loads": {"gravity": [0, 0, -9.81],
              "nodal": [{"body": "structure", "node": 6, "component": "Uy", "value": 50.0}]},
    "integrator": {"dt": 2e-3},
    "time": {"end": "exit"},
    "output": {"probes": [{"label": "bottom", "body": "structure", "node": 6, "component": "Uz"},
                          {"label": "mid", "rail": 0, "fraction": 0.5}],
               "energy": true}
  })");
}

}  // namespace

BOOST_AUTO_TEST_CASE(bridge_crossing_from_its_modes) {
  expectSameCrossing(testing::bridgeScene(), "bridge");
}

BOOST_AUTO_TEST_CASE(box_truss_crossing_from_its_modes) {
  // Two wheels on two rails, a probe and a nodal load off the rails, gravity on the
  // structure (consistent mass next to the supports: the gravity_load column, not M r).
  expectSameCrossing(boxTrussScene(), "box_truss");
}

BOOST_AUTO_TEST_CASE(box_truss_crossing_with_a_contact_offset_from_its_modes) {
  // The rails' contact offsets (rails[r].offset) are carried into the modal scene: the same
  // crossing with the wheels above and beside the longerons' axes.
  json j = boxTrussScene();
  j["rails"][0]["offset"] = {{"normal", 0.12}, {"lateral", -0.05}};
  j["rails"][1]["offset"] = {{"normal", 0.12}};
  const fs::path dir = tempDir("box_truss_offset");
  const Scene modal = writeAndRead(j, "box_truss_offset", dir);
  BOOST_TEST(modal.model.rails[0].offset.isApprox(Eigen::Vector3d(0, 0.05, 0.12)));
  expectSameCrossing(j, "box_truss_offset");
}

BOOST_AUTO_TEST_CASE(modal_masses_scale_the_shapes) {
  // The same modes given with modal masses mu_j != 1 (shapes times sqrt(mu_j), projections
  // too): read back they are normalised by 1/sqrt(mu_j). sqrt(mu) times 1/sqrt(mu) is 1 within
  // 2 eps, so the crossing agrees to the same 1e-12 (file comment).
  const fs::path dir = tempDir("scaled");
  const json j = testing::bridgeScene();
  const Scene unit = writeAndRead(j, "bridge", dir);
  const fs::path mj = dir / "modal" / "modal.json";
  json modal;
  std::ifstream(mj) >> modal;
  const int m = static_cast<int>(modal["eigenvalues"].size());
  Eigen::MatrixXd S(readMatrixMarket((dir / "modal" / "shapes.mtx").string()));
  for (int k = 0; k < m; ++k) {
    const double mu = 1.0 + 0.37 * k, c = std::sqrt(mu);
    S.col(k) *= c;
    modal["modal_masses"][k] = mu;
    for (auto& v : modal["participation"][k]) v = v.get<double>() * c;
    for (auto& v : modal["gravity_load"][k]) v = v.get<double>() * c;
  }
  writeMatrixMarket((dir / "modal" / "shapes.mtx").string(), S.sparseView(0.0, 0.0));
  std::ofstream(mj) << modal.dump(1);
  const Scene scaled = loadScene((dir / "modal" / "scene.json").string());
  const double w = worstRelative(runScene(unit), runScene(scaled));
  BOOST_TEST_MESSAGE("scaled: " << w);
  BOOST_TEST(w <= 1e-12);
}

BOOST_AUTO_TEST_CASE(bad_modal_input_names_the_file_and_field) {
  const fs::path dir = tempDir("bad");
  writeAndRead(testing::bridgeScene(), "bridge", dir);
  const fs::path mj = dir / "modal" / "modal.json";
  json good;
  std::ifstream(mj) >> good;
  auto expectError = [&](const json& modal, const std::vector<std::string>& parts) {
    std::ofstream(mj) << modal.dump(1);
    try {
      loadScene((dir / "modal" / "scene.json").string());
      BOOST_ERROR("accepted a bad modal input: " << parts[0]);
    } catch (const InputError& e) {
      for (const std::string& p : parts) BOOST_TEST(std::string(e.what()).find(p) != std::string::npos, e.what());
    }
  };
  json bad = good;
  bad["eigenvalues"][2] = -1.0;
  expectError(bad, {"modal.json", "eigenvalues[2]", ">= 0"});
  bad = good;
  bad["eigenvalues"].push_back(1e9);  // one more mode than the shapes have columns
  expectError(bad, {"shapes.mtx", "expected"});
  bad = good;
  bad["modal_masses"][0] = 0.0;
  expectError(bad, {"modal.json", "modal_masses[0]", "> 0"});
  bad = good;
  bad.erase("participation");
  expectError(bad, {"modal.json", "participation"});
  bad = good;
  bad["eigenvalues"][1] = bad["eigenvalues"][0].get<double>() * 0.5;
  expectError(bad, {"eigenvalues[1]", "ascending"});
}
