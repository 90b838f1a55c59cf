/// @file
/// Benchmark: the cost of one time step of a vehicle-bridge interaction run with a train of
/// sprung coaches against that of a single moving mass on the same bridge, in one process.
///
/// Both runs are the whole of simulate() (the stepper, the generalized-alpha steps, the
/// switch points, the recovery and the observers of every step, the history kept), read from
/// one scene file: the coach train as given (default
/// reference_models/studies/hslm_bridge_15m_coaches.json: 18 articulated car bodies on 19
/// bogies, 38 axles, generalized-alpha at 0.5 ms) and the same scene with its vehicle replaced
/// by one point mass of 17 t; both with m1 structure modes. The train runs twice: with the
/// integrator's choice of solve (the arrow-structured one of docs/theory.md, "Structured solve
/// of the step") and with the dense n x n path (IntegratorOptions::structured_solve = false).
/// It prints, per run, the solve taken, the steps, the median over the repeats of the wall and
/// the CPU time per step, and the ratios coach / mass and dense / structured.
///
/// Usage: bench_vbi_step [--scene FILE] [--m1 N] [--repeats N]   (run from the repository root)

#include <flextrack/model/reduced_model.hpp>
#include <flextrack/scene/scene.hpp>
#include <flextrack/simulation/simulation.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

struct Options {
  std::string scene = "reference_models/studies/hslm_bridge_15m_coaches.json";
  int m1 = 16;
  int repeats = 5;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(name) + " needs a value");
      return std::string(argv[++i]);
    };
    if (a == "--scene") o.scene = value("--scene");
    else if (a == "--m1") o.m1 = std::stoi(value("--m1"));
    else if (a == "--repeats") o.repeats = std::stoi(value("--repeats"));
    else if (a == "--help" || a == "-h") {
      std::printf("usage: bench_vbi_step [--scene FILE] [--m1 N] [--repeats N]\n");
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown argument '" + a + "'");
    }
  }
  if (o.m1 < 1 || o.repeats < 1) throw std::invalid_argument("--m1 and --repeats must be >= 1");
  return o;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Timing {
  int wheels = 0, m1 = 0, m2 = 0;
  long steps = 0;
  bool structured = false;  // the run took the arrow-structured solve
  double wall_us = 0, cpu_us = 0;  // per step, medians
};

Timing measure(const nlohmann::json& j, const std::string& path, int repeats, bool structured = true) {
  const flextrack::Scene scene = flextrack::parseScene(j.dump(), path);
  const flextrack::ReducedModel model(scene.model);
  Timing out;
  out.wheels = model.contact().numWheels();
  out.m1 = model.m1();
  out.m2 = model.m2();
  std::vector<double> wall, cpu;
  flextrack::RunSpec spec = scene.run;
  spec.integrator.structured_solve = structured;
  for (int r = 0; r < repeats; ++r) {
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    const flextrack::RunResult res = flextrack::simulate(model, spec);
    const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double c = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    if (!res.ok) throw std::runtime_error(path + ": the run failed: " + res.message);
    out.steps = res.stats.steps;
    out.structured = res.integrator.find("arrow-structured") != std::string::npos;
    wall.push_back(1e6 * w / res.stats.steps);
    cpu.push_back(1e6 * c / res.stats.steps);
  }
  out.wall_us = median(wall);
  out.cpu_us = median(cpu);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    std::ifstream in(o.scene);
    if (!in) throw std::runtime_error("cannot read " + o.scene);
    std::stringstream text;
    text << in.rdbuf();
    nlohmann::json coach = nlohmann::json::parse(text.str());
    nlohmann::json& modes = coach["structure"]["modes"];
    if (modes.is_object()) modes["count"] = o.m1;
    else modes = o.m1;
    // The same bridge, motion, integrator and output with one 17 t point mass for the train.
    nlohmann::json mass = coach;
    mass["vehicle"] = {{"type", "point_mass"}, {"mass", 17000.0}};
    mass.erase("description");

    const Timing m = measure(mass, o.scene + " (point mass)", o.repeats);
    const Timing c = measure(coach, o.scene, o.repeats);
    const Timing dense = measure(coach, o.scene + " (dense)", o.repeats, false);
    std::printf("bench_vbi_step: %s, m1 = %d, medians of %d runs (whole simulate(): steps, switch points, "
                "recovery, observers)\n\n", o.scene.c_str(), o.m1, o.repeats);
    std::printf("%-20s %-10s %7s %4s %4s %8s %14s %13s\n", "vehicle", "solve", "wheels", "m1", "m2", "steps",
                "wall [us/step]", "CPU [us/step]");
    const std::pair<const char*, const Timing*> rows[] = {
        {"point mass", &m}, {"coach train", &c}, {"coach train (dense)", &dense}};
    for (const auto& [name, t] : rows)
      std::printf("%-20s %-10s %7d %4d %4d %8ld %14.3f %13.3f\n", name, t->structured ? "structured" : "dense",
                  t->wheels, t->m1, t->m2, t->steps, t->wall_us, t->cpu_us);
    std::printf("\ncoach train / point mass per step: wall %.2fx, CPU %.2fx\n", c.wall_us / m.wall_us,
                c.cpu_us / m.cpu_us);
    std::printf("coach train dense / structured per step: wall %.2fx, CPU %.2fx\n", dense.wall_us / c.wall_us,
                dense.cpu_us / c.cpu_us);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_vbi_step: %s\n", e.what());
    return 2;
  }
}
