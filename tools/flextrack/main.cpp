// flextrack: command-line front end.
//   flextrack run SCENE.json --out DIR [--plot]
//   flextrack modes SCENE.json
//   flextrack plot DIR
//   flextrack sweep STUDY.json --out DIR [...]   (sweep_command.cpp)
// Exit codes: 0 ok, 1 run failed (incomplete output written), 2 bad input or usage.
//
// Arguments are parsed by hand: three subcommands with one option each do not justify a
// dependency (Boost.Program_options would need a find_package in the top CMakeLists.txt,
// which this tool does not own, for ~40 lines of parsing).

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "flextrack/common/errors.hpp"
#include "flextrack/scene/modal_input.hpp"
#include "flextrack/report/output.hpp"
#include "flextrack/report/plausibility.hpp"
#include "flextrack/common/progress.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/report/run_report.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/linalg/sparse_cholesky.hpp"
#include "flextrack/algorithm/static_response.hpp"
#include "sweep_command.hpp"

namespace {

using namespace flextrack;
constexpr double kPi = 3.14159265358979323846;
constexpr int kExitOk = 0, kExitRunFailed = 1, kExitBadInput = 2;

const char* kUsage =
    "usage:\n"
    "  flextrack run SCENE.json --out DIR [--plot]   integrate a scene, write DIR/history.csv,\n"
    "                                                DIR/summary.json (and DIR/plot.png)\n"
    "  flextrack modes SCENE.json [--write-modal DIR]  frequencies of both bodies; with\n"
    "                                                --write-modal, the structure's modes as modal\n"
    "                                                input (DIR/scene.json, scene-format.md)\n"
    "  flextrack plot DIR                            DIR/plot.png from a finished run\n"
    "  flextrack sweep STUDY.json --out DIR [--jobs N] [--resume] [--shard I/N]\n"
    "                                                run a study's cases, write DIR/cases.csv\n"
    "                                                and plots (flextrack sweep --help)\n"
    "  flextrack sweep --merge DIR                   the table of a sweep run in shards\n"
    "exit codes: 0 ok, 1 run failed (incomplete output), 2 bad input or usage\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Args {
  std::string command, scene, out, write_modal;
  bool plot = false;
};

Args parseArgs(int argc, char** argv) {
  Args a;
  std::vector<std::string> pos;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--help" || s == "-h") throw UsageError("");
    if (s == "--out") {
      if (i + 1 >= argc) throw UsageError("--out needs a directory");
      a.out = argv[++i];
    } else if (s.rfind("--out=", 0) == 0) {
      a.out = s.substr(6);
    } else if (s == "--write-modal") {
      if (i + 1 >= argc) throw UsageError("--write-modal needs a directory");
      a.write_modal = argv[++i];
    } else if (s == "--plot") {
      a.plot = true;
    } else if (s.rfind("--", 0) == 0) {
      throw UsageError("unknown option " + s);
    } else {
      pos.push_back(s);
    }
  }
  if (pos.empty()) throw UsageError("missing command");
  a.command = pos[0];
  if (a.command != "run" && a.command != "modes" && a.command != "plot")
    throw UsageError("unknown command \"" + a.command + "\"");
  if (pos.size() != 2)
    throw UsageError(a.command + " takes exactly one " + (a.command == "plot" ? "DIR" : "SCENE.json") +
                     " argument");
  if (a.command == "plot") a.out = pos[1];
  else a.scene = pos[1];
  if (a.command == "run" && a.out.empty()) throw UsageError("run needs --out DIR");
  if (a.command != "run" && a.plot) throw UsageError("--plot is an option of run");
  if (a.command == "modes" && !a.out.empty()) throw UsageError("--out is an option of run");
  if (a.command != "modes" && !a.write_modal.empty()) throw UsageError("--write-modal is an option of modes");
  return a;
}

std::string fmt(double x, int digits = 6) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

void printScales(const Scene& scene, const ReducedModel& model) {
  const SceneScales& s = scene.scales;
  const double w1 = firstKeptFlexibleOmega(model);
  std::cout << "  l = " << fmt(s.length) << " m, rho l = " << fmt(s.structure_mass) << " kg ("
            << s.structure_mass_source << "), omega_1 = " << fmt(w1) << " rad/s\n";
  if (s.length > 0 && w1 > 0 && s.speed != 0)
    std::cout << "  alpha = pi v/(omega_1 l) = " << fmt(kPi * std::abs(s.speed) / (w1 * s.length))
              << ", mu = m/(rho l) = " << (s.structure_mass > 0 || s.nondimensional ? fmt(s.mu) : "undefined")
              << ", gamma = b/l = " << fmt(s.gamma)
              << (scene.moving_force ? " (moving force: inertia dropped)" : "") << "\n";
}

