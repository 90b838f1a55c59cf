// Scene reader (flextrack/scene/scene.hpp): the reference models parse to the intended models, and
// bad input gives messages naming the file, the JSON path and the offending value.

#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include "common/bridge_scene.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "flextrack/io/matrix_market.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string model(const std::string& name) {
  return std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/" + name;
}

/// A small SI scene (no nondimensional block, so no eigen-solve is needed to read it).
json baseScene() {
  return json::parse(R"({
    "structure": {"type": "beam", "length": 10.0, "elements": 10, "E": 2.0e11, "A": 0.01,
                  "I": 1.0e-4, "rho": 7800.0, "ends": "pinned-pinned", "modes": 6},
    "vehicle": {"type": "wheels", "masses": [100.0, 200.0], "offsets": [0.0, -1.5]},
    "motion": {"type": "constant_speed", "speed": 10.0},
    "loads": {"gravity": [0.0, -9.81]},
    "integrator": {"dt": 1e-3},
    "time": {"end": "exit"},
    "output": {"probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
  })");
}

/// Parse `j` and return the InputError message (fails the test if it parses).
std::string errorOf(const json& j) {
  try {
    parseScene(j.dump(2), "bad.json");
  } catch (const InputError& e) {
    return e.what();
  }
  BOOST_FAIL("expected an InputError for " + j.dump());
  return "";
}

