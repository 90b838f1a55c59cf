// Every example of docs/scene-format.md and docs/studies.md runs. The ```json blocks of the
// two pages are cut into their fragments (a whole scene or study, or one or more top-level
// members such as "structure": {...}); a fragment that is not a whole scene is completed from
// the base scene its keys belong to (an imported structure or a rail path from the NASTRAN
// fixture scene, a track profile from example 1 or, per rail, from the 3D transporter) and the
// completed scene is run with `flextrack run` (a study with `flextrack sweep`), as a user would
// run it: it must exit 0 with a complete summary. So an example that stops working when the
// reader changes fails here.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli_run.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const fs::path kSource = FLEXTRACK_SOURCE_DIR;

/// One example: the text of one fragment and where it is.
struct Fragment {
  std::string page;  ///< "scene-format.md"
  int line = 0;      ///< first line of the fragment in the page
  std::string text;  ///< a JSON object, or members to be wrapped in { }
};

/// The fragments of the ```json blocks of docs/<page>: a block that starts with "{" is one
/// fragment (a whole scene or study); otherwise a block is top-level members, one per line
/// that starts with a quote in the first column, and a member whose key the fragment holds
/// already starts a new fragment (the alternatives of an example, one under the other, as the
/// three "track" profiles; a "structure" and its "rails" stay one example).
std::vector<Fragment> fragments(const std::string& page) {
  std::ifstream in(kSource / "docs" / page);
  BOOST_REQUIRE_MESSAGE(in, "cannot read docs/" << page);
  std::vector<Fragment> out;
  std::vector<std::string> keys;  // the top-level keys of the current member fragment
  bool in_block = false, whole = false, fresh = true;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (!in_block) {
      in_block = line.rfind("```json", 0) == 0;
      whole = false, fresh = true;
      continue;
    }
    if (line.rfind("```", 0) == 0) {
      in_block = false;
      continue;
    }
    const std::string key = line.rfind("\"", 0) == 0 ? line.substr(1, line.find('"', 1) - 1) : "";
    const bool repeated = std::find(keys.begin(), keys.end(), key) != keys.end();
    if (fresh && line.rfind("{", 0) == 0) {
      whole = true, fresh = false;
      out.push_back({page, n, line + "\n"});
    } else if (!whole && !key.empty() && (fresh || repeated)) {
      fresh = false;
      keys = {key};
      out.push_back({page, n, line + "\n"});
    } else {
      if (!whole && !key.empty()) keys.push_back(key);
      BOOST_REQUIRE_MESSAGE(!out.empty(), "docs/" << page << ":" << n << ": a json block that starts with neither { nor a member");
      out.back().text += line + "\n";
    }
  }
  return out;
}

/// The fragment as a JSON object.
json parseFragment(const Fragment& f) {
  std::string t = f.text;
  while (!t.empty() && (std::isspace(static_cast<unsigned char>(t.back())) || t.back() == ',')) t.pop_back();
  if (t.rfind("{", 0) != 0) t = "{" + t + "}";
  try {
    return json::parse(t);
  } catch (const std::exception& e) {
    BOOST_FAIL("docs/" << f.page << ":" << f.line << ": the example is not valid JSON: " << e.what());
  }
  return {};
}

json readJson(const fs::path& p) {
  std::ifstream in(p);
  BOOST_REQUIRE_MESSAGE(in, "cannot read " << p);
  return json::parse(in);
}

/// A smooth profile table sigma, r over 0 .. 30 m (the box truss of the transporter is 20 m
/// long), every 0.25 m: an 8 m wave of 1 mm.
void writeProfileTable(const fs::path& p) {
  std::ofstream out(p);
  out << "sigma [m],r [m]\n";
  for (int k = 0; k <= 120; ++k) {
    const double s = 0.25 * k;
    out << s << "," << 1e-3 * std::sin(2 * std::numbers::pi * s / 8.0) << "\n";
  }
}

/// Examples that cannot be completed here, with where they are checked instead. Each must
/// still be in the docs (a stale entry fails), so this list cannot hide a new example.
struct Elsewhere {
  std::string page, marker, why;
};
const std::vector<Elsewhere> kElsewhere = {
    {"scene-format.md", "\"truss_k.matrix\"",
     "its HBMAT files are written by tests/io/fe_import_ansys_test.cpp, which runs the same keys"},
};

const Elsewhere* checkedElsewhere(const Fragment& f) {
  for (const auto& e : kElsewhere)
    if (e.page == f.page && f.text.find(e.marker) != std::string::npos) return &e;
  return nullptr;
}

/// A train file (docs/scene-format.md, type "train"): three bogies of 2.5 m, 180 kN axles.
void writeTrainFile(const fs::path& p) {
  std::ofstream(p) << "position [m], load [kN]\n0, 180\n2.5, 180\n17.5, 180\n20, 180\n35, 180\n37.5, 180\n";
}