/// Plausibility warnings: one line each on stderr (the caller also puts them in the summary).
void warn(const std::string& scene_path, const std::vector<std::string>& notes) {
  for (const std::string& n : notes) std::cerr << "flextrack: warning: " << scene_path << ": " << n << "\n";
}


// Rolling wheels (Wheel::constrained): how many contact components are left free, for `modes`.
std::string freeContactNote(const flextrack::ReducedModel& model) {
  if (model.contact().allConstrained()) return "";
  int free = 0;
  for (int c = 0; c < model.nc(); ++c) free += !model.contact().constrainedDof(c);
  return "of them " + std::to_string(free) + " free (rolling wheels: internal), ";
}

int commandModes(const Args& a) {
  const Scene scene = loadScene(a.scene);
  warn(scene.path, scene.notes);
  const ReducedModel model(scene.model);
  const Modes& m1 = model.structureModes();
  const FeModel& s1 = scene.model.structure;
  const FeModel& s2 = scene.model.vehicle;
  std::cout << "scene " << scene.path << "\n"
            << "structure (" << scene.structure_type << "): " << s1.numNodes() << " nodes, "
            << s1.numDofs() << " DOFs, " << model.m1() << " modes kept, " << m1.rigid
            << " rigid-body\n"
            << "  rigid-body modes " << m1.rigid_source << "\n"
            << "  build " << fmt(model.buildSeconds(), 4) << " s, peak RSS " << formatBytes(model.buildPeakRss())
            << " (sparse Cholesky: " << SparseCholesky::backend() << ")"
            << (model.structureModesReused() ? "; the structure's modes were solved while reading the scene (its "
                                               "mechanism check) and the build took them"
                                             : "")
            << "\n";
  if (m1.zero_energy > 0)
    std::cout << "  " << m1.zero_energy << " zero-energy mode(s) that are not rigid motions: a mechanism\n";
  warn(scene.path, modeRoundoffNotes(m1));  // as `run` does, for the modes this listing shows
  std::cout << "   mode   omega [rad/s]        f [Hz]  kind          kinetic energy share: axial transverse lateral torsion\n";
  const Eigen::VectorXd w1 = m1.omega();
  const std::vector<ModeKind>& kinds = model.structureModeKinds();
  const std::vector<ModeShares>& shares = model.structureModeShares();
  for (int j = 0; j < w1.size(); ++j)
    std::printf("  %5d  %14.6g  %12.6g  %-12s  %5.3f %5.3f %5.3f %5.3f\n", j + 1, w1(j), w1(j) / (2 * kPi),
                modeKindName(kinds[j]), shares[j].axial, shares[j].transverse, shares[j].lateral, shares[j].torsion);
  std::cout << "  kinds: " << kindCounts(model) << " (\"modes\": {\"count\": N, \"kind\": \"transverse\"} keeps only\n"
            << "  the modes the wheel loads excite; scene-format.md)\n";
  const VehicleReduction& red = model.vehicleReduction();
  std::cout << "vehicle (" << scene.vehicle_type << "): " << s2.numNodes() << " nodes, " << s2.numDofs()
            << " DOFs, " << model.contact().numWheels() << " wheels, n_c = " << model.nc() << " contact DOFs, "
            << freeContactNote(model) << red.i.size() << " internal DOFs, " << model.m2()
            << " fixed-interface modes kept\n";
  if (red.lambda2.size() > 0) {
    std::cout << "   mode   omega [rad/s]        f [Hz]   (fixed-interface: wheels held)\n";
    for (int j = 0; j < red.lambda2.size(); ++j) {
      const double w = std::sqrt(std::max(0.0, red.lambda2(j)));
      std::printf("  %5d  %14.6g  %12.6g\n", j + 1, w, w / (2 * kPi));
    }
  }
  printScales(scene, model);
  if (!a.write_modal.empty()) {
    std::ifstream in(a.scene, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    writeModalInput(text.str(), scene, model, a.write_modal);
    std::cout << "wrote the modal input (" << model.m1() << " modes) to " << a.write_modal << "/: scene.json, modal.json, "
              << "mesh.json, shapes.mtx\n";
  }
  return kExitOk;
}

// The run's totals on stdout after the files are written: the integrator's steps and times,
// the terms, the velocity jumps, the energy balance, the notes and the probes' and wheel
// forces' maxima.
void printRunTotals(const RunResult& result, const ReducedModel& model, const SummaryExtra& extra, bool energy) {
  std::cout << "integrator: " << result.integrator << ", " << result.stats.steps << " steps ("
            << result.stats.rejected << " rejected; taken from " << fmt(result.stats.h_min, 4) << " to "
            << fmt(result.stats.h_max, 4) << " s), wall " << fmt(result.wall_seconds, 4)
            << " s, build " << fmt(result.build_seconds, 4) << " s, peak RSS after the build "
            << formatBytes(model.buildPeakRss()) << ", at the end " << formatBytes(peakRssBytes()) << "\n";
  std::cout << "terms used:";
  for (const std::string& t : result.terms.names()) std::cout << " " << t;
  std::cout << "\n";
  if (result.velocity_jumps > 0)
    std::cout << "velocity jumps: " << result.velocity_jumps << " (largest |d eta'| = "
              << fmt(result.max_velocity_jump) << ", W_jumps = " << fmt(result.work_jumps) << " J)\n";
  if (energy)
    std::cout << "energy balance residual (max, relative to the vibration energy and work exchanged, "
              << fmt(result.energy_scale) << " J): " << fmt(result.energy_balance_max) << "\n";
  for (const std::string& n : result.notes) std::cout << "note: " << n << "\n";
  for (const std::string& n : extra.notes) std::cout << "note: " << n << "\n";
  const std::vector<ColumnMaximum> maxima = columnMaxima(result);
  for (const ColumnMaximum& m : maxima) {
    const bool probe = std::find(extra.probe_columns.begin(), extra.probe_columns.end(), m.column) !=
                       extra.probe_columns.end();
    const bool force = std::find(extra.force_columns.begin(), extra.force_columns.end(), m.column) !=
                       extra.force_columns.end();
    if (probe || force)
      std::cout << (result.ok ? "  max |" : "  max so far (partial run) |") << m.column << "| = " << fmt(m.abs_max)
                << " at t = " << fmt(m.t) << " s (max " << fmt(m.max) << ", min " << fmt(m.min) << ")\n";
  }
}

// --plot: the history's probes and wheel forces, and the envelope along the deck, as PNGs
// (gnuplot; without it a message and no plot).
void writeRunPlots(const std::string& out, const std::string& scene_path, const SummaryExtra& extra,
                   bool has_envelope) {
  if (!gnuplotAvailable()) {
    std::cerr << "flextrack: --plot: gnuplot is not on PATH, no plot written\n";
  } else if (extra.probe_columns.empty() && extra.force_columns.empty()) {
    std::cerr << "flextrack: --plot: the scene has no probes and no wheel forces to plot\n";
  } else {
    const std::string png = writePlot(out, "history.csv", extra.probe_columns, extra.force_columns,
                                      std::filesystem::path(scene_path).filename().string());
    std::cout << "wrote " << png << "\n";
  }
  if (has_envelope && gnuplotAvailable()) {
    std::cout << "wrote "
              << writeEnvelopePlot(out, "envelope.csv",
                                   std::filesystem::path(scene_path).filename().string() + ": envelope along the deck")
              << "\n";
  }
}

int commandRun(const Args& a) {
  Scene scene = loadScene(a.scene);
  // A run reads phi_1 only at the rail DOFs and its probes: drop the other rows after the
  // build (the history is the same bit for bit; reduced_model_test).
  // (The envelope's section forces read phi_1 next to every cut along the deck: it keeps it all.)
  scene.model.prune_phi1 = !scene.envelope;
  scene.model.phi1_rows = phi1RowsForRun(scene.model, scene.run);
  const ReducedModel model(scene.model);
  scene.model.structure_solved.reset();  // the build has its modes: free the scene's n x m1 copy
  std::cout << "scene " << scene.path << ": structure " << scene.structure_type << " ("
            << scene.model.structure.numDofs() << " DOFs, " << model.m1() << " modes: " << kindCounts(model)
            << "), vehicle "
            << scene.vehicle_type << " (" << scene.model.vehicle.numDofs() << " DOFs, " << model.m2()
            << " modes), t = " << fmt(scene.run.t_start) << " .. " << fmt(scene.run.t_end) << " s\n";
  printScales(scene, model);
  HistoryRecorder history;
  std::optional<DeckEnvelope> deck;  // output.envelope (deck_envelope.hpp)
  std::vector<RunObserver*> observers{&history};
  // One factorisation of the structure's stiffness (made on first use) for the section-force
  // probes, the envelope's section forces and the static response of the report.
  const auto stiffness = std::make_shared<const StaticStiffness>(model);
  scene.run.stiffness = stiffness;
  if (scene.envelope) observers.push_back(&deck.emplace(model, *scene.envelope, stiffness));
  RunResult result = simulate(model, scene.run, observers);
  // Plausibility warnings, scene information and static response (run_report.hpp): in the
  // summary's notes, on stdout with the other notes and on stderr.
  RunReport report =
      reportRun(scene, model, result, envelopeOf(result, contactNormal(model), scene.model.structure.dim), stiffness);
  const std::vector<std::string>& warnings = report.warnings;
  std::string envelope_csv;
  if (deck) {
    envelope_csv = writeEnvelopeCsv(a.out, *deck, result.ok);
    addEnvelopeToSummary(*deck, std::filesystem::path(envelope_csv).filename().string(), report.extra);
  }
  const SummaryExtra& extra = report.extra;
  const std::vector<std::string>& static_lines = report.static_lines;
  for (const std::string& n : extra.notes) std::cerr << "flextrack: warning: " << n << "\n";

  const std::string csv = writeHistoryCsv(a.out, result);
  const std::string summary = writeSummaryJson(a.out, result, extra);
  std::cout << (result.ok ? "wrote " : "run FAILED; wrote partial ") << csv << "\n"
            << "wrote " << summary << "\n";
  if (!envelope_csv.empty()) std::cout << (result.ok ? "wrote " : "run FAILED; wrote partial ") << envelope_csv << "\n";
  if (const auto& d = extra.deck_acceleration)
    std::cout << "deck acceleration (" << d->cutoff << "): peak " << fmt(d->peak) << " m/s^2 at s = " << fmt(d->s)
              << " m (rail " << d->rail << "), t = " << fmt(d->t) << " s"
              << (d->limit > 0 ? "; limit " + fmt(d->limit) + " m/s^2 (" + d->deck + "), margin " + fmt(d->margin) +
                                     " m/s^2, ratio " + fmt(d->ratio)
                               : std::string())
              << "\n";
  printRunTotals(result, model, extra, scene.run.energy);
  for (const std::string& l : static_lines) std::cout << l << "\n";
  warn(scene.path, warnings);
  if (!result.ok) {
    std::cerr << "flextrack: run failed: " << result.message << " (" << a.scene << ")\n";
    return kExitRunFailed;
  }
  if (a.plot) writeRunPlots(a.out, scene.path, extra, deck.has_value());
  return kExitOk;
}

int commandPlot(const Args& a) {
  const std::filesystem::path summary = std::filesystem::path(a.out) / "summary.json";
  std::ifstream in(summary);
  if (!in) throw InputError(summary.string(), "", "cannot open (is " + a.out + " a flextrack run directory?)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(summary.string(), "", std::string("malformed JSON: ") + e.what());
  }
  auto strings = [&](const char* key) {
    std::vector<std::string> out;
    if (!j.contains("plot") || !j["plot"].contains(key) || !j["plot"][key].is_array())
      throw InputError(summary.string(), std::string("plot.") + key, "missing, expected a list of column names");
    for (const auto& v : j["plot"][key]) out.push_back(v.get<std::string>());
    return out;
  };
  const bool complete = j.value("complete", false);
  const std::string history = complete ? "history.csv" : "history.incomplete.csv";
  const std::string png = writePlot(a.out, history, strings("probes"), strings("forces"),
                                    j.value("scene", std::string("flextrack run")) +
                                        (complete ? "" : " (INCOMPLETE)"));
  std::cout << "wrote " << png << "\n";
  if (j.contains("envelope") && j["envelope"].is_string())  // output.envelope: the plot along the deck
    std::cout << "wrote "
              << writeEnvelopePlot(a.out, j["envelope"].get<std::string>(),
                                   j.value("scene", std::string("flextrack run")) + ": envelope along the deck" +
                                       (complete ? "" : " (INCOMPLETE)"))
              << "\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "sweep") return flextrack::cli::commandSweep(argc - 1, argv + 1);
  Args args;
  try {
    args = parseArgs(argc, argv);
  } catch (const UsageError& e) {
    if (e.what()[0] != '\0') std::cerr << "flextrack: " << e.what() << "\n";
    (e.what()[0] ? std::cerr : std::cout) << kUsage;
    return e.what()[0] ? kExitBadInput : kExitOk;
  }
  // Builds longer than a second report their phases on stderr (progress.hpp).
  setProgressSink([](const std::string& line) { std::cerr << line << std::endl; });
  try {
    if (args.command == "modes") return commandModes(args);
    if (args.command == "plot") return commandPlot(args);
    return commandRun(args);
  } catch (const InputError& e) {
    std::cerr << "flextrack: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    // Library checks on the assembled model (rails, wheels, probes) name the field; add the file.
    std::cerr << "flextrack: error: " << (args.scene.empty() ? args.out : args.scene) << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "flextrack: run failed: " << (args.scene.empty() ? args.out : args.scene) << ": " << e.what()
              << "\n";
    return kExitRunFailed;
  }
}
