// Tests of the outputs of the envelope along the deck (flextrack/report/envelope_output.hpp) and
// of its scene keys (output.envelope, acceleration_cutoff; docs/scene-format.md): envelope.csv
// read back against the envelope, its incomplete twin, the summary's deck acceleration and
// margin against the envelope, and the errors of bad keys.
#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/bridge_scene.hpp"
#include "flextrack/report/envelope_output.hpp"
#include "flextrack/report/output.hpp"
#include "flextrack/scene/scene.hpp"

using namespace flextrack;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const fs::path kWork = fs::path(FLEXTRACK_BINARY_DIR) / "envelope_output_test";

std::string refused(const json& scene) {
  try {
    parseScene(scene.dump(), "bridge.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

std::vector<std::vector<std::string>> readCsv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> out;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    out.push_back(cells);
  }
  return out;
}

struct Run {
  Scene scene;
  std::unique_ptr<ReducedModel> model;
  std::unique_ptr<DeckEnvelope> deck;
  RunResult result;
};

Run run(const json& envelope) {
  json j = testing::bridgeScene();
  j["output"]["envelope"] = envelope;
  Run r{parseScene(j.dump(), "bridge.json"), nullptr, nullptr, {}};
  r.model = std::make_unique<ReducedModel>(r.scene.model);
  BOOST_REQUIRE(r.scene.envelope);
  r.deck = std::make_unique<DeckEnvelope>(*r.model, *r.scene.envelope);
  HistoryRecorder history;
  r.result = simulate(*r.model, r.scene.run, {&history, r.deck.get()});  // the history's rows are moved to result.rows
  BOOST_REQUIRE_MESSAGE(r.result.ok, r.result.message);
  return r;
}

}  // namespace

BOOST_AUTO_TEST_CASE(bad_envelope_and_cutoff_keys_are_refused) {
  json j = testing::bridgeScene();
  j["output"]["envelope"] = {{"every", 0}};
  std::string m = refused(j);
  BOOST_TEST(m.find("bridge.json:output.envelope.every: found 0, expected an integer >= 1") != std::string::npos, m);
  j["output"]["envelope"] = {{"every", 2.5}};
  m = refused(j);
  BOOST_TEST(m.find("output.envelope.every: found 2.5") != std::string::npos, m);
  j["output"]["envelope"] = {{"deck", "gravel"}};
  m = refused(j);
  BOOST_TEST(m.find("output.envelope.deck: found \"gravel\"") != std::string::npos, m);
  j["output"]["envelope"] = {{"acceleration_cutoff", "en1991"}};
  m = refused(j);
  BOOST_TEST(m.find("output.envelope.acceleration_cutoff: found \"en1991\"") != std::string::npos, m);
  j["output"]["envelope"] = {{"acceleration_cutoff", {{"Hz", -30}}}};
  m = refused(j);
  BOOST_TEST(m.find("output.envelope.acceleration_cutoff.Hz: found -30") != std::string::npos, m);
  j = testing::bridgeScene();
  j["output"]["probes"][0]["acceleration_cutoff"] = "en1990";  // on a displacement probe
  m = refused(j);
  BOOST_TEST(m.find("output.probes[0].acceleration_cutoff: applies to a structure acceleration only") !=
                 std::string::npos, m);
}

