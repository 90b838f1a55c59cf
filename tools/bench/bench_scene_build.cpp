/// @file
/// What reusing the scene check's eigen-solve saves (ModelSpec::structure_solved), timed in
/// one process: `bench_scene_build SCENE.json [--repeats R]` for a scene whose structure keeps
/// m1 > 6 modes ("modes": N, an integer).
///
///   before: the scene read with "modes": 6 (the mechanism check then solves the 6 lowest
///           modes, as every check did before the reuse) and a build that solves m1 modes
///           itself (structure_solved cleared);
///   after:  the scene read as written (the check solves m1 modes) and the build that takes
///           them.
///
/// Prints the median of each over R alternating repeats and their ratio. On a shared machine
/// only the ratio of neighbouring runs means much (docs/benchmarks.md).

#include <flextrack/model/reduced_model.hpp>
#include <flextrack/scene/scene.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
using namespace flextrack;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) throw std::invalid_argument("usage: bench_scene_build SCENE.json [--repeats R]");
    const std::string path = argv[1];
    int repeats = 3;
    for (int i = 2; i + 1 < argc; ++i)
      if (std::string(argv[i]) == "--repeats") repeats = std::max(1, std::stoi(argv[i + 1]));
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path);
    std::stringstream text;
    text << in.rdbuf();
    nlohmann::json six = nlohmann::json::parse(text.str());
    const int m1 = six.at("structure").at("modes").get<int>();
    if (m1 <= 6) throw std::invalid_argument(path + ": structure.modes = " + std::to_string(m1) + ", expected > 6");
    six["structure"]["modes"] = 6;
    const std::string six_text = six.dump();
    std::vector<double> before, after;
    double checksum = 0;
    for (int r = 0; r < repeats; ++r) {
      {
        const Clock::time_point t = Clock::now();
        Scene scene = parseScene(six_text, path);
        scene.model.structure_modes = m1;
        scene.model.structure_solved.reset();
        const ReducedModel model(scene.model);
        before.push_back(secondsSince(t));
        checksum += model.structureModes().lambda(m1 - 1);
      }
      {
        const Clock::time_point t = Clock::now();
        const Scene scene = parseScene(text.str(), path);
        const ReducedModel model(scene.model);
        after.push_back(secondsSince(t));
        if (!model.structureModesReused()) throw std::runtime_error("the build did not reuse the scene's modes");
        checksum -= model.structureModes().lambda(m1 - 1);
      }
    }
    std::printf("%s: m1 = %d, read + build, median of %d: before (check of 6 modes, own solve) %.3f s, after "
                "(one solve) %.3f s, ratio after/before %.3f (lambda_m1 difference %.3g)\n",
                path.c_str(), m1, repeats, median(before), median(after), median(after) / median(before),
                checksum / repeats);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_scene_build: " << e.what() << '\n';
    return 1;
  }
}
