// ModelSpec::prune_phi1: a model that keeps only the rows of phi_1 a run reads (rail DOFs and
// structure probes) gives the same history as one that keeps the whole phi_1, BIT FOR BIT:
// every number a run computes from phi_1 is either a copied row (phi1b, probe rows) or was
// computed at the build from the whole phi_1 by the same expression in both models (the
// gravity and load projections, each mode's peak translation, phi_1^T M_1 r for the momentum
// balance). Nothing is recomputed from different data, so no round-off may differ.

#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include "common/bridge_scene.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/algorithm/static_response.hpp"

using namespace flextrack;

namespace {

void expectSameHistory(const nlohmann::json& j, const std::string& name) {
  Scene scene = parseScene(j.dump(), name);
  const ReducedModel full(scene.model);
  ModelSpec pruned_spec = scene.model;
  pruned_spec.prune_phi1 = true;
  pruned_spec.phi1_rows = phi1RowsForRun(scene.model.structure, scene.run);
  const ReducedModel pruned(pruned_spec);
  BOOST_TEST(pruned.phi1Pruned());
  BOOST_TEST(pruned.structureModes().phi.rows() == 0);
  BOOST_TEST(full.structureModes().phi.rows() == scene.model.structure.numDofs());
  const RunResult a = simulate(full, scene.run);
  const RunResult b = simulate(pruned, scene.run);
  BOOST_TEST_REQUIRE(a.ok);
  BOOST_TEST_REQUIRE(b.ok);
  BOOST_TEST(a.columns == b.columns, boost::test_tools::per_element());
  BOOST_TEST_REQUIRE(a.rows.size() == b.rows.size());
  double worst = 0;
  for (std::size_t k = 0; k < a.rows.size(); ++k) worst = std::max(worst, (a.rows[k] - b.rows[k]).cwiseAbs().maxCoeff());
  BOOST_TEST(worst == 0.0, name << ": largest history difference " << worst);
}

}  // namespace

BOOST_AUTO_TEST_CASE(bridge_from_the_static_state_with_a_structure_probe) {
  nlohmann::json j = testing::bridgeScene();
  // A structure-DOF probe off the rail rows? On a beam every node is a rail node; the probe
  // row is kept either way. Energy and momentum columns read the precomputed projections.
  j["output"]["probes"].push_back({{"label", "node3"}, {"body", "structure"}, {"node", 3}, {"component", "Uy"}});
  j["output"]["energy"] = true;
  j["output"]["momentum"] = true;
  expectSameHistory(j, "bridge_static.json");
}

BOOST_AUTO_TEST_CASE(truss_with_an_initial_mode_and_a_probe_off_the_rails) {
  // transporter3d-like box truss: its rails run on two longerons, the probe sits on a third
  // (a row that only phi1_rows keeps), the initial state is a mode (its peak translation is
  // searched over every node at the build).
  const nlohmann::json j = nlohmann::json::parse(R"({
    "structure": {"type": "box_truss", "bays": 12, "bay_length": 1.0, "width": 1.0,
                  "longeron": {"E": 7e10, "A": 2e-3, "Iz": 2e-6, "Iy": 2e-6, "J": 4e-6, "G": 2.6e10, "rho": 2700},
                  "web": {"E": 7e10, "A": 1e-3, "rho": 2700}, "modes": 10,
                  "supports": [{"node": 0, "fix": ["Ux", "Uy", "Uz"]}, {"node": 13, "fix": ["Uy", "Uz"]},
                               {"node": 12, "fix": ["Uy", "Uz"]}, {"node": 25, "fix": ["Uz"]}]},
    "rails": [{"longeron": 3}, {"longeron": 2}],
    "vehicle": {"type": "point_mass", "mass": 50.0},
    "motion": {"type": "constant_speed", "speed": 2.0},
    "initial": {"type": "mode", "mode": 1, "amplitude": 0.001},
    "integrator": {"dt": 5e-3},
    "time": {"end": 2.0},
    "output": {"probes": [{"label": "bottom", "body": "structure", "node": 6, "component": "Uz"}],
               "energy": true}
  })");
  expectSameHistory(j, "truss_mode.json");
}

BOOST_AUTO_TEST_CASE(a_pruned_row_is_refused_not_read) {
  Scene scene = parseScene(testing::bridgeScene().dump(), "bridge.json");
  scene.model.prune_phi1 = true;
  const ReducedModel m(scene.model);
  // Every beam node is a rail node: all rows kept; a box truss has rows off the rails.
  BOOST_CHECK_NO_THROW(m.phi1Row(0));
  BOOST_CHECK_THROW(m.phi1Row(-1), std::out_of_range);
  BOOST_CHECK_THROW(m.phi1Row(scene.model.structure.numDofs()), std::out_of_range);
}

BOOST_AUTO_TEST_CASE(static_response_is_the_same_on_a_pruned_model) {
  // StaticResponse reads phi_1 only through phi1b (the same code for both models): the same
  // numbers bit for bit.
  Scene scene = parseScene(testing::bridgeScene().dump(), "bridge.json");
  const ReducedModel full(scene.model);
  scene.model.prune_phi1 = true;
  const ReducedModel pruned(scene.model);
  const StaticResponse sa(full, scene.wheel_weights), sb(pruned, scene.wheel_weights);
  const ProbeStatics a = sa.probe(scene.run.probes[0]), b = sb.probe(scene.run.probes[0]);
  BOOST_TEST_REQUIRE(a.available);
  BOOST_TEST(a.envelope == b.envelope);
  BOOST_TEST(a.reduced == b.reduced);
  BOOST_TEST(a.self_weight == b.self_weight);
  BOOST_TEST(a.self_weight_kept == b.self_weight_kept);
}