BOOST_AUTO_TEST_CASE(envelope_csv_holds_the_envelope_and_a_failed_run_marks_it_incomplete) {
  const Run r = run({{"every", 2}, {"acceleration_cutoff", "en1990"}});
  const fs::path dir = kWork / "csv";
  fs::remove_all(dir);
  BOOST_TEST(writeEnvelopeCsv(dir.string(), *r.deck, true) == (dir / "envelope.csv").string());
  const auto rows = readCsv(dir / "envelope.csv");
  const std::vector<std::string> header = {"s [m]",
                                           "displacement [m] max", "displacement [m] max t [s]",
                                           "displacement [m] min", "displacement [m] min t [s]",
                                           "acceleration [m/s^2] max", "acceleration [m/s^2] max t [s]",
                                           "acceleration [m/s^2] min", "acceleration [m/s^2] min t [s]",
                                           "bending_moment [N m] max", "bending_moment [N m] max t [s]",
                                           "bending_moment [N m] min", "bending_moment [N m] min t [s]",
                                           "shear_force [N] max", "shear_force [N] max t [s]",
                                           "shear_force [N] min", "shear_force [N] min t [s]"};
  BOOST_TEST(rows.at(0) == header, boost::test_tools::per_element());
  // 15 elements, every 2: nodes 0, 2, ..., 14 and the end node 15.
  BOOST_REQUIRE_EQUAL(rows.size(), std::size_t(1 + 9));
  BOOST_TEST(std::stod(rows.back()[0]) == 30.0);
  for (std::size_t p = 0; p < r.deck->points().size(); ++p) {
    BOOST_TEST(std::strtod(rows[p + 1][0].c_str(), nullptr) == r.deck->points()[p].s);
    for (std::size_t q = 0; q < 2; ++q) {
      const DeckExtremes& e = r.deck->at(q, p);
      const double* want[] = {&e.max, &e.t_max, &e.min, &e.t_min};
      for (int k = 0; k < 4; ++k) BOOST_TEST(std::strtod(rows[p + 1][1 + 4 * q + k].c_str(), nullptr) == *want[k]);
    }
  }
  // A failed run: envelope.incomplete.csv, and no envelope.csv next to it.
  BOOST_TEST(writeEnvelopeCsv(dir.string(), *r.deck, false) == (dir / "envelope.incomplete.csv").string());
  BOOST_TEST(!fs::exists(dir / "envelope.csv"));
  BOOST_TEST(readCsv(dir / "envelope.incomplete.csv") == rows);
  writeEnvelopeCsv(dir.string(), *r.deck, true);
  BOOST_TEST(!fs::exists(dir / "envelope.incomplete.csv"));
}

BOOST_AUTO_TEST_CASE(the_summary_names_the_peak_deck_acceleration_and_its_margin) {
  for (const char* deck : {"ballasted", "direct_fastening"}) {
    const Run r = run({{"every", 1}, {"acceleration_cutoff", "en1990"}, {"deck", deck}});
    // The peak from the envelope, point by point.
    double peak = 0, s = 0, t = 0;
    for (std::size_t p = 0; p < r.deck->points().size(); ++p) {
      const DeckExtremes& e = r.deck->at(kDeckAcceleration, p);
      if (std::abs(e.max) > peak) peak = std::abs(e.max), s = r.deck->points()[p].s, t = e.t_max;
      if (std::abs(e.min) > peak) peak = std::abs(e.min), s = r.deck->points()[p].s, t = e.t_min;
    }
    BOOST_REQUIRE(peak > 0);
    const double limit = std::string(deck) == "ballasted" ? 3.5 : 5.0;  // EN 1990 A2.4.4.2.1(4)P
    SummaryExtra extra;
    extra.deck_acceleration = deckAccelerationCheck(*r.deck);
    const json d = json::parse(summaryJsonText(r.result, extra))["deck_acceleration"];
    BOOST_TEST(d["peak [m/s^2]"].get<double>() == peak);
    BOOST_TEST(d["s [m]"].get<double>() == s);
    BOOST_TEST(d["t [s]"].get<double>() == t);
    BOOST_TEST(d["limit [m/s^2]"].get<double>() == limit);
    BOOST_TEST(d["margin [m/s^2]"].get<double>() == limit - peak);
    BOOST_TEST(d["ratio peak/limit"].get<double>() == peak / limit);
    BOOST_TEST(d["within_limit"].get<bool>() == (peak <= limit));
    BOOST_TEST(d["deck"].get<std::string>() == deck);
    // The bridge keeps 8 modes: bending at n^2 2.53 Hz, and axial ones (the roller end: 17.1 Hz
    // first). f_3, the third in frequency, is the axial 17.1 Hz, so the cutoff is 30 Hz and
    // four modes are summed (2.53, 10.1, 17.1, 22.8 Hz).
    BOOST_TEST(d["cutoff [Hz]"].get<double>() == 30.0);
    BOOST_TEST(d["modes_summed"].get<int>() == 4);
    BOOST_TEST_MESSAGE(deck << ": " << d.dump());
  }
}
