// The table and plots of a finished sweep (study_sweep.hpp): DIR/cases.csv from the rows of
// DIR/cases/NNNN/row.json, and gnuplot PNGs of the envelope against the first axis.

#include <nlohmann/json.hpp>

#include "common/text_detail.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "flextrack/report/output.hpp"
#include "flextrack/report/envelope_output.hpp"
#include "flextrack/study/study_sweep.hpp"
#include "study/study_table_detail.hpp"
#include "study/study_envelope.hpp"
#include "common/suggest.hpp"

namespace flextrack {

namespace {

using detail::shellQuote;

namespace fs = std::filesystem;
using json = nlohmann::json;

/// The DAF column of a probe in a row (run_report.cpp names it so).
const char* kDafSuffix = ": DAF max|w - w_self| / max_s|w_vehicle,static(s)|";

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

namespace detail {

namespace {

/// "set yrange [lo:hi]" holding the curves' values and `limit` with a margin of 8 % of their
/// span on both sides: gnuplot's own range ends at the data's extreme tick, where a limit on
/// the border hides in the frame.
std::string limitRange(const std::map<std::vector<std::size_t>, std::vector<std::pair<double, double>>>& curves,
                       double limit) {
  double lo = limit, hi = limit;
  for (const auto& [key, points] : curves)
    for (const auto& pt : points) lo = std::min(lo, pt.second), hi = std::max(hi, pt.second);
  const double pad = 0.08 * (hi > lo ? hi - lo : std::max(std::abs(hi), 1.0));
  char range[96];
  std::snprintf(range, sizeof range, "set yrange [%.17g:%.17g]\n", lo - pad, hi + pad);
  return range;
}

}  // namespace

std::string plotColumn(const Study& st, const std::vector<RowData>& rows, const StudyPlot& plot,
                       const fs::path& dir, std::string& why, std::size_t x_axis) {
  const StudyAxis& x = st.axes[x_axis];
  if (!x.numeric) {
    why = "plot of \"" + plot.column + "\" skipped: the " + (x_axis == 0 ? std::string("first axis") : "x axis") + " (" +
          x.key + ") is not numeric";
    return "";
  }
  // Curves: by the values of the other axes (grid); one curve for a zip study.
  std::map<std::vector<std::size_t>, std::vector<std::pair<double, double>>> curves;
  std::vector<std::vector<std::size_t>> order;
  bool any = false;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::vector<std::size_t> vi = caseValueIndices(st, i);
    std::vector<std::size_t> key;  // the value indices of the other axes (grid)
    for (std::size_t k = 0; k < vi.size() && !st.zip; ++k)
      if (k != x_axis) key.push_back(vi[k]);
    if (!curves.count(key)) order.push_back(key);
    auto& c = curves[key];
    double y = 0;
    if (rows[i].ok && cellValue(rows[i], plot.column, y)) {
      c.push_back({std::strtod(x.values[vi[x_axis]].c_str(), nullptr), y});
      any = true;
    }
  }
  if (!any) {
    why = "plot of \"" + plot.column + "\" skipped: no finished case has that column";
    return "";
  }
  const std::string stem = fileStem(plot.column);
  const fs::path dat = dir / (stem + ".dat"), gp = dir / (stem + ".gp"), png = dir / (stem + ".png");
  std::ostringstream data, script;
  data.precision(17);
  script << "set terminal pngcairo noenhanced size 1000,650\nset output " << detail::gnuplotQuote(png.filename().string()) << "\n"
         << "set grid\nset key top left box opaque\nset xlabel " << detail::gnuplotQuote(axisColumn(x)) << "\nset ylabel "
         << detail::gnuplotQuote(plot.column) << "\nset title " << detail::gnuplotQuote(fs::path(st.path).filename().string() + ": " + plot.column) << "\n";
  if (plot.has_limit) script << limitRange(curves, plot.limit);
  script << "plot ";
  std::size_t block = 0;
  for (const auto& key : order) {
    for (const auto& [a, b] : curves[key]) data << a << " " << b << "\n";
    data << "\n\n";
    std::string title;
    for (std::size_t k = 0, a = 0; k < key.size(); ++k, ++a) {
      if (a == x_axis) ++a;  // key holds the axes other than the x axis, in order
      const StudyAxis& ax = st.axes[a];
      if (ax.values.size() > 1)  // an axis of one value is the same for every curve
        title += (title.empty() ? "" : ", ") + ax.key + " = " + unquoted(ax.values[key[k]]) +
                 (ax.unit.empty() ? "" : " " + ax.unit);
    }
    if (title.empty()) title = plot.column;
    script << (block ? ", \\\n     " : "") << detail::gnuplotQuote(dat.filename().string()) << " index " << block
           << " using 1:2 with linespoints pt 7 ps 0.6 title " << detail::gnuplotQuote(title);
    ++block;
  }
  if (plot.has_limit) {
    char lim[40];
    std::snprintf(lim, sizeof lim, "%.17g", plot.limit);
    script << ", \\\n     " << lim << " with lines lw 2 dt 2 lc rgb \"red\" title "
           << detail::gnuplotQuote(plot.limit_label.empty() ? "limit " + std::string(lim) : plot.limit_label);
  }
  script << "\n";
  writeFileAtomic(dat.string(), data.str());
  writeFileAtomic(gp.string(), script.str());
  // Run in the plots directory: the script names its files relative to it (re-runnable there).
  const std::string cmd = "cd " + shellQuote(dir.string()) + " && gnuplot " + shellQuote(gp.filename().string()) +
                          " 2>" + shellQuote(stem + ".log");
  if (std::system(cmd.c_str()) != 0 || !fs::exists(png)) {
    why = "plot of \"" + plot.column + "\": gnuplot failed (see " + (dir / (stem + ".log")).string() + ")";
    return "";
  }
  fs::remove(dir / (stem + ".log"));
  return png.string();
}

}  // namespace detail

namespace {

using detail::RowData;

/// The rows of DIR/cases/NNNN/row.json and their columns in the order they first appear
/// (status and message are appended last).
struct SweepRows {
  std::vector<RowData> rows;
  std::vector<std::string> header;
  std::map<std::string, bool> seen;
};

/// Reads the row in `f` into `r` and its new columns into `all`; false when the case has no row yet.
bool readRow(const fs::path& f, RowData& r, TableOutcome& out, SweepRows& all) {
  std::ifstream in(f);
  if (!in) return false;
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(f.string(), "", std::string("malformed row: ") + e.what() +
                                         " (the sweep with --resume runs the case again)");
  }
  r.present = true;
  r.ok = j.value("status", "") == "ok";
  if (!r.ok) ++out.failed;
  const auto cols = j.at("columns").get<std::vector<std::string>>();
  const auto cells = j.at("cells").get<std::vector<std::string>>();
  for (std::size_t c = 0; c < cols.size() && c < cells.size(); ++c) {
    r.cells[cols[c]] = cells[c];
    if (!all.seen[cols[c]]) {
      all.seen[cols[c]] = true;
      if (cols[c] != "status" && cols[c] != "message") all.header.push_back(cols[c]);
    }
  }
  if (j.contains("probe_columns")) r.probe_columns = j["probe_columns"].get<std::vector<std::string>>();
  return true;
}

/// cases.csv: the header, then one line per case, an empty cell where a case lacks a column.
std::string casesCsv(const SweepRows& all) {
  std::ostringstream os;
  for (std::size_t c = 0; c < all.header.size(); ++c) os << (c ? "," : "") << csvField(all.header[c]);
  os << "\n";
  for (const RowData& r : all.rows) {
    for (std::size_t c = 0; c < all.header.size(); ++c) {
      const auto it = r.cells.find(all.header[c]);
      os << (c ? "," : "") << (it == r.cells.end() ? "" : csvField(it->second));
    }
    os << "\n";
  }
  return os.str();
}

/// The plots to draw: every probe's peak |value| and its DAF, then the study's own.
std::vector<StudyPlot> wantedPlots(const Study& st, const SweepRows& all) {
  std::vector<StudyPlot> wanted;
  std::vector<std::string> probes;
  for (const RowData& r : all.rows)
    for (const std::string& p : r.probe_columns)
      if (std::find(probes.begin(), probes.end(), p) == probes.end()) probes.push_back(p);
  for (const std::string& p : probes) {
    wanted.push_back({p + " peak", false, 0, ""});
    const std::string label = p.substr(0, p.find(" ["));
    if (all.seen.count(label + kDafSuffix)) wanted.push_back({label + kDafSuffix, false, 0, ""});
  }
  // A study plot of a column that a default plot shows replaces it (the same curves with the
  // study's limit line): one file per column, not the default drawn and then overwritten.
  for (const StudyPlot& p : st.plots) {
    wanted.erase(std::remove_if(wanted.begin(), wanted.end(), [&](const StudyPlot& w) { return w.column == p.column; }),
                 wanted.end());
    wanted.push_back(p);
  }
  return wanted;
}

}  // namespace

