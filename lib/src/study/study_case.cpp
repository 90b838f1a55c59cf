// One case of a sweep (study_sweep.hpp): run it on the shared model, write its directory
// atomically (NNNN.tmp.PID, then rename) with the row that cases.csv will hold.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <unistd.h>

#include "flextrack/simulation/case_envelope.hpp"
#include "flextrack/simulation/window_recorder.hpp"
#include "flextrack/report/envelope_output.hpp"
#include "flextrack/report/output.hpp"
#include "flextrack/report/run_report.hpp"
#include "flextrack/study/study_sweep.hpp"
#include "common/format_double.hpp"  // detail::formatDouble: the shortest round-trip text, as summary.json

namespace flextrack {

namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

struct Row {
  std::vector<std::string> columns, cells;
  void add(const std::string& c, const std::string& v) {
    columns.push_back(c);
    cells.push_back(v);
  }
  void add(const std::string& c, double v) { add(c, detail::formatDouble(v)); }
};

/// The row of a case: axis values, envelope, DAF ratios, smallest wheel force, status.
Row caseRow(const SweepPlan& plan, std::size_t index, const CaseEnvelope* env_p, const RunReport* report,
            const Scene* scene, bool ok, const std::string& message) {
  const Study& st = plan.study;
  Row row;
  const std::vector<std::size_t> vi = caseValueIndices(st, index);
  row.add("case", std::to_string(index));
  for (std::size_t k = 0; k < st.axes.size(); ++k) row.add(axisColumn(st.axes[k]), st.axes[k].values[vi[k]]);
  if (env_p && scene) {
    const CaseEnvelope& env = *env_p;
    for (const ColumnEnvelope& e : env.columns) {
      if (e.column == "tau [-]" || e.column == "s [m]") continue;  // the travel, not a response
      row.add(e.column + " max", e.max);
      row.add(e.column + " max t [s]", e.t_max);
      row.add(e.column + " max s [m]", e.s_max);
      row.add(e.column + " min", e.min);
      row.add(e.column + " min t [s]", e.t_min);
      row.add(e.column + " min s [m]", e.s_min);
    }
    if (report) {
      // The summary's ratios and static deflections of each rail-point probe ("mid: DAF ...").
      for (const Probe& p : scene->run.probes)
        for (const auto& [k, v] : report->extra.numbers)
          if (k.rfind(p.label + ": ", 0) == 0) row.add(k, v);
      for (const auto& [k, v] : report->extra.numbers)
        if (k == "v [m/s]" || k == "alpha" || k == "mu" || k == "gamma") row.add(k, v);
      // A rail vehicle's passenger comfort and wheel unloading (report/rail_vehicle_checks.hpp).
      for (const auto& [k, v] : report->extra.numbers)
        if (k.rfind("comfort: ", 0) == 0 || k.rfind("wheel unloading: ", 0) == 0) row.add(k, v);
      for (const auto& [k, v] : report->extra.texts)
        if (k.rfind("comfort: ", 0) == 0 || k.rfind("wheel unloading: ", 0) == 0) row.add(k, v);
    }
    if (report)  // output.window: the peak and RMS of each column from window_from on
      for (const WindowMetric& w : report->extra.window) {
        if (w.column == "tau [-]" || w.column == "s [m]") continue;
        row.add(w.column + " window peak", w.peak);
        row.add(w.column + " window rms", w.rms);
      }
    if (report && report->extra.deck_acceleration) {  // the peak deck acceleration (envelope_output.hpp)
      const DeckAccelerationCheck& d = *report->extra.deck_acceleration;
      row.add("deck acceleration [m/s^2]", d.peak);
      row.add("deck acceleration s [m]", d.s);
      row.add("deck acceleration t [s]", d.t);
      if (d.limit > 0) {
        row.add("deck acceleration limit [m/s^2]", d.limit);
        row.add("deck acceleration margin [m/s^2]", d.margin);
        row.add("deck acceleration ratio [-]", d.ratio);
      }
    }
    if (env.has_wheel_force) {
      row.add("min wheel normal force (compression > 0) [N]", env.min_wheel_force);
      row.add("min wheel normal force t [s]", env.t_min_wheel_force);
      row.add("min wheel normal force s [m]", env.s_min_wheel_force);
      row.add("min wheel normal force wheel", std::to_string(env.min_force_wheel));
      row.add("lift-off", env.liftOff() ? "yes" : "no");
    }
  }
  row.add("status", ok ? "ok" : "failed");
  row.add("message", message);
  return row;
}

void writeRow(const std::string& dir, std::size_t index, const Row& row, bool ok, const std::string& message,
              const std::vector<std::string>& probe_columns) {
  ojson j = {{"index", index}, {"status", ok ? "ok" : "failed"}, {"message", message},
             {"columns", row.columns}, {"cells", row.cells}, {"probe_columns", probe_columns}};
  writeFileAtomic((fs::path(dir) / "row.json").string(), j.dump(1) + "\n");
}

}  // namespace

