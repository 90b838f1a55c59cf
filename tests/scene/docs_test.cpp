// The documentation against the program: defaults and lists that docs/scene-format.md and
// docs/studies.md state are read from the docs here and checked against what the scene reader
// does, so that the two cannot drift apart unseen.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "flextrack/common/errors.hpp"
#include "flextrack/fe/fe_model.hpp"
#include "flextrack/track/irregularity.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/report/run_report.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;
using json = nlohmann::json;

namespace {

std::string readDoc(const std::string& name) {
  std::ifstream in(std::string(FLEXTRACK_SOURCE_DIR) + "/docs/" + name);
  BOOST_REQUIRE_MESSAGE(in, "cannot read docs/" << name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The table row of docs/scene-format.md whose first cell is `key` (in backquotes) and that
/// holds `marker` (the first such row).
std::string docRow(const std::string& doc, const std::string& key, const std::string& marker) {
  std::istringstream in(doc);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("| `" + key + "`", 0) == 0 && line.find(marker) != std::string::npos) return line;
  BOOST_FAIL("docs: no table row for `" << key << "` holding \"" << marker << "\"");
  return "";
}

/// The quoted names ("beam", ...) in `text`, in order.
std::vector<std::string> quotedNames(const std::string& text) {
  std::vector<std::string> out;
  const std::regex q("\"([a-z_0-9]+)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), q); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

/// A small pinned beam crossed by a point mass: a scene that reads, to be edited by a test.
json smallBeamScene() {
  return json::parse(R"({
    "structure": {"type": "beam", "length": 10.0, "elements": 10, "E": 2.0e11, "A": 0.01,
                  "I": 1.0e-4, "rho": 7800.0, "modes": 4},
    "vehicle": {"type": "point_mass", "mass": 100.0},
    "motion": {"type": "constant_speed", "speed": 10.0},
    "loads": {"gravity": [0.0, -9.81]},
    "integrator": {"dt": 1e-3},
    "time": {"end": 0.5}
  })");
}

std::string sceneError(const json& scene) {
  try {
    parseScene(scene.dump(), "docs_check.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// The `type` row of "structure" lists every structure type; the error of an unknown type
// lists the same ones, no more and no fewer.
BOOST_AUTO_TEST_CASE(the_structure_types_of_the_docs_are_those_of_the_reader) {
  const std::string row = docRow(readDoc("scene-format.md"), "type", "\"beam\"");
  const std::vector<std::string> documented = quotedNames(row);
  BOOST_TEST_REQUIRE(documented.size() >= 8u);
  json j = smallBeamScene();
  j["structure"]["type"] = "no_such_type";
  const std::string m = sceneError(j);
  const std::size_t p = m.find("one of ");
  BOOST_TEST_REQUIRE(p != std::string::npos, m);
  const std::vector<std::string> listed = quotedNames(m.substr(p));
  BOOST_TEST(std::set<std::string>(listed.begin(), listed.end()) ==
                 std::set<std::string>(documented.begin(), documented.end()),
             "docs: " << row << "\nreader: " << m);
}

// The documented default band of an ISO 8608 profile, written into the scene, gives the same
// profile as the default: the same doubles go into the generator, so the profile is equal bit
// for bit (its phases come from the seed, its harmonics from the band).
BOOST_AUTO_TEST_CASE(the_documented_iso8608_band_is_the_default_band) {
  const std::string row = docRow(readDoc("scene-format.md"), "\"psd\"", "iso8608");
  std::smatch m;
  const std::regex band(R"(iso8608: default 1/2\.83 = ([0-9.eE+-]+) and 1/0\.011 = ([0-9.eE+-]+))");
  BOOST_TEST_REQUIRE(std::regex_search(row, m, band), "docs: " << row);
  const double lmin = std::stod(m[1]), lmax = std::stod(m[2]);
  json j = smallBeamScene();
  j["track"]["irregularity"] = {{"type", "psd"}, {"spectrum", "iso8608"}, {"class", "C"}, {"length", 1000.0}};
  const Scene by_default = parseScene(j.dump(), "docs_check.json");
  j["track"]["irregularity"]["wavelength_min"] = lmin;
  j["track"]["irregularity"]["wavelength_max"] = lmax;
  const Scene written = parseScene(j.dump(), "docs_check.json");
  const RailProfile& a = *by_default.model.irregularity->rails[0].vertical;
  const RailProfile& b = *written.model.irregularity->rails[0].vertical;
  int differ = 0;
  for (int i = 0; i <= 1000; ++i) {
    const double sigma = 0.7 * i;  // over most of the 1000 m period
    if (a.eval(sigma).r != b.eval(sigma).r) ++differ;
  }
  BOOST_TEST(differ == 0, differ << " of 1001 points differ between the default band and the documented one ("
                                 << lmin << ", " << lmax << " m)");
}

// Every row of a Markdown table in docs/ and the README has as many cells as its header (a
// cell boundary is an unescaped '|', also inside a code span: GitHub's tables split there).
BOOST_AUTO_TEST_CASE(every_table_row_has_the_cells_of_its_header) {
  const std::regex bar(R"((^|[^\\])\|)");
  auto cells = [&](const std::string& line) {
    std::ptrdiff_t n = std::distance(std::sregex_iterator(line.begin(), line.end(), bar), std::sregex_iterator());
    return n - 1;  // "| a | b |" has 3 bars and 2 cells
  };
  for (const std::string name : {"scene-format.md", "studies.md", "python.md", "theory.md", "own-model.md",
                                 "stability.md", "benchmarks.md", "example2-calibration.md", "../README.md"}) {
    std::istringstream in(readDoc(name));
    std::ptrdiff_t header = -1;
    bool code = false;
    int line_no = 0;
    for (std::string line; std::getline(in, line);) {
      ++line_no;
      if (line.rfind("```", 0) == 0) code = !code;
      if (code || line.rfind("|", 0) != 0) {
        header = -1;
        continue;
      }
      const std::ptrdiff_t n = cells(line);
      if (header < 0) header = n;
      BOOST_TEST(n == header, name << ":" << line_no << ": " << n << " cells in a table of " << header << ": "
                                   << line.substr(0, 80));
    }
  }
}

// scene-format.md, "motion": the speed of tau is |speed|, |v0|, v_max or the mean speed of a
// table; scene_info's v and alpha (and so a sweep's cases.csv) report that speed. The expected
// speeds are those of the motions as written (v0 = 3 m/s; a table from s = 0 to 20 m over
// 4 s: 5 m/s), and alpha = pi v / (omega_1 l) with omega_1 the closed form of the pinned beam,
// pi^2 sqrt(E I / (rho A)) / l^2, which 10 consistent-mass elements reproduce to 1e-5
// (the h^4 error of the cubic element at 10 elements a half wave), so 1e-4 relative.
BOOST_AUTO_TEST_CASE(scene_info_reports_the_speed_of_tau_for_every_motion) {
  struct Motion {
    json motion;
    double v;
  };
  const std::vector<Motion> motions = {
      {{{"type", "constant_speed"}, {"speed", 7.0}}, 7.0},
      {{{"type", "constant_acceleration"}, {"v0", 3.0}, {"accel", 2.0}}, 3.0},
      {{{"type", "trapezoidal"}, {"distance", 12.0}, {"v_max", 6.0}, {"accel", 4.0}, {"decel", 4.0}}, 6.0},
      {{{"type", "table"}, {"t", {0.0, 1.0, 2.0, 4.0}}, {"s", {0.0, 4.0, 9.0, 20.0}}}, 5.0},
  };
  const double l = 10, E = 2.0e11, I = 1.0e-4, rho = 7800, A = 0.01;
  const double omega1 = std::pow(std::numbers::pi, 2) * std::sqrt(E * I / (rho * A)) / (l * l);
  for (const Motion& m : motions) {
    json j = smallBeamScene();
    j["motion"] = m.motion;
    const Scene scene = parseScene(j.dump(), "docs_check.json");
    BOOST_TEST_CONTEXT(m.motion.dump()) {
      BOOST_TEST(scene.run.tau_speed == m.v, boost::test_tools::tolerance(1e-14));
      const ReducedModel model(scene.model);
      double v = -1, alpha = -1;
      for (const auto& [k, x] : sceneNumbers(scene, model)) {
        if (k == "v [m/s]") v = x;
        if (k == "alpha") alpha = x;
      }
      BOOST_TEST(v == m.v, boost::test_tools::tolerance(1e-14));
      BOOST_TEST(alpha == std::numbers::pi * m.v / (omega1 * l), boost::test_tools::tolerance(1e-4));
    }
  }
}

// scene-format.md, type "box_truss": `added_mass_per_length` adds mass to the longerons and to
// the web; the web's bars take no bending or torsion keys. rho l of a truss is r^T M r, its
// total mass, so an added mass q [kg/m] on a member set raises it by q times the members'
// length: 4 longerons of bays x bay_length, and the web's bars summed from the node
// coordinates (independent of the mass matrices); a sum of ~100 terms, so 1e-12 relative.
BOOST_AUTO_TEST_CASE(box_truss_sections_take_the_documented_keys) {
  std::ifstream in(std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/transporter3d.json");
  const json base = json::parse(in);
  const std::string path = std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/transporter3d.json";
  const Scene s0 = parseScene(base.dump(), path);
  double web_length = 0;
  const FeModel& m = s0.model.structure;
  for (const Element& e : m.elements)
    if (e.kind == ElementKind::Bar) web_length += (m.nodes.row(e.b) - m.nodes.row(e.a)).norm();
  BOOST_TEST_REQUIRE(web_length > 0);
  const double chord = base["structure"]["bays"].get<int>() * base["structure"]["bay_length"].get<double>();
  json j = base;
  j["structure"]["longeron"]["added_mass_per_length"] = 20.0;
  const double added_longeron = parseScene(j.dump(), path).scales.structure_mass - s0.scales.structure_mass;
  BOOST_TEST(added_longeron == 4 * chord * 20.0, boost::test_tools::tolerance(1e-12));
  j = base;
  j["structure"]["web"]["added_mass_per_length"] = 10.0;
  const double added_web = parseScene(j.dump(), path).scales.structure_mass - s0.scales.structure_mass;
  BOOST_TEST(added_web == web_length * 10.0, boost::test_tools::tolerance(1e-12));
  for (const char* k : {"I", "Iz", "Iy", "J", "G"}) {
    j = base;
    j["structure"]["web"][k] = 1e-6;
    const std::string msg = sceneError(j);
    BOOST_TEST(msg.find(std::string("structure.web.") + k + ": the web of a box truss is made of bars") != std::string::npos,
               k << ": " << msg);
  }
}

// scene-format.md, "output": without output.dt or samples the rows are every integrator.dt,
// at time.start + k dt, for a fixed-step method (which also steps to each rail node the wheel
// crosses: 1 m elements at 10 m/s, every 0.1 s, points that are not written) and for an
// adaptive one (whose own steps are not written). Times are k dt to round-off (1e-12 s).
BOOST_AUTO_TEST_CASE(the_default_output_interval_is_the_documented_one) {
  const std::string row = docRow(readDoc("scene-format.md"), "dt` or `samples", "output interval");
  BOOST_TEST_REQUIRE(row.find("| `integrator.dt` |") != std::string::npos, "docs: " << row);
  for (const std::string type : {"generalized_alpha", "bdf", "gauss"}) {
    json j = smallBeamScene();
    const double dt = type == "generalized_alpha" ? 1.6e-3 : 0.02;
    j["integrator"] = {{"type", type}, {"dt", dt}};
    const Scene scene = parseScene(j.dump(), "docs_check.json");
    const ReducedModel model(scene.model);
    const RunResult r = simulate(model, scene.run);
    BOOST_TEST_CONTEXT(type) {
      BOOST_TEST_REQUIRE(r.ok, r.message);
      const double span = scene.run.t_end - scene.run.t_start;
      const std::size_t expected = static_cast<std::size_t>(std::ceil(span / dt - 1e-9)) + 1;
      BOOST_TEST(r.rows.size() == expected);
      for (std::size_t k = 0; k + 1 < r.rows.size(); ++k)
        BOOST_TEST(std::abs(r.rows[k](0) - (scene.run.t_start + k * dt)) < 1e-12);
      BOOST_TEST(r.rows.back()(0) == scene.run.t_end);
      BOOST_TEST(r.stats.steps >= static_cast<long>(expected - 1));
    }
  }
}