void checkPlotColumns(const SweepPlan& plan, const std::string& dir, const std::vector<std::size_t>& cases) {
  const Study& st = plan.study;
  TableOutcome unused;
  SweepRows all;
  std::vector<RowData> ok_rows;
  std::string first_row;  // a row file to point at, for the whole list of columns
  for (std::size_t i : cases) {
    const fs::path f = fs::path(dir) / "cases" / caseDirName(plan, i) / "row.json";
    RowData r;
    if (!readRow(f, r, unused, all) || !r.ok) continue;
    if (first_row.empty()) first_row = f.string();
    ok_rows.push_back(std::move(r));
  }
  if (ok_rows.empty()) return;  // failed cases only: the table's notes say what is missing
  // The names a plot can take: the numeric columns, and "X peak" for each "X max", "X min" pair.
  std::vector<std::string> names, peaks;
  for (const std::string& c : all.header) {
    names.push_back(c);
    const std::string max = " max";
    if (c.size() > max.size() && c.compare(c.size() - max.size(), max.size(), max) == 0) {
      const std::string base = c.substr(0, c.size() - max.size());
      if (all.seen.count(base + " min")) peaks.push_back(base + " peak");
    }
  }
  names.insert(names.end(), peaks.begin(), peaks.end());
  for (std::size_t k = 0; k < st.plots.size(); ++k) {
    const std::string& column = st.plots[k].column;
    double v = 0;
    const bool numeric = std::any_of(ok_rows.begin(), ok_rows.end(),
                                     [&](const RowData& r) { return cellValue(r, column, v); });
    if (numeric) continue;
    const bool known = std::find(names.begin(), names.end(), column) != names.end();
    const std::string near = known ? "" : nearestKey(column, names);
    std::string peak_list;
    for (const std::string& p : peaks) peak_list += (peak_list.empty() ? "\"" : ", \"") + p + "\"";
    throw InputError(st.path, "plots[" + std::to_string(k) + "].column",
                     "\"" + column + "\" " +
                         (known ? std::string("holds no number in the cases run so far")
                                : "is not a column of this study's cases" +
                                      (near.empty() ? std::string() : " (did you mean \"" + near + "\"?)")) +
                         "; the peaks that can be plotted: " + peak_list + "; every column: " + first_row +
                         " (the sweep directory keeps the cases run: fix the column and run again with --resume)");
  }
}

