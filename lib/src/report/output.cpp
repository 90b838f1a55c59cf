// Output files of a run (output.hpp): history CSV, summary JSON, gnuplot PNG.

#include "flextrack/report/output.hpp"

#include "flextrack/study/case_envelope.hpp"

#include <nlohmann/json.hpp>

#include "common/text_detail.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace flextrack {

namespace {

using detail::num;
using detail::shellQuote;

namespace fs = std::filesystem;
using json = nlohmann::json;

void checkShape(const RunResult& r) {
  for (std::size_t i = 0; i < r.rows.size(); ++i)
    if (static_cast<std::size_t>(r.rows[i].size()) != r.columns.size())
      throw std::invalid_argument("history row " + std::to_string(i) + " has " +
                                  std::to_string(r.rows[i].size()) + " values, expected " +
                                  std::to_string(r.columns.size()) + " (one per column)");
}

void checkFinite(const RunResult& r) {
  checkShape(r);
  for (std::size_t i = 0; i < r.rows.size(); ++i)
    for (int c = 0; c < r.rows[i].size(); ++c)
      if (!std::isfinite(r.rows[i](c)))
        throw std::invalid_argument(
            "history row " + std::to_string(i) + " (t = " +
            (std::isfinite(r.rows[i](0)) ? num(r.rows[i](0), 12) : std::string("?")) + " s), column \"" +
            r.columns[c] + "\": found " + num(r.rows[i](c), 12) +
            ", expected a finite value; no history written");
}

void requireFiniteSummaryField(double x, const std::string& what) {
  if (!std::isfinite(x))
    throw std::invalid_argument("summary field " + what + ": found " + num(x, 12) +
                                ", expected a finite value; no summary written");
}

void ensureDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error(dir + ": cannot create the output directory" +
                             (ec ? " (" + ec.message() + ")" : std::string()));
}

}  // namespace

std::vector<ColumnMaximum> columnMaxima(const RunResult& r) {
  checkShape(r);
  std::vector<ColumnMaximum> out;
  for (std::size_t c = 1; c < r.columns.size(); ++c) {
    ColumnMaximum m;
    m.column = r.columns[c];
    bool first = true;
    for (const Eigen::VectorXd& row : r.rows) {
      const double x = row(static_cast<int>(c)), a = std::abs(x);
      if (first || a > m.abs_max) {
        m.abs_max = a;
        m.t = row(0);
      }
      if (first || x > m.max) {
        m.max = x;
        m.t_max = row(0);
      }
      if (first || x < m.min) {
        m.min = x;
        m.t_min = row(0);
      }
      first = false;
    }
    out.push_back(m);
  }
  return out;
}

void writeFileAtomic(const std::string& path, const std::string& contents) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot open for writing");
    out << contents;
    out.flush();
    if (!out) throw std::runtime_error(tmp + ": write failed");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp);
    throw std::runtime_error(path + ": cannot rename " + tmp + " (" + ec.message() + ")");
  }
}

std::string writeHistoryCsv(const std::string& dir, const RunResult& r) {
  try {
    checkFinite(r);
  } catch (const std::invalid_argument&) {
    // A refused history must not leave an older complete one looking like this run's result.
    std::error_code ec;
    fs::remove(fs::path(dir) / "history.csv", ec);
    throw;
  }
  if (r.columns.empty()) throw std::invalid_argument("history has no columns");
  ensureDir(dir);
  std::ostringstream os;
  for (std::size_t c = 0; c < r.columns.size(); ++c) os << (c ? "," : "") << r.columns[c];
  os << '\n';
  // Shortest text that reads back to the same double (std::to_chars without a precision):
  // a reader of the CSV gets the run's numbers bit for bit.
  char buf[40];
  for (const Eigen::VectorXd& row : r.rows) {
    for (int c = 0; c < row.size(); ++c) {
      const std::to_chars_result res = std::to_chars(buf, buf + sizeof buf, row(c));
      os << (c ? "," : "") << std::string_view(buf, static_cast<std::size_t>(res.ptr - buf));
    }
    os << '\n';
  }
  const fs::path complete = fs::path(dir) / "history.csv";
  const fs::path partial = fs::path(dir) / "history.incomplete.csv";
  const fs::path& target = r.ok ? complete : partial;
  writeFileAtomic(target.string(), os.str());
  std::error_code ec;
  fs::remove(r.ok ? partial : complete, ec);  // no stale file of the other kind
  return target.string();
}