/// The completed scene of a fragment, and the files it needs, in `dir`: the base scene the
/// fragment's keys belong to, with the fragment's members set over it.
json completeScene(const json& frag, const fs::path& dir, const Fragment& f) {
  const bool imported_structure = frag.contains("structure") && frag["structure"].value("type", "") != "beam";
  const bool rail_path = frag.contains("rails") && frag["rails"].dump().find("\"path\"") != std::string::npos;
  json base;
  if (imported_structure || rail_path) {
    for (const auto& e : fs::directory_iterator(kSource / "tests/fixtures/fe_codes"))
      fs::copy_file(e.path(), dir / e.path().filename(), fs::copy_options::overwrite_existing);
    base = readJson(kSource / "tests/fixtures/fe_codes/example1_dmig.json");
  } else if (frag.contains("track") && frag["track"].dump().find("\"rails\"") != std::string::npos) {
    base = readJson(kSource / "reference_models/transporter3d.json");
  } else if (frag.contains("vehicle") && !frag.contains("structure")) {
    base = readJson(kSource / "reference_models/studies/train_bridge.json");  // a railway bridge
  } else if (!frag.contains("structure")) {
    base = readJson(kSource / "reference_models/example1.json");
  } else {
    BOOST_FAIL("docs/" << f.page << ":" << f.line << ": no base scene for an example with the keys " << frag.dump());
  }
  for (const auto& [k, v] : frag.items()) base[k] = v;
  // The files an example names: profile tables under "track", train files under "vehicle".
  for (const char* section : {"track", "vehicle"}) {
    if (!frag.contains(section)) continue;
    std::function<void(const json&)> files = [&](const json& v) {
      if (v.is_string() && v.get<std::string>().size() > 4 && v.get<std::string>().ends_with(".csv")) {
        if (std::string(section) == "track") writeProfileTable(dir / v.get<std::string>());
        else writeTrainFile(dir / v.get<std::string>());
      }
      if (v.is_structured())
        for (const auto& w : v) files(w);
    };
    files(frag[section]);
  }
  return base;
}

/// Run one fragment; its name in the build tree is docs_examples_test/<page>_<line>.
void runFragment(const Fragment& f) {
  const json frag = parseFragment(f);
  const std::string name = f.page.substr(0, f.page.find('.')) + "_" + std::to_string(f.line);
  const fs::path dir = fs::path(FLEXTRACK_BINARY_DIR) / "docs_examples_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const char* exe = std::getenv("FLEXTRACK_CLI");
  BOOST_REQUIRE_MESSAGE(exe != nullptr, "FLEXTRACK_CLI is not set (see tests/cmake/)");
  std::string cmd;
  if (frag.contains("axes")) {
    // A study names its scene relative to itself ("../example1.json"): the study goes into
    // dir/studies/ beside a copy of the reference scenes it names.
    fs::create_directories(dir / "studies");
    for (const auto& e : fs::directory_iterator(kSource / "reference_models"))
      if (e.path().extension() == ".json") fs::copy_file(e.path(), dir / e.path().filename());
    json study = frag;
    std::string shard;
    if (!study.contains("scene")) {
      // Axes alone: a study of the railway bridge (a speed and train sweep), of which a
      // shard of a few cases is run (the others are the same runs at other values).
      fs::copy_file(kSource / "reference_models/studies/train_bridge.json", dir / "studies" / "train_bridge.json");
      study["scene"] = "train_bridge.json";
      shard = " --shard 0/25";
    }
    std::ofstream(dir / "studies" / "study.json") << study.dump(2);
    cmd = std::string(exe) + " sweep " + (dir / "studies" / "study.json").string() + " --out " +
          (dir / "out").string() + " --quiet --no-plots" + shard;
  } else {
    const json scene = frag.contains("vehicle") && frag.contains("structure") ? frag : completeScene(frag, dir, f);
    std::ofstream(dir / "scene.json") << scene.dump(2);
    cmd = std::string(exe) + " run " + (dir / "scene.json").string() + " --out " + (dir / "out").string();
  }
  cmd += " > " + (dir / "stdout.txt").string() + " 2> " + (dir / "stderr.txt").string();
  const int rc = std::system(cmd.c_str());
  const int exit_code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  BOOST_CHECK_MESSAGE(exit_code == 0, "docs/" << f.page << ":" << f.line << ": the example exits " << exit_code
                                              << " (in " << dir << "):\n"
                                              << cli_run::readText(dir / "stderr.txt"));
  if (!frag.contains("axes") && exit_code == 0) {
    const json summary = readJson(dir / "out" / "summary.json");
    BOOST_CHECK_MESSAGE(summary.value("complete", false), "docs/" << f.page << ":" << f.line << ": the run is not complete");
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(every_example_of_the_scene_and_study_pages_runs) {
  std::vector<Fragment> all = fragments("scene-format.md");
  for (auto& f : fragments("studies.md")) all.push_back(f);
  // The pages hold examples of every kind completed above: a whole scene, a study, imported
  // structures, a rail path, profiles (so the splitting itself is checked).
  BOOST_TEST(all.size() >= 10u);
  for (const auto& e : kElsewhere) {
    bool found = false;
    for (const auto& f : all) found = found || (f.page == e.page && f.text.find(e.marker) != std::string::npos);
    BOOST_CHECK_MESSAGE(found, "docs/" << e.page << " no longer holds the example with " << e.marker
                                       << ": remove it from kElsewhere");
  }
  for (const auto& f : all) {
    if (const Elsewhere* e = checkedElsewhere(f)) {
      BOOST_TEST_MESSAGE("docs/" << f.page << ":" << f.line << ": " << e->why);
      continue;
    }
    BOOST_TEST_CONTEXT("docs/" << f.page << ":" << f.line) runFragment(f);
  }
}