TableOutcome writeSweepTable(const Study& st, const std::string& dir, bool plots) {
  const fs::path root(dir);
  const Study on_disk = loadSweepStudy(dir);
  if (!sameCases(on_disk.canonical, st.canonical))
    throw InputError((root / "study.json").string(), "", "holds another study than " + st.path);
  SweepPlan names;  // only for the directory names
  names.study = st;
  TableOutcome out;
  out.cases = caseCount(st);
  std::size_t digits = 1;
  for (std::size_t m = out.cases > 0 ? out.cases - 1 : 0; m >= 10; m /= 10) ++digits;
  names.width = std::max<std::size_t>(4, digits);

  SweepRows all;
  all.rows.resize(out.cases);
  for (std::size_t i = 0; i < out.cases; ++i)
    if (!readRow(root / "cases" / caseDirName(names, i) / "row.json", all.rows[i], out, all))
      out.missing.push_back(i);
  if (!out.missing.empty()) return out;  // nothing that looks complete
  all.header.push_back("status");
  all.header.push_back("message");
  out.table = (root / "cases.csv").string();
  writeFileAtomic(out.table, casesCsv(all));
  // The envelope along the deck over every case, from the cases' envelope.csv (study_envelope.hpp).
  std::vector<fs::path> case_dirs;
  std::vector<bool> case_ok;
  for (std::size_t i = 0; i < out.cases; ++i) {
    case_dirs.push_back(root / "cases" / caseDirName(names, i));
    case_ok.push_back(all.rows[i].ok);
  }
  const detail::StudyEnvelopeFiles env = detail::writeStudyEnvelope(st, root, case_dirs, case_ok);
  out.envelope = env.envelope;
  out.deck_acceleration = env.deck_acceleration;
  out.notes.insert(out.notes.end(), env.notes.begin(), env.notes.end());

  if (!plots) return out;
  if (!gnuplotAvailable()) {
    out.notes.push_back("gnuplot is not on PATH: no plots");
    return out;
  }
  const fs::path pdir = root / "plots";
  fs::create_directories(pdir);
  for (const StudyPlot& p : wantedPlots(st, all)) {
    std::string why;
    const std::string png = detail::plotColumn(st, all.rows, p, pdir, why, 0);
    if (!png.empty()) out.plots.push_back(png);
    else out.notes.push_back(why);
  }
  if (!out.envelope.empty()) {  // the study envelope along the deck, next to the others
    const fs::path csv(out.envelope);
    try {
      out.plots.push_back(writeEnvelopePlot(root.string(), csv.filename().string(),
                                            fs::path(st.path).filename().string() + ": envelope along the deck over all cases",
                                            "plots/envelope"));
    } catch (const std::runtime_error& e) {
      out.notes.push_back(std::string("plot of the study envelope: ") + e.what());
    }
  }
  return out;
}

}  // namespace flextrack