std::string summaryJsonText(const RunResult& r, const SummaryExtra& extra) {
  checkShape(r);
  // The maxima need no gravity: the wheels' normal forces are not part of the summary.
  return summaryJsonText(r, extra, envelopeOf(r, Eigen::Vector3d::Zero(), 2));
}

std::string summaryJsonText(const RunResult& r, const SummaryExtra& extra, const CaseEnvelope& env) {
  json j;
  j["complete"] = r.ok;
  j["message"] = r.message;
  if (!extra.scene.empty()) j["scene"] = extra.scene;
  j["history"] = r.ok ? "history.csv" : "history.incomplete.csv";
  j["rows"] = env.rows;
  if (env.rows > 0) {
    requireFiniteSummaryField(env.t_first, "t_first");
    requireFiniteSummaryField(env.t_last, "t_last");
    j["t_first [s]"] = env.t_first;
    j["t_last [s]"] = env.t_last;
  }
  j["integrator"] = r.integrator;
  j["steps"] = r.stats.steps;
  j["rejected_steps"] = r.stats.rejected;
  j["evaluations"] = r.stats.evaluations;
  j["load_evaluations"] = r.stats.load_evaluations;
  j["factorizations"] = r.stats.factorizations;
  if (r.stats.iterations > 0) j["iterations"] = r.stats.iterations;  // collocation only
  requireFiniteSummaryField(r.wall_seconds, "wall_seconds");
  requireFiniteSummaryField(r.build_seconds, "build_seconds");
  j["wall_seconds"] = r.wall_seconds;
  j["build_seconds"] = r.build_seconds;
  j["build_peak_rss_mb"] = r.build_peak_rss / 1e6;
  j["terms"] = r.terms.names();
  json maxima = json::object();
  for (const ColumnEnvelope& m : env.columns) {
    requireFiniteSummaryField(m.abs_max, "maxima." + m.column);
    requireFiniteSummaryField(m.max, "maxima." + m.column);
    requireFiniteSummaryField(m.min, "maxima." + m.column);
    maxima[m.column] = {{"abs_max", m.abs_max}, {"t [s]", m.t_abs}, {"max", m.max}, {"t_max [s]", m.t_max},
                        {"min", m.min}, {"t_min [s]", m.t_min}};
  }
  j["maxima"] = maxima;
  if (!extra.window.empty()) {
    json w = {{"from [s]", extra.window_from}, {"to [s]", extra.window_to}};
    for (const WindowMetric& m : extra.window) {
      requireFiniteSummaryField(m.peak, "window." + m.column);
      requireFiniteSummaryField(m.rms, "window." + m.column);
      w["columns"][m.column] = {{"peak", m.peak}, {"rms", m.rms}};
    }
    j["window"] = w;
  }
  requireFiniteSummaryField(r.max_velocity_jump, "velocity_jumps.max_norm");
  requireFiniteSummaryField(r.work_jumps, "velocity_jumps.work");
  requireFiniteSummaryField(r.jump_dissipation, "velocity_jumps.dissipated");
  // W_jumps: the kinetic energy the plastic velocity updates added (<= 0: removed) [J].
  j["velocity_jumps"] = {{"count", r.velocity_jumps}, {"updates_applied", r.velocity_updates}, {"max_norm", r.max_velocity_jump}, {"work [J]", r.work_jumps}, {"dissipated [J]", r.jump_dissipation}};
  // The first tensile normal contact force (lift-off), on the power grid (simulation.hpp, LiftOff).
  json lift = {{"checked", r.lift_off.checked}, {"detected", r.lift_off.detected}};
  if (r.lift_off.checked) {
    requireFiniteSummaryField(r.lift_off.min_normal, "lift_off.min_normal_force");
    lift["min_normal_force [N]"] = r.lift_off.min_normal;
  }
  if (r.lift_off.detected) {
    requireFiniteSummaryField(r.lift_off.t, "lift_off.t");
    requireFiniteSummaryField(r.lift_off.s, "lift_off.s");
    lift["wheel"] = r.lift_off.wheel;
    lift["t [s]"] = r.lift_off.t;
    lift["s [m]"] = r.lift_off.s;
    lift["on_structure"] = r.lift_off.on_structure;
  }
  j["lift_off"] = lift;
  requireFiniteSummaryField(r.energy_balance_max, "energy_balance_max");
  requireFiniteSummaryField(r.energy_scale, "energy_scale");
  requireFiniteSummaryField(r.vibration_energy_max, "vibration_energy_max");
  j["energy_balance_max"] = r.energy_balance_max;
  j["energy_scale [J]"] = r.energy_scale;
  j["vibration_energy_max [J]"] = r.vibration_energy_max;
  std::vector<std::string> notes = r.notes;
  notes.insert(notes.end(), extra.notes.begin(), extra.notes.end());
  j["notes"] = notes;
  json info = json::object();
  for (const auto& [k, v] : extra.numbers) {
    requireFiniteSummaryField(v, "scene_info." + k);
    info[k] = v;
  }
  for (const auto& [k, v] : extra.texts) info[k] = v;
  for (const auto& [k, v] : extra.integers) info[k] = v;  // counts as JSON integers, flags as booleans
  for (const auto& [k, v] : extra.flags) info[k] = v;
  j["scene_info"] = info;
  j["plot"] = {{"probes", extra.probe_columns}, {"forces", extra.force_columns}};
  if (!extra.envelope.empty()) j["envelope"] = extra.envelope;
  if (const std::optional<DeckAccelerationCheck>& d = extra.deck_acceleration) {
    for (double v : {d->peak, d->s, d->t, d->limit, d->margin, d->ratio, d->cutoff_hz})
      requireFiniteSummaryField(v, "deck_acceleration");
    json dj = {{"peak [m/s^2]", d->peak}, {"rail", d->rail}, {"s [m]", d->s}, {"t [s]", d->t},
               {"cutoff", d->cutoff}, {"modes_summed", d->modes_below}, {"deck", d->deck}};
    if (d->cutoff_hz > 0) dj["cutoff [Hz]"] = d->cutoff_hz;
    if (d->limit > 0) {
      dj["limit [m/s^2]"] = d->limit;
      dj["margin [m/s^2]"] = d->margin;
      dj["ratio peak/limit"] = d->ratio;
      dj["within_limit"] = d->peak <= d->limit;
    }
    j["deck_acceleration"] = dj;
  }
  return j.dump(2) + "\n";
}

