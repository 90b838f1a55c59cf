// Output files of a run (output.hpp): history CSV, summary JSON, gnuplot PNG.

#include "flextrack/report/output.hpp"

#include "flextrack/simulation/case_envelope.hpp"

#include <nlohmann/json.hpp>

#include "common/text_detail.hpp"

#include <algorithm>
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
    for (const ColumnEnvelope& p : r.peaks) {  // the extremes between the rows (RunResult::peaks)
      if (p.column != m.column) continue;
      if (p.max > m.max) m.max = p.max, m.t_max = p.t_max;
      if (p.min < m.min) m.min = p.min, m.t_min = p.t_min;
      if (std::abs(m.max) > m.abs_max) m.abs_max = std::abs(m.max), m.t = m.t_max;
      if (std::abs(m.min) > m.abs_max) m.abs_max = std::abs(m.min), m.t = m.t_min;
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

namespace {

/// summary.json's `window`: the peak and RMS of every column over output.window's rows.
json windowJson(const SummaryExtra& extra) {
  json w = {{"from [s]", extra.window_from}, {"to [s]", extra.window_to}};
  for (const WindowMetric& m : extra.window) {
    requireFiniteSummaryField(m.peak, "window." + m.column);
    requireFiniteSummaryField(m.rms, "window." + m.column);
    w["columns"][m.column] = {{"peak", m.peak}, {"rms", m.rms}};
  }
  return w;
}

/// summary.json "velocity_jumps": the counts and energies of the run's velocity updates, and
/// each update that mattered.
json velocityJumpsJson(const RunResult& r) {
  requireFiniteSummaryField(r.max_velocity_jump, "velocity_jumps.max_norm");
  requireFiniteSummaryField(r.work_jumps, "velocity_jumps.work");
  requireFiniteSummaryField(r.jump_dissipation, "velocity_jumps.dissipated");
  // W_jumps: the kinetic energy the plastic velocity updates added (<= 0: removed) [J].
  json vj = {{"count", r.velocity_jumps}, {"updates_applied", r.velocity_updates}, {"max_norm", r.max_velocity_jump}, {"work [J]", r.work_jumps}, {"dissipated [J]", r.jump_dissipation}};
  // Each update that mattered: where, |delta eta'|, the kinetic energy change with its sign
  // (< 0 a fall) and the plastic loss (>= 0); their sum is the travel's impulsive work.
  json events = json::array();
  for (const VelocityJumpEvent& e : r.velocity_jump_events) {
    requireFiniteSummaryField(e.jump, "velocity_jumps.events.delta_eta_dot_norm");
    requireFiniteSummaryField(e.energy_change, "velocity_jumps.events.kinetic_energy_change");
    requireFiniteSummaryField(e.dissipated, "velocity_jumps.events.plastic_loss");
    events.push_back({{"t [s]", e.t},
                      {"wheel", e.wheel >= 0 ? json(e.wheel) : json(nullptr)},
                      {"where", e.wheel < 0 ? "element boundary or profile kink" : e.entering ? "enters" : "leaves"},
                      {"delta_eta_dot_norm", e.jump},
                      {"kinetic_energy_change [J]", e.energy_change},
                      {"plastic_loss [J]", e.dissipated}});
  }
  vj["events"] = events;
  return vj;
}

/// summary.json "step_taken": the steps the integrator took (measured, not integrator.dt): the
/// longest limits the accuracy; the shortest are the remainders at switch points and output times.
json stepTakenJson(const IntegratorStats& s) {
  requireFiniteSummaryField(s.h_max, "step_taken.largest");
  requireFiniteSummaryField(s.h_min, "step_taken.smallest");
  return {{"count", s.steps}, {"largest [s]", s.h_max}, {"smallest [s]", s.h_min}};
}

/// summary.json "maxima": per column the largest magnitude, the max and the min, with their times.
json maximaJson(const CaseEnvelope& env) {
  json maxima = json::object();
  for (const ColumnEnvelope& m : env.columns) {
    requireFiniteSummaryField(m.abs_max, "maxima." + m.column);
    requireFiniteSummaryField(m.max, "maxima." + m.column);
    requireFiniteSummaryField(m.min, "maxima." + m.column);
    maxima[m.column] = {{"abs_max", m.abs_max}, {"t [s]", m.t_abs}, {"max", m.max}, {"t_max [s]", m.t_max},
                        {"min", m.min}, {"t_min [s]", m.t_min}};
  }
  return maxima;
}

/// summary.json "lift_off": the first tensile normal contact force, on the power grid
/// (simulation.hpp, LiftOff).
json liftOffJson(const LiftOff& l) {
  json lift = {{"checked", l.checked}, {"detected", l.detected}};
  if (l.checked) {
    requireFiniteSummaryField(l.min_normal, "lift_off.min_normal_force");
    lift["min_normal_force (compression > 0) [N]"] = l.min_normal;
  }
  if (l.detected) {
    requireFiniteSummaryField(l.t, "lift_off.t");
    requireFiniteSummaryField(l.s, "lift_off.s");
    lift["wheel"] = l.wheel;
    lift["t [s]"] = l.t;
    lift["s [m]"] = l.s;
    lift["on_structure"] = l.on_structure;
  }
  return lift;
}

/// summary.json "scene_info": the scene's figures, texts, counts (JSON integers) and flags.
json sceneInfoJson(const SummaryExtra& extra) {
  json info = json::object();
  for (const auto& [k, v] : extra.numbers) {
    requireFiniteSummaryField(v, "scene_info." + k);
    info[k] = v;
  }
  for (const auto& [k, v] : extra.texts) info[k] = v;
  for (const auto& [k, v] : extra.integers) info[k] = v;
  for (const auto& [k, v] : extra.flags) info[k] = v;
  return info;
}

/// summary.json "deck_acceleration": the deck's peak acceleration against its limit.
json deckAccelerationJson(const DeckAccelerationCheck& d) {
  for (double v : {d.peak, d.s, d.t, d.limit, d.margin, d.ratio, d.cutoff_hz})
    requireFiniteSummaryField(v, "deck_acceleration");
  json dj = {{"peak [m/s^2]", d.peak}, {"rail", d.rail}, {"s [m]", d.s}, {"t [s]", d.t},
             {"cutoff", d.cutoff}, {"modes_summed", d.modes_below}, {"deck", d.deck}};
  if (d.cutoff_hz > 0) dj["cutoff [Hz]"] = d.cutoff_hz;
  if (d.limit > 0) {
    dj["limit [m/s^2]"] = d.limit;
    dj["margin [m/s^2]"] = d.margin;
    dj["ratio peak/limit"] = d.ratio;
    dj["within_limit"] = d.peak <= d.limit;
  }
  return dj;
}

}  // namespace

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
  if (r.stats.steps > 0) j["step_taken"] = stepTakenJson(r.stats);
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
  j["maxima"] = maximaJson(env);
  if (!extra.window.empty()) j["window"] = windowJson(extra);
  j["velocity_jumps"] = velocityJumpsJson(r);
  j["lift_off"] = liftOffJson(r.lift_off);
  requireFiniteSummaryField(r.energy_balance_max, "energy_balance_max");
  requireFiniteSummaryField(r.energy_scale, "energy_scale");
  requireFiniteSummaryField(r.vibration_energy_max, "vibration_energy_max");
  j["energy_balance_max"] = r.energy_balance_max;
  j["energy_scale [J]"] = r.energy_scale;
  j["vibration_energy_max [J]"] = r.vibration_energy_max;
  std::vector<std::string> notes = r.notes;
  notes.insert(notes.end(), extra.notes.begin(), extra.notes.end());
  j["notes"] = notes;
  j["scene_info"] = sceneInfoJson(extra);
  j["plot"] = {{"probes", extra.probe_columns}, {"forces", extra.force_columns}};
  if (!extra.envelope.empty()) j["envelope"] = extra.envelope;
  if (extra.deck_acceleration) j["deck_acceleration"] = deckAccelerationJson(*extra.deck_acceleration);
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

/// The largest |value| of each column (0-based) over the data lines of `in`.
std::vector<double> columnPeaks(std::istream& in) {
  std::vector<double> peak;
  std::string line, item;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    for (std::size_t i = 0; std::getline(ss, item, ','); ++i) {
      if (peak.size() <= i) peak.resize(i + 1, 0.0);
      peak[i] = std::max(peak[i], std::abs(std::strtod(item.c_str(), nullptr)));
    }
  }
  return peak;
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

/// Columns of one unit whose peaks differ by more than this factor get their own axes: on a
/// shared axis the smaller curve would be a flat line (a car body's 0.4 m sag on its springs
/// against a deck's 1.7 mm deflection), and within it each curve spans a tenth of the axis or more.
constexpr double kSharedAxisRange = 10;

/// `cols` (one unit) split into panels whose columns' peaks lie within kSharedAxisRange of the
/// panel's largest, the largest first; the columns keep their order within a panel.
std::vector<std::vector<std::string>> panelsByMagnitude(const std::vector<std::string>& cols,
                                                        const std::vector<double>& peak_of) {
  std::vector<std::size_t> order(cols.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return peak_of[a] > peak_of[b]; });
  std::vector<int> panel(cols.size(), -1);
  std::vector<double> top;
  for (std::size_t i : order) {
    for (std::size_t p = 0; p < top.size() && panel[i] < 0; ++p)
      if (peak_of[i] * kSharedAxisRange >= top[p] && peak_of[i] > 0) panel[i] = static_cast<int>(p);
    if (panel[i] < 0) {
      panel[i] = static_cast<int>(top.size());
      top.push_back(peak_of[i]);
    }
  }
  std::vector<std::vector<std::string>> out(top.size());
  for (std::size_t i = 0; i < cols.size(); ++i) out[panel[i]].push_back(cols[i]);
  return out;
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
  const std::vector<double> peaks = columnPeaks(in);
  auto peak = [&](const std::string& c) {
    const std::size_t i = static_cast<std::size_t>(columns.index(c) - 1);
    return i < peaks.size() ? peaks[i] : 0.0;
  };
  // x axis: tau when it moves, else t.
  const bool tau_moves = peak("tau [-]") > 0;
  const int x = tau_moves ? columns.index("tau [-]") : columns.index("t [s]");
  const auto& units = plotUnits();
  const std::vector<std::vector<std::string>> groups = groupByUnit(probe_columns);
  // The panels: per unit, and within a unit per order of magnitude (panelsByMagnitude), each
  // with its own y axis; the wheel forces last.
  std::vector<std::pair<std::vector<std::string>, std::string>> panels;
  for (std::size_t u = 0; u < units.size(); ++u) {
    std::vector<double> p;
    for (const std::string& c : groups[u]) p.push_back(peak(c));
    for (auto& cols : panelsByMagnitude(groups[u], p)) panels.push_back({std::move(cols), units[u].second});
  }
  if (!force_columns.empty()) panels.push_back({force_columns, "wheel force [N]"});
  const std::size_t n = panels.size();
  std::ostringstream gp;
  // Margins fixed in character widths, so that every panel's y label and tick labels fit
  // (gnuplot's automatic margins differ between panels and clip long tick labels), and the key
  // below each panel's plot area, where long column names do not shrink it.
  gp << "# flextrack plot: " << history_file << "\n"
     << "set terminal pngcairo size 1100," << 120 + 380 * n << " noenhanced\n"
     << "set output 'plot.png.tmp'\n"
     << "set datafile separator ','\n"
     << "set grid\nset key below horizontal\nset lmargin 14\nset rmargin 4\nset format y '%.4g'\n";
  if (n > 1) gp << "set multiplot layout " << n << ",1 title " << detail::gnuplotQuote(title) << "\n";
  else gp << "set title " << detail::gnuplotQuote(title) << "\n";
  for (const auto& [cols, ylabel] : panels) {
    gp << "set xlabel " << detail::gnuplotQuote(tau_moves ? "tau = v t / l [-]" : "t [s]") << "\n"
       << "set ylabel " << detail::gnuplotQuote(ylabel) << "\n"
       << "plot ";
    for (std::size_t i = 0; i < cols.size(); ++i)
      gp << (i ? ", \\\n     " : "") << detail::gnuplotQuote(history_file) << " every ::1 using " << x << ":"
         << columns.index(cols[i]) << " with lines lw 2 title " << detail::gnuplotQuote(cols[i]);
    gp << "\n";
  }
  if (n > 1) gp << "unset multiplot\n";
  gp << "set output\n";
  const fs::path script = fs::path(dir) / "plot.gp";
  writeFileAtomic(script.string(), gp.str());
  return runPlotScript(dir, script);
}

}  // namespace flextrack