bool runCase(const SweepPlan& plan, std::size_t index, ModelCache& models, const std::string& out) {
  const Study& st = plan.study;
  const fs::path cases = fs::path(out) / "cases";
  const fs::path final_dir = cases / caseDirName(plan, index);
  const fs::path tmp = cases / (caseDirName(plan, index) + ".tmp." + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) throw std::runtime_error(tmp.string() + ": cannot create (" + ec.message() + ")");
  const std::string text = caseSceneText(st, index);
  writeFileAtomic((tmp / "scene.json").string(), text + "\n");

  bool ok = false;
  std::string message;
  Row row;
  std::vector<std::string> probe_columns;
  const std::size_t g = plan.group[index];
  try {
    const Scene scene = caseScene(st, index);
    std::string error;
    const std::shared_ptr<const ReducedModel> model = models.acquire(g, error);
    if (!model) {
      message = error;
      row = caseRow(plan, index, nullptr, nullptr, nullptr, false, message);
    } else {
      // The envelope is all a case keeps unless the study asks for the histories.
      HistoryRecorder history;
      EnvelopeRecorder extremes;
      std::optional<DeckEnvelope> deck;  // output.envelope: the case's envelope.csv
      std::vector<RunObserver*> observers{&extremes};
      if (st.keep_histories) observers.push_back(&history);
      RunSpec run = scene.run;
      run.stiffness = models.statics(g);  // one factorisation for the section forces of every case
      if (scene.envelope) observers.push_back(&deck.emplace(*model, *scene.envelope, run.stiffness));
      std::optional<WindowRecorder> window;  // output.window: the window metrics without the rows
      if (scene.window_from) observers.push_back(&window.emplace(*scene.window_from));
      RunResult result = simulate(*model, run, observers);
      CaseEnvelope env = envelopeOf(extremes, result.columns);
      takePeaks(result.peaks, env);  // the extremes between the rows (modal_exact on moving forces)
      RunReport report = reportRun(scene, *model, result, env, models.statics(g));
      if (window && extremes.rows() > 0)  // as flextrack run: a run with rows gets the window or its note
        addWindowToSummary(window->tFrom(), window->tLast(), window->metrics(), report.extra);
      ok = result.ok;
      message = result.message;
      if (deck) {
        addEnvelopeToSummary(*deck, fs::path(writeEnvelopeCsv(tmp.string(), *deck, ok)).filename().string(),
                             report.extra);
      }
      writeSummaryJson(tmp.string(), result, report.extra, env);
      if (st.keep_histories) writeHistoryCsv(tmp.string(), result);
      row = caseRow(plan, index, &env, &report, &scene, ok, message);
      probe_columns = report.extra.probe_columns;
    }
  } catch (const std::exception& e) {
    // What stops one case: the library's checks on its specs (std::invalid_argument), a
    // summary that refuses a non-finite number, a history that cannot be written. The case is
    // failed with the message; an unwritable sweep directory then fails writeRow or the
    // rename below, which throw and stop the sweep.
    ok = false;
    message = e.what();
    row = caseRow(plan, index, nullptr, nullptr, nullptr, false, message);
  }
  models.release(g);
  writeRow(tmp.string(), index, row, ok, message, probe_columns);
  fs::remove_all(final_dir, ec);  // an unfinished directory without row.json (resume checked it)
  fs::rename(tmp, final_dir, ec);
  if (ec) throw std::runtime_error(final_dir.string() + ": cannot rename " + tmp.string() + " (" + ec.message() + ")");
  return ok;
}

}  // namespace flextrack