std::string writeSummaryJson(const std::string& dir, const RunResult& r, const SummaryExtra& extra) {
  checkShape(r);
  return writeSummaryJson(dir, r, extra, envelopeOf(r, Eigen::Vector3d::Zero(), 2));
}

std::string writeSummaryJson(const std::string& dir, const RunResult& r, const SummaryExtra& extra,
                             const CaseEnvelope& env) {
  const std::string text = summaryJsonText(r, extra, env);  // throws before anything is written
  ensureDir(dir);
  const std::string path = (fs::path(dir) / "summary.json").string();
  writeFileAtomic(path, text);
  return path;
}

bool gnuplotAvailable() {
  return std::system("command -v gnuplot >/dev/null 2>&1") == 0;
}

namespace {

/// The columns of a history CSV (its header line), for the plot script's column numbers.
class HistoryColumns {
 public:
  HistoryColumns(std::istream& in, const fs::path& csv) : csv_(csv) {
    std::string header;
    if (!in || !std::getline(in, header)) throw std::runtime_error(csv.string() + ": cannot read the header");
    std::stringstream ss(header);
    std::string item;
    while (std::getline(ss, item, ',')) names_.push_back(item);
  }
  /// The 1-based (gnuplot) column of `name`.
  int index(const std::string& name) const {
    for (std::size_t i = 0; i < names_.size(); ++i)
      if (names_[i] == name) return static_cast<int>(i) + 1;
    throw std::runtime_error(csv_.string() + ": no column \"" + name + "\" in the header");
  }

 private:
  fs::path csv_;
  std::vector<std::string> names_;
};

/// Whether column `ti` (0-based) of a data line of `in` is non-zero: tau moves.
bool columnMoves(std::istream& in, int ti) {
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string item;
    for (int i = 0; i <= ti && std::getline(ss, item, ','); ++i)
      if (i == ti && std::strtod(item.c_str(), nullptr) != 0) return true;
  }
  return false;
}

// One panel per unit: a rotation, a velocity or an acceleration on a "displacement [m]" axis
// would read as metres. Probe columns end in " [unit]" (run_setup.cpp, probeUnit).
const std::vector<std::pair<std::string, std::string>>& plotUnits() {
  static const std::vector<std::pair<std::string, std::string>> units = {
      {"[m]", "displacement [m]"},          {"[rad]", "rotation [rad]"},
      {"[m/s]", "velocity [m/s]"},          {"[rad/s]", "angular velocity [rad/s]"},
      {"[m/s^2]", "acceleration [m/s^2]"}, {"[rad/s^2]", "angular acceleration [rad/s^2]"}};
  return units;
}

