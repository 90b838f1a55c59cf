#pragma once
// Running `flextrack run` from a test (the executable from the FLEXTRACK_CLI environment
// variable, set by tests/cmake/*.cmake for the tests that use it) and reading its summary.

#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace cli_run {

struct Result {
  int exit_code = -1;
  std::string out, err;   ///< stdout, stderr
  nlohmann::json summary; ///< DIR/summary.json (null if none was written)
};

inline std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Write `scene` to BINARY_DIR/<group>/<name>/scene.json and run `flextrack <command>` on it
/// (`run` writes to .../out).
inline Result run(const std::string& group, const std::string& name, const std::string& scene,
                  const std::string& command = "run") {
  const char* exe = std::getenv("FLEXTRACK_CLI");
  BOOST_REQUIRE_MESSAGE(exe != nullptr, "FLEXTRACK_CLI is not set (see tests/cmake/)");
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(FLEXTRACK_BINARY_DIR) / group / name;
  fs::create_directories(dir);
  fs::remove_all(dir / "out");
  const fs::path file = dir / "scene.json";
  std::ofstream(file) << scene;
  const std::string cmd = std::string(exe) + " " + command + " " + file.string() +
                          (command == "run" ? " --out " + (dir / "out").string() : "") + " > " +
                          (dir / "stdout.txt").string() + " 2> " + (dir / "stderr.txt").string();
  Result r;
  const int rc = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = readText(dir / "stdout.txt");
  r.err = readText(dir / "stderr.txt");
  if (fs::exists(dir / "out" / "summary.json")) {
    std::ifstream in(dir / "out" / "summary.json");
    r.summary = nlohmann::json::parse(in);
  }
  return r;
}

/// The scene_info number whose key starts with `prefix`.
inline double info(const nlohmann::json& summary, const std::string& prefix) {
  for (const auto& [k, v] : summary.at("scene_info").items())
    if (k.rfind(prefix, 0) == 0 && v.is_number()) return v.get<double>();
  BOOST_FAIL("summary.json has no scene_info number starting with \"" << prefix << "\"");
  return 0;
}

// Whether one of summary.json's notes contains text.
inline bool notesContain(const nlohmann::json& summary, const std::string& text) {
  for (const auto& n : summary.at("notes"))
    if (n.get<std::string>().find(text) != std::string::npos) return true;
  return false;
}

}  // namespace cli_run