void checkMessage(const std::string& msg, std::initializer_list<std::string> parts) {
  BOOST_TEST_INFO("message: " << msg);
  BOOST_CHECK(msg.rfind("bad.json:", 0) == 0);  // the file comes first
  for (const std::string& p : parts) {
    BOOST_TEST_INFO("expected to contain: " << p);
    BOOST_CHECK(msg.find(p) != std::string::npos);
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(base_scene_reads_si_values) {
  const Scene s = parseScene(baseScene().dump(), "base.json");
  BOOST_TEST(s.model.structure.dim == 2);
  // 11 nodes x 3 DOFs, pinned: Ux, Uy at node 0 and Uy at node 10 fixed.
  BOOST_TEST(s.model.structure.numDofs() == 30);
  BOOST_TEST(s.model.structure_modes == 6);
  BOOST_REQUIRE(s.model.wheels.size() == 2u);
  BOOST_TEST(s.model.vehicle.nodes(1, 0) == -1.5);
  BOOST_TEST(s.scales.vehicle_mass == 300.0);
  BOOST_TEST(s.scales.wheel_spacing == 1.5);
  BOOST_TEST(s.scales.length == 10.0);
  // rho l = rho A l = 7800 * 0.01 * 10.
  BOOST_TEST(s.scales.structure_mass == 780.0, boost::test_tools::tolerance(1e-12));
  // "exit": the rear wheel (offset -1.5) reaches s + offset = l at t = 11.5 m / 10 m/s.
  BOOST_TEST(s.end_at_exit);
  BOOST_TEST(s.run.t_end == 1.15, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(s.run.tau_length == 10.0);
  BOOST_TEST(s.run.tau_speed == 10.0);
  BOOST_REQUIRE(s.run.probes.size() == 1u);
  BOOST_TEST(s.run.probes[0].position == 5.0);
  BOOST_TEST(s.run.probes[0].component == static_cast<int>(Uy));  // gravity axis
  // Approach covers the rear wheel at t = 0 (1.5 m before the rail), exit the front wheel at
  // t_end (s = 11.5: 1.5 m past the end), each plus a 1% of l margin.
  BOOST_TEST(s.model.rails[0].approach_length == 1.6, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(s.model.rails[0].exit_length == 1.6, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(s.wheel_weights.size() == 2u);
  BOOST_TEST(s.wheel_weights[1] == 200.0 * 9.81, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(!s.moving_force);
}

BOOST_AUTO_TEST_CASE(example1_nondimensional_parameters) {
  const Scene s = loadScene(model("example1.json"));
  // Independent check of omega_1: Euler-Bernoulli pinned-pinned beam (pi/l)^2 sqrt(EI/rho).
  // 40 Hermite elements over-estimate omega_1 by ~1e-7 relative (error ~ (h/l)^4 / 1000).
  const double EI = 2.1e11 * 0.01, rho = 1000.0, l = 20.0;
  const double w1 = std::pow(kPi / l, 2) * std::sqrt(EI / rho);
  BOOST_TEST(s.scales.omega1 == w1, boost::test_tools::tolerance(1e-5));
  BOOST_TEST(s.scales.structure_mass == rho * l, boost::test_tools::tolerance(1e-12));
  // alpha = pi v / (omega_1 l) = 0.25 -> v; mu = 0.2 -> m = 0.2 rho l; gamma = 0.1 -> b = 2 m.
  BOOST_TEST(s.scales.speed == 0.25 * s.scales.omega1 * l / kPi, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(s.scales.vehicle_mass == 0.2 * rho * l, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(s.scales.wheel_spacing == 2.0, boost::test_tools::tolerance(1e-12));
  BOOST_REQUIRE(s.model.wheels.size() == 2u);
  BOOST_TEST(s.model.vehicle.M.diagonal().sum() == 2 * 0.2 * rho * l, boost::test_tools::tolerance(1e-12));
  // Ends when the rear wheel leaves: tau_end = 1 + gamma.
  BOOST_TEST(s.run.t_end * s.scales.speed / l == 1.1, boost::test_tools::tolerance(1e-9));
  BOOST_TEST((s.model.structure_damping.kind == DampingSpec::Kind::Modal));
  BOOST_TEST(s.model.structure_damping.ratio == 0.01);
  BOOST_TEST((s.run.initial.kind == InitialState::Kind::Static));
  BOOST_TEST(s.run.integrator.dt == s.run.t_end / 4000, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(s.run.output_dt == s.run.t_end / 400, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(figure3_variants_parse) {
  int count = 0;
  for (const char* a : {"0.25", "0.5"})
    for (const char* mu : {"0", "0.2", "0.5"})
      for (const char* g : {"0", "0.1", "0.2"}) {
        const std::string name = std::string("example1_alpha") + a + "_mu" + mu + "_gamma" + g + ".json";
        BOOST_TEST_CONTEXT(name) {
          const Scene s = loadScene(model(name));
          BOOST_TEST(s.scales.alpha == std::stod(a));
          BOOST_TEST(s.scales.gamma == std::stod(g));
          BOOST_TEST(s.model.wheels.size() == (std::stod(g) == 0 ? 1u : 2u));
          const bool force = std::stod(mu) == 0;
          BOOST_TEST(s.moving_force == force);
          // Moving force: the weight of mu = 0.2 as nodal loads on the wheels, inertia ~ 0.
          const double weight = 0.2 * 20000.0 * 9.81;
          if (force) {
            double sum = 0;
            for (const NodalLoad& nl : s.model.loads) sum += nl.value;
            const double tiny = s.model.vehicle.M.diagonal().sum();
            // Total downward force = nodal loads + gravity on the vanishing mass = m g.
            BOOST_TEST(-(sum - tiny / 2 * 9.81) == weight, boost::test_tools::tolerance(1e-12));
            BOOST_TEST(tiny < 1e-6 * 0.2 * 20000.0);
          } else {
            BOOST_TEST(s.model.loads.empty());
          }
          ++count;
        }
      }
  BOOST_TEST(count == 18);
}

BOOST_AUTO_TEST_CASE(every_reference_model_parses) {
  // Whatever is in reference_models/ (including scenes written by other tools) must load, and
  // reach a time span and at least one wheel on a rail.
  int count = 0;
  for (const auto& entry : fs::directory_iterator(std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models")) {
    if (entry.path().extension() != ".json") continue;
    BOOST_TEST_CONTEXT(entry.path().filename().string()) {
      Scene s;
      BOOST_CHECK_NO_THROW(s = loadScene(entry.path().string()));
      BOOST_TEST(s.run.t_end > s.run.t_start);
      BOOST_TEST(!s.model.wheels.empty());
      BOOST_TEST(s.model.structure_modes >= 1);
      ++count;
    }
  }
  BOOST_TEST(count >= 20);  // example1 + 18 Fig. 3 variants + transporter3d (+ example2 files)
}

BOOST_AUTO_TEST_CASE(transporter3d_parses) {
  const Scene s = loadScene(model("transporter3d.json"));
  BOOST_TEST(s.model.structure.dim == 3);
  BOOST_TEST(s.structure_type == "box_truss");
  BOOST_TEST(s.vehicle_type == "frame");
  BOOST_REQUIRE(s.model.rails.size() == 2u);
  BOOST_TEST(s.model.rails[0].elements.size() == 10u);
  BOOST_REQUIRE(s.model.wheels.size() == 4u);
  BOOST_TEST(s.model.vehicle_modes == 6);
  BOOST_TEST(s.model.structure_modes == 20);
  // Wheels sit on the top longerons (z = width = 2 m): left on longeron 3 (y = 0), right on 2.
  for (int k = 0; k < 4; ++k) {
    const int node = s.model.wheels[k].node;
    BOOST_TEST(s.model.vehicle.nodes(node, 2) == 2.0);
    BOOST_TEST(s.model.vehicle.nodes(node, 1) == (k % 2 == 0 ? 0.0 : 2.0));
  }
  // Payload probe resolves the named node; the payload mass is in the vehicle's M.
  BOOST_REQUIRE(s.run.probes.size() == 3u);
  BOOST_TEST(static_cast<int>(s.run.probes[2].kind) == static_cast<int>(Probe::Kind::VehicleDof));
  BOOST_TEST(s.scales.vehicle_mass > 500.0);
  BOOST_TEST(s.run.t_end == 40.0);
}

BOOST_AUTO_TEST_CASE(bad_inputs_name_path_and_value) {
  {
    json j = baseScene();
    j["structure"]["lenght"] = 10.0;
    checkMessage(errorOf(j), {"structure.lenght", "unknown key", "did you mean \"length\""});
  }
  {
    json j = baseScene();
    j["structure"].erase("length");
    checkMessage(errorOf(j), {"structure.length", "missing"});
  }
  {
    json j = baseScene();
    j["structure"]["E"] = -2.0e11;
    checkMessage(errorOf(j), {"structure.E", "-2", "> 0"});
  }
  {
    json j = baseScene();
    j["structure"]["elements"] = "ten";
    checkMessage(errorOf(j), {"structure.elements", "\"ten\"", "integer"});
  }
  {
    json j = baseScene();
    j["structure"]["type"] = "beem";
    checkMessage(errorOf(j), {"structure.type", "\"beem\"", "did you mean \"beam\""});
  }
  {
    json j = baseScene();
    j["vehicle"]["masses"] = {100.0, 0.0};
    checkMessage(errorOf(j), {"vehicle.masses[1]", "found 0", "> 0"});
  }
  {
    json j = baseScene();
    j["vehicle"]["masses"] = {100.0};
    checkMessage(errorOf(j), {"vehicle.masses", "2 masses"});
  }
  {
    json j = baseScene();
    j["time"] = {{"start", 1.0}, {"end", 0.5}};
    checkMessage(errorOf(j), {"time.end", "0.5", "> time.start"});
  }
  {
    json j = baseScene();
    j["structure"]["modes"] = 500;
    checkMessage(errorOf(j), {"structure.modes", "500", "at most 30"});
  }
  {
    json j = baseScene();
    j["integrator"]["dt"] = 0.0;
    checkMessage(errorOf(j), {"integrator.dt", "found 0"});
  }
  {
    json j = baseScene();
    j["output"]["probes"][0]["fraction"] = 1.5;
    checkMessage(errorOf(j), {"output.probes[0].fraction", "1.5", "[0, 1]"});
  }
  {
    json j = baseScene();
    j["structure"]["supports"] = json::array({{{"node", 99}, {"fix", {"Ux"}}}});
    checkMessage(errorOf(j), {"structure.supports[0].node", "99", "[0, 11)"});
  }
  {
    json j = baseScene();
    j["loads"]["gravity"] = {0.0, -9.81, 1.0};
    checkMessage(errorOf(j), {"loads.gravity", "gz = 0"});
  }
  {
    json j = baseScene();
    j["vehicel"] = j["vehicle"];
    checkMessage(errorOf(j), {"vehicel", "did you mean \"vehicle\""});
  }
  {
    json j = baseScene();
    j["vehicle"]["rails"] = {0, 3};
    checkMessage(errorOf(j), {"vehicle.rails[1]", "3", "rail index"});
  }
  {
    json j = baseScene();
    j["nondimensional"] = {{"mu", 0.0}};
    j["vehicle"].erase("masses");
    checkMessage(errorOf(j), {"nondimensional.load_mu", "missing"});
  }
  {
    json j = baseScene();
    j["nondimensional"] = {{"mu", 0.2}};
    checkMessage(errorOf(j), {"vehicle.masses", "nondimensional.mu"});
  }
  {
    json j = baseScene();
    j["output"]["probes"][0]["component"] = "Uz";
    checkMessage(errorOf(j), {"output.probes[0].component", "\"Uz\"", "\"Uy\""});
  }
  {
    json j = baseScene();
    j["motion"] = {{"type", "trapezoidal"}, {"distance", 5.0}, {"v_max", 1.0}, {"accel", 1.0}, {"decel", 1.0}};
    // Stops after 5 m: the rear wheel (offset -1.5) never leaves the 10 m beam.
    checkMessage(errorOf(j), {"time.end", "never takes wheel"});
  }
  {
    json j = baseScene();
    j["rails"] = json::array({{{"along", "beam"}, {"approach", 0.5}}});
    checkMessage(errorOf(j), {"rails[0].approach", "0.5", "at least 1.5"});
  }
}

BOOST_AUTO_TEST_CASE(malformed_json_reports_line_and_column) {
  // Line 3 has no comma before "vehicle": the parser stops at the end of the offending token,
  // the closing quote of "vehicle" in column 11 (columns count from 1).
  const std::string text = "{\n  \"structure\": {}\n  \"vehicle\": {}\n}\n";
  try {
    parseScene(text, "broken.json");
    BOOST_FAIL("malformed JSON accepted");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    BOOST_TEST_INFO(msg);
    BOOST_CHECK(msg.rfind("broken.json:line 3, column 11:", 0) == 0);
    BOOST_CHECK(msg.find("malformed JSON") != std::string::npos);
  }
}

BOOST_AUTO_TEST_CASE(overflowing_number_is_reported_at_its_json_path) {
  const std::string text = "{\n  \"structure\": {\"E\": 1e999}\n}\n";
  try {
    parseScene(text, "big.json");
    BOOST_FAIL("1e999 accepted");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    BOOST_TEST_INFO(msg);
    BOOST_CHECK(msg.rfind("big.json:structure.E: found 1e999, expected a finite number", 0) == 0);
  }
}

BOOST_AUTO_TEST_CASE(missing_file_is_an_input_error) {
  BOOST_CHECK_THROW(loadScene("/nonexistent/scene.json"), InputError);
}

BOOST_AUTO_TEST_CASE(line_column_of_offsets) {
  const std::string text = "ab\ncd\n\nx";
  int line = 0, col = 0;
  lineColumn(text, 0, line, col);
  BOOST_TEST((line == 1 && col == 1));
  lineColumn(text, 4, line, col);  // 'd'
  BOOST_TEST((line == 2 && col == 2));
  lineColumn(text, 7, line, col);  // 'x'
  BOOST_TEST((line == 4 && col == 1));
}

BOOST_AUTO_TEST_CASE(nearest_key_suggestion) {
  BOOST_TEST(editDistance("kitten", "sitting") == 3);
  BOOST_TEST(editDistance("", "abc") == 3);
  BOOST_TEST(editDistance("same", "same") == 0);
  const std::vector<std::string> keys{"length", "elements", "modes", "damping"};
  BOOST_TEST(nearestKey("lenght", keys) == "length");
  BOOST_TEST(nearestKey("element", keys) == "elements");
  BOOST_TEST(nearestKey("zzzzzzzz", keys) == "");
}

BOOST_AUTO_TEST_CASE(matrix_market_structure_paths_are_relative_to_the_scene) {
  const fs::path dir = fs::path(FLEXTRACK_BINARY_DIR) / "scene_test_mm";
  fs::create_directories(dir);
  BeamSection sec;
  sec.E = 2e11;
  sec.A = 0.01;
  sec.Iz = 1e-4;
  sec.rho = 7800;
  const FeModel beam = makeBeam(2, 10.0, 8, sec, MassKind::Consistent, BeamEnds::PinnedPinned);
  writeFeModel(beam, (dir / "m.mtx").string(), (dir / "k.mtx").string(), (dir / "mesh.json").string());
  json j = baseScene();
  j["structure"] = {{"type", "matrix_market"}, {"mass", "m.mtx"}, {"stiffness", "k.mtx"},
                    {"mesh", "mesh.json"}, {"modes", 5}};
  j["rails"] = json::array({{{"nodes", {0, 8}}}});
  const fs::path scene = dir / "scene.json";
  std::ofstream(scene) << j.dump(2);
  const Scene s = loadScene(scene.string());
  BOOST_TEST(s.model.structure.numDofs() == beam.numDofs());
  BOOST_TEST(s.model.rails[0].elements.size() == 8u);
  BOOST_TEST((s.model.structure.K - beam.K).norm() <= 1e-12 * beam.K.norm());
  // A missing matrix file is reported at its JSON path with the resolved location.
  j["structure"]["mass"] = "nope.mtx";
  std::ofstream(scene) << j.dump(2);
  try {
    loadScene(scene.string());
    BOOST_FAIL("missing matrix accepted");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    BOOST_TEST_INFO(msg);
    BOOST_CHECK(msg.find("structure.mass") != std::string::npos);
    BOOST_CHECK(msg.find("nope.mtx") != std::string::npos);
  }
}

// A value quoted in a message is shortened to about 60 characters; a path keeps its file name
// wherever the tree lives (a shortening that cuts the end off loses it in a checkout in a deep
// folder, and bad_input_test's mm_file_missing then fails). Synthetic paths, independent of the
// checkout.
BOOST_AUTO_TEST_CASE(long_values_in_messages_keep_the_file_name) {
  std::string deep = "/tmp";
  for (int k = 0; k < 8; ++k) deep += "/very_long_directory_name_" + std::to_string(k);
  json j = baseScene();
  j["structure"] = {{"type", "matrix_market"}, {"mass", deep + "/no_such_file.mtx"}, {"stiffness", "k.mtx"},
                    {"mesh", "mesh.json"}};
  const std::string msg = errorOf(j);
  checkMessage(msg, {"structure.mass", "found \"/tmp/very_lo", "...", "/no_such_file.mtx\", expected an existing file"});
  // The quoted value is short: the head, the ellipsis and the file name, not the whole path.
  const std::size_t from = msg.find("found \""), to = msg.find("\", expected");
  BOOST_REQUIRE(from != std::string::npos && to != std::string::npos);
  BOOST_TEST(to + 1 - (from + 6) <= 60u);
  // A file name longer than the limit is kept whole.
  const std::string name(80, 'n');
  j["structure"]["mass"] = deep + "/" + name + ".mtx";
  checkMessage(errorOf(j), {"structure.mass", "/" + name + ".mtx\", expected an existing file"});
  // Values without a path keep their head (arrays and plain strings alike).
  j = baseScene();
  j["structure"]["type"] = std::string(100, 'b');
  checkMessage(errorOf(j), {"structure.type", "found \"" + std::string(56, 'b') + "...,"});
  j = baseScene();
  j["loads"]["gravity"] = json::array();
  for (int k = 0; k < 40; ++k) j["loads"]["gravity"].push_back(k);
  checkMessage(errorOf(j), {"loads.gravity", "found [0,1,2,3", "..."});
}

BOOST_AUTO_TEST_CASE(duplicate_keys_are_errors) {
  json j = baseScene();
  std::string text = j.dump();
  // Insert a second "length" into the structure object.
  const std::string key = "\"length\":10.0";
  BOOST_REQUIRE(text.find(key) != std::string::npos);
  text.replace(text.find(key), key.size(), key + ",\"length\":12.0");
  try {
    parseScene(text, "dup.json");
    BOOST_FAIL("duplicate key accepted");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    BOOST_TEST_INFO(msg);
    BOOST_CHECK(msg.find("dup.json:structure.length: duplicate key \"length\"") != std::string::npos);
  }
  // Inside an array element the index is part of the path.
  text = R"({"output": {"probes": [{"label": "a"}, {"label": "b", "rail": 0, "rail": 1}]}})";
  try {
    parseScene(text, "dup.json");
    BOOST_FAIL("duplicate key accepted");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    BOOST_TEST_INFO(msg);
    BOOST_CHECK(msg.find("dup.json:output.probes[1].rail: duplicate key") != std::string::npos);
  }
}

namespace {

FrameVehicleSpec frameSpec() {
  FrameVehicleSpec f;
  f.left_front = Eigen::Vector3d(0, 0, 2);
  f.right_front = Eigen::Vector3d(0, 2, 2);
  f.direction = Eigen::Vector3d::UnitX();
  f.up = Eigen::Vector3d::UnitZ();
  f.wheelbase = 3;
  f.elements_per_member = 2;
  BeamSection s;
  s.E = 2.1e11;
  s.A = 3e-3;
  s.Iz = s.Iy = 5e-6;
  s.J = 1e-5;
  s.G = 8.1e10;
  s.rho = 7850;
  f.chassis = s;
  s.A = 2e-3;
  s.Iz = s.Iy = 2e-6;
  s.J = 4e-6;
  f.mast = s;
  f.mast_height = 2;
  f.arm_length = 1.5;
  f.payload_mass = 500;
  f.payload_inertia = 20;
  f.wheel_mass = 10;
  return f;
}

}  // namespace

BOOST_AUTO_TEST_CASE(frame_vehicle_geometry_mass_and_restraint) {
  const FrameVehicleSpec spec = frameSpec();
  const FrameVehicle fv = makeFrameVehicle(spec);
  const FeModel& m = fv.model;
  BOOST_TEST(m.dim == 3);
  // 4 corners, 1 middle node on each of the 5 chassis members, mast top + middle, tip + middle.
  BOOST_TEST(m.numNodes() == 13);
  BOOST_TEST(m.numDofs() == 78);
  BOOST_REQUIRE(fv.wheel_nodes.size() == 4u);
  BOOST_TEST((m.nodes.row(fv.wheel_nodes[3]) - Eigen::RowVector3d(-3, 2, 2)).norm() == 0.0);
  // Mast base at mid wheelbase on the centre line, mast 2 m up, arm 1.5 m forward.
  BOOST_TEST((m.nodes.row(fv.payload_node) - Eigen::RowVector3d(0, 1, 4)).norm() < 1e-14);
  // Mass for a rigid x translation: member lengths times mass per length, plus the payload
  // and the four wheel masses: chassis 2 x 3 m sides + 3 x 2 m cross members.
  Eigen::VectorXd r = Eigen::VectorXd::Zero(m.numDofs());
  for (int n = 0; n < m.numNodes(); ++n) r(m.dof(n, Ux)) = 1;
  const double expected = 7850 * 3e-3 * 12.0 + 7850 * 2e-3 * 3.5 + 500 + 4 * 10;
  BOOST_TEST(r.dot(m.M * r) == expected, boost::test_tools::tolerance(1e-12));
  // A rigid rotation about z (u = theta x x, nodal rotations theta) is strain free:
  // |K u| at round-off of |K| |u| (1e-10 for ~1e9 stiffness entries, 13 nodes).
  const Eigen::Vector3d theta(0.3, -0.2, 0.1);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.numDofs());
  for (int n = 0; n < m.numNodes(); ++n) {
    const Eigen::Vector3d x = m.nodes.row(n).transpose();
    const Eigen::Vector3d t = theta.cross(x);
    for (int c = 0; c < 3; ++c) {
      u(m.dof(n, c)) = t(c);
      u(m.dof(n, 3 + c)) = theta(c);
    }
  }
  const Eigen::MatrixXd K = Eigen::MatrixXd(m.K);
  BOOST_TEST((K * u).norm() <= 1e-10 * K.norm() * u.norm());
  // Wheels held (their 12 translations): the rest is restrained, K_ii positive definite.
  std::vector<int> held;
  for (int w : fv.wheel_nodes)
    for (int c = 0; c < 3; ++c) held.push_back(m.dof(w, c));
  std::vector<int> free;
  for (int d = 0; d < m.numDofs(); ++d)
    if (std::find(held.begin(), held.end(), d) == held.end()) free.push_back(d);
  Eigen::MatrixXd Kii(free.size(), free.size());
  for (std::size_t i = 0; i < free.size(); ++i)
    for (std::size_t j = 0; j < free.size(); ++j) Kii(i, j) = K(free[i], free[j]);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Kii).eigenvalues();
  BOOST_TEST(ev.minCoeff() > 1e-9 * ev.maxCoeff());
}

BOOST_AUTO_TEST_CASE(frame_vehicle_rejects_bad_geometry) {
  FrameVehicleSpec f = frameSpec();
  f.elements_per_member = 3;
  BOOST_CHECK_THROW(makeFrameVehicle(f), std::invalid_argument);
  f = frameSpec();
  f.up = Eigen::Vector3d(1, 0, 0);  // along the travel direction
  BOOST_CHECK_THROW(makeFrameVehicle(f), std::invalid_argument);
  f = frameSpec();
  f.right_front = Eigen::Vector3d(1, 2, 2);  // front wheels at different stations
  BOOST_CHECK_THROW(makeFrameVehicle(f), std::invalid_argument);
  f = frameSpec();
  f.wheelbase = -1;
  BOOST_CHECK_THROW(makeFrameVehicle(f), std::invalid_argument);
}

// A vehicle may run backwards from past the far end. The wheel set {0, -2.5, -10.5, -13} m is
// its own mirror image (x -> -13 - x), and the pinned-pinned beam is symmetric about
// midspan: starting at s0 = l + 14.01 with v = -20 m/s is the mirror image of starting at
// s0 = -1.01 with v = +20 m/s, so "exit" (every wheel past sigma = 0) comes at the same time,
// (l + 14.01) / 20 s, and the midspan deflection histories agree. They differ by the
// round-off of the mirrored assembly and contact stencils and of the switch times (bisection
// to ~1e-15 s): 1e-9 of the peak deflection leaves a margin of ~1e3 over that (measured:
// < 1e-13 m on a peak of 0.09 m). The 0.01 m keeps the switch points off the step grid:
// a switch point on a grid point falls, by round-off, at the end of one step in one run and
// just before it in the other; the generalized-alpha restart there then differs by ~1e-7
// of the deflection, a time-discretisation difference, not a fault of the backward run.
BOOST_AUTO_TEST_CASE(backward_from_the_far_end_mirrors_the_forward_run) {
  json j = flextrack::testing::bridgeScene();
  j["motion"]["s0"] = -1.01;
  const Scene fwd = parseScene(j.dump(), "forward.json");
  j["motion"]["speed"] = -20.0;
  j["motion"]["s0"] = 44.01;
  const Scene bwd = parseScene(j.dump(), "backward.json");
  BOOST_TEST(fwd.run.t_end == 44.01 / 20.0, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(bwd.run.t_end == 44.01 / 20.0, boost::test_tools::tolerance(1e-9));
  const RunResult rf = simulate(ReducedModel(fwd.model), fwd.run);
  const RunResult rb = simulate(ReducedModel(bwd.model), bwd.run);
  BOOST_REQUIRE(rf.ok);
  BOOST_REQUIRE(rb.ok);
  BOOST_REQUIRE(rf.rows.size() == rb.rows.size());
  double peak = 0, diff = 0;
  for (std::size_t i = 0; i < rf.rows.size(); ++i) {
    peak = std::max(peak, std::abs(rf.rows[i](3)));
    diff = std::max(diff, std::abs(rf.rows[i](3) - rb.rows[i](3)));
  }
  BOOST_TEST_INFO("peak " << peak << " m, largest difference " << diff << " m");
  BOOST_TEST(peak > 1e-3);  // 80 t on a 30 m span: ~ 1 cm, not nothing
  BOOST_TEST(diff <= 1e-9 * peak);
}

// Axle loads as engineers get them from a load model, in kN or N, instead of
// masses: m_k = F_k / |g|. 4 axles of 200, 200, 160, 160 kN under g = 9.81 m/s^2.
BOOST_AUTO_TEST_CASE(axle_loads_in_kN_or_N) {
  auto scene = [](const std::string& loads) {
    return parseScene(R"({
  "structure": {"type": "beam", "length": 30.0, "elements": 30, "E": 2.0e11, "A": 0.5, "I": 0.05,
                "rho": 7800.0},
  "vehicle": {"type": "wheels", "axle_loads": )" + loads + R"(, "offsets": [0, -2.5, -10, -12.5]},
  "motion": {"type": "constant_speed", "speed": 20.0},
  "loads": {"gravity": [0.0, -9.81]},
  "integrator": {"dt": 1e-3},
  "time": {"end": 0.1}
})",
                      "axle_loads.json");
  };
  const double kN[4] = {200, 200, 160, 160};
  for (const std::string& loads : {std::string(R"({"kN": [200, 200, 160, 160]})"),
                                   std::string(R"({"N": [200e3, 200e3, 160e3, 160e3]})")}) {
    const Scene s = scene(loads);
    BOOST_REQUIRE_EQUAL(s.wheel_weights.size(), 4u);
    for (int k = 0; k < 4; ++k) BOOST_TEST(s.wheel_weights[k] == kN[k] * 1e3, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(s.scales.vehicle_mass == 720e3 / 9.81, boost::test_tools::tolerance(1e-12));
  }
}


BOOST_AUTO_TEST_CASE(probe_quantities_parse_and_bad_ones_are_named) {
  json j = baseScene();
  j["output"]["probes"].push_back({{"label", "mid_v"}, {"rail", 0}, {"fraction", 0.5}, {"quantity", "velocity"}});
  j["output"]["probes"].push_back(
      {{"label", "wheel_a"}, {"body", "vehicle"}, {"node", 0}, {"component", "Uy"}, {"quantity", "acceleration"}});
  const Scene s = parseScene(j.dump(2), "ok.json");
  BOOST_REQUIRE(s.run.probes.size() == 3u);
  BOOST_TEST(static_cast<int>(s.run.probes[0].quantity) == static_cast<int>(Probe::Quantity::Displacement));
  BOOST_TEST(static_cast<int>(s.run.probes[1].quantity) == static_cast<int>(Probe::Quantity::Velocity));
  BOOST_TEST(static_cast<int>(s.run.probes[2].quantity) == static_cast<int>(Probe::Quantity::Acceleration));
  j["output"]["probes"][1]["quantity"] = "jerk";
  checkMessage(errorOf(j), {"output.probes[1].quantity", "\"jerk\"", "\"velocity\""});
}