/// The probe columns by unit (plotUnits order); a column without a known unit goes with the
/// displacements.
std::vector<std::vector<std::string>> groupByUnit(const std::vector<std::string>& probe_columns) {
  const auto& units = plotUnits();
  std::vector<std::vector<std::string>> groups(units.size());
  for (const std::string& c : probe_columns) {
    std::size_t g = 0;
    for (std::size_t u = 0; u < units.size(); ++u) {
      const std::string& tail = units[u].first;
      if (c.size() >= tail.size() && c.compare(c.size() - tail.size(), tail.size(), tail) == 0) g = u;
    }
    groups[g].push_back(c);
  }
  return groups;
}

/// Runs `dir`/plot.gp, which writes plot.png.tmp, and renames that to plot.png.
std::string runPlotScript(const std::string& dir, const fs::path& script) {
  const std::string cmd = "cd " + shellQuote(dir) + " && gnuplot plot.gp 2>plot.log";
  if (std::system(cmd.c_str()) != 0) {
    std::error_code ec;
    fs::remove(fs::path(dir) / "plot.png.tmp", ec);
    throw std::runtime_error("plot: gnuplot failed on " + script.string() + " (see " +
                             (fs::path(dir) / "plot.log").string() + ")");
  }
  const fs::path png = fs::path(dir) / "plot.png";
  std::error_code ec;
  fs::rename(fs::path(dir) / "plot.png.tmp", png, ec);
  if (ec) throw std::runtime_error(png.string() + ": gnuplot wrote no image (" + ec.message() + ")");
  fs::remove(fs::path(dir) / "plot.log", ec);
  return png.string();
}

}  // namespace

std::string writePlot(const std::string& dir, const std::string& history_file,
                      const std::vector<std::string>& probe_columns,
                      const std::vector<std::string>& force_columns, const std::string& title) {
  if (probe_columns.empty() && force_columns.empty())
    throw std::invalid_argument("plot: no columns to plot");
  if (!gnuplotAvailable()) throw std::runtime_error("plot: gnuplot is not on PATH");
  const fs::path csv = fs::path(dir) / history_file;
  std::ifstream in(csv);
  const HistoryColumns columns(in, csv);
  // x axis: tau when it moves, else t.
  const bool tau_moves = columnMoves(in, columns.index("tau [-]") - 1);
  const int x = tau_moves ? columns.index("tau [-]") : columns.index("t [s]");
  const auto& units = plotUnits();
  const std::vector<std::vector<std::string>> groups = groupByUnit(probe_columns);
  int panels = force_columns.empty() ? 0 : 1;
  for (const auto& g : groups) panels += g.empty() ? 0 : 1;
  std::ostringstream gp;
  gp << "# flextrack plot: " << history_file << "\n"
     << "set terminal pngcairo size 1000," << 500 + 400 * (panels - 1) << " noenhanced\n"
     << "set output 'plot.png.tmp'\n"
     << "set datafile separator ','\n"
     << "set grid\nset key outside right\n";
  if (panels > 1) gp << "set multiplot layout " << panels << ",1 title " << detail::gnuplotQuote(title) << "\n";
  else gp << "set title " << detail::gnuplotQuote(title) << "\n";
  auto panel = [&](const std::vector<std::string>& cols, const std::string& ylabel) {
    if (cols.empty()) return;
    gp << "set xlabel " << detail::gnuplotQuote(tau_moves ? "tau = v t / l [-]" : "t [s]") << "\n"
       << "set ylabel " << detail::gnuplotQuote(ylabel) << "\n"
       << "plot ";
    for (std::size_t i = 0; i < cols.size(); ++i)
      gp << (i ? ", \\\n     " : "") << detail::gnuplotQuote(history_file) << " every ::1 using " << x << ":"
         << columns.index(cols[i]) << " with lines lw 2 title " << detail::gnuplotQuote(cols[i]);
    gp << "\n";
  };
  for (std::size_t u = 0; u < units.size(); ++u) panel(groups[u], units[u].second);
  panel(force_columns, "wheel force [N] (on the structure while on_wK = 1, else on the rigid track)");
  if (panels > 1) gp << "unset multiplot\n";
  gp << "set output\n";
  const fs::path script = fs::path(dir) / "plot.gp";
  writeFileAtomic(script.string(), gp.str());
  return runPlotScript(dir, script);
}

}  // namespace flextrack
