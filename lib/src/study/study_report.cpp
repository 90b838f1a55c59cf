// The report of a finished sweep (study_report.hpp): DIR/report.md from DIR/cases.csv.
//
// A response of the table is a "family": the columns "X max" and "X min" of one history
// column X (a probe), whose peak is max(|X max|, |X min|), as the sweep's plots take it; or a
// single-valued column (a probe's DAF). The report groups the cases by the values of every
// axis but the speed (one group per train of a train axis) and gives, per group and family,
// the largest peak over the speeds and the speed where it is reached.

#include "flextrack/study/study_report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>

#include "common/format_double.hpp"
#include "common/text_detail.hpp"
#include "flextrack/common/errors.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/report/output.hpp"
#include "study/study_table_detail.hpp"

namespace flextrack {

namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

/// DIR/cases.csv: its header and its rows, each a cell per header column.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
};

Table readTable(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "", "cannot read the table: the sweep has not finished (run it, or --merge its shards)");
  Table t;
  std::string line;
  std::getline(in, line);
  t.header = detail::csvFields(line);
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    t.rows.push_back(detail::csvFields(line));
    if (t.rows.back().size() != t.header.size())
      throw InputError(path.string(), "line " + std::to_string(n),
                       "found " + std::to_string(t.rows.back().size()) + " cells, expected " +
                           std::to_string(t.header.size()) + " (one per header column)");
  }
  return t;
}

/// The responses of the table: for each history column X with "X max" and "X min", "X peak"
/// (max(|X max|, |X min|), as the sweep's plots take it); and each DAF column as it is.
std::vector<std::string> families(const Table& t) {
  std::vector<std::string> out;
  const std::string mx = " max";
  for (const std::string& h : t.header) {
    if (h.size() > mx.size() && h.compare(h.size() - mx.size(), mx.size(), mx) == 0) {
      const std::string base = h.substr(0, h.size() - mx.size());
      if (t.column(base + " min") >= 0) out.push_back(base + " peak");
    } else if (h.find(": DAF") != std::string::npos) {
      out.push_back(h);
    }
  }
  return out;
}

/// The table's rows as the plots read them (detail::RowData).
std::vector<detail::RowData> rowData(const Table& t) {
  const int status = t.column("status");
  std::vector<detail::RowData> rows(t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    rows[i].present = true;
    rows[i].ok = status < 0 || t.rows[i][status] == "ok";
    for (std::size_t c = 0; c < t.header.size(); ++c) rows[i].cells[t.header[c]] = t.rows[i][c];
  }
  return rows;
}

/// Index of the speed axis: motion.speed, else any axis whose key names a speed or alpha,
/// else the first numeric axis; -1 if none.
int speedAxis(const Study& st) {
  for (std::size_t k = 0; k < st.axes.size(); ++k)
    if (st.axes[k].key == "motion.speed") return static_cast<int>(k);
  for (std::size_t k = 0; k < st.axes.size(); ++k)
    if (st.axes[k].numeric && (st.axes[k].key.find("speed") != std::string::npos ||
                               st.axes[k].key == "nondimensional.alpha" || st.axes[k].key.find("v_max") != std::string::npos))
      return static_cast<int>(k);
  for (std::size_t k = 0; k < st.axes.size(); ++k)
    if (st.axes[k].numeric) return static_cast<int>(k);
  return -1;
}

/// "vehicle.name = HSLM-A1, ..." of the axes other than `skip` in case `i`.
std::string groupLabel(const Study& st, std::size_t i, int skip) {
  const std::vector<std::size_t> vi = caseValueIndices(st, i);
  std::string s;
  for (std::size_t k = 0; k < st.axes.size(); ++k)
    if (static_cast<int>(k) != skip && st.axes[k].values.size() > 1)
      s += (s.empty() ? "" : ", ") + st.axes[k].key + " = " + detail::unquoted(st.axes[k].values[vi[k]]);
  return s.empty() ? "all cases" : s;
}

/// Text for a markdown table cell: '|' escaped (the DAF columns hold "max|w - w_self|").
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

/// The scene of case 0 as a two-column table of its scalar settings, by section.
void sceneTable(std::ostream& md, const std::string& scene_text) {
  const ojson doc = ojson::parse(scene_text);
  md << "| section | settings |\n|---|---|\n";
  for (const char* section : {"structure", "vehicle", "rails", "motion", "loads", "initial", "integrator", "time"}) {
    if (!doc.contains(section)) continue;
    std::string cell;
    std::function<void(const std::string&, const ojson&)> add = [&](const std::string& key, const ojson& v) {
      if (v.is_object()) {
        for (const auto& [k, w] : v.items()) add(key.empty() ? k : key + "." + k, w);
      } else if (v.is_array() && v.size() > 6) {
        cell += (cell.empty() ? "" : ", ") + key + " = [" + std::to_string(v.size()) + " values]";
      } else {
        cell += (cell.empty() ? "" : ", ") + (key.empty() ? std::string() : key + " = ") + v.dump();
      }
    };
    add("", doc[section]);
    for (char& c : cell)
      if (c == '|') c = '/';
    md << "| " << section << " | " << cell << " |\n";
  }
}

/// The kept structure modes of case 0: frequency and kind.
void frequencyTable(std::ostream& md, const Study& st, std::vector<std::string>& notes) {
  try {
    const Scene scene = caseScene(st, 0);
    const ReducedModel model(scene.model);
    const Eigen::VectorXd omega = model.structureModes().omega();
    md << "| mode | f [Hz] | kind |\n|---|---|---|\n";
    for (int j = 0; j < omega.size(); ++j)
      md << "| " << j + 1 << " | " << fmt(omega[j] / (2 * std::numbers::pi)) << " | "
         << (j < static_cast<int>(model.structureModeKinds().size()) ? modeKindName(model.structureModeKinds()[j]) : "")
         << " |\n";
  } catch (const std::exception& e) {
    md << "(not available: " << e.what() << ")\n";
    notes.push_back(std::string("frequencies not listed: ") + e.what());
  }
}

/// What the sections of the report read: the table, its rows as the plots read them, the
/// responses, the speed axis and the groups of cases (one per train).
struct ReportData {
  const Study& st;
  Table t;
  std::vector<detail::RowData> rows;
  std::vector<std::string> responses;
  int speed = -1;
  std::vector<std::string> group_order;
  std::map<std::string, std::vector<std::size_t>> groups;
  std::vector<std::size_t> every;

  ReportData(const Study& study, const fs::path& table) : st(study), t(readTable(table)) {
    rows = rowData(t);
    responses = families(t);
    speed = speedAxis(st);
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      const std::string g = groupLabel(st, i, speed);
      if (!groups.count(g)) group_order.push_back(g);
      groups[g].push_back(i);
      every.push_back(i);
    }
  }
  /// The largest value of `response` over the finished `cases` (-1: none), and where.
  double peakOver(const std::string& response, const std::vector<std::size_t>& cases, std::size_t& at) const {
    double best = -1;
    for (std::size_t i : cases) {
      double v = 0;
      if (rows[i].ok && detail::cellValue(rows[i], response, v) && v > best) best = v, at = i;
    }
    return best;
  }
  std::string speedOf(std::size_t i) const {
    return speed >= 0 ? detail::unquoted(st.axes[speed].values[caseValueIndices(st, i)[speed]]) : std::to_string(i);
  }
};

void peaksSection(std::ostream& md, const ReportData& d) {
  md << "\n## Peaks by " << (d.group_order.size() > 1 ? "group" : "study") << "\n\n"
     << "Each cell: the largest value over the " << (d.speed >= 0 ? axisColumn(d.st.axes[d.speed]) : "case")
     << " values, and at which.\n\n| group |";
  for (const std::string& r : d.responses) md << " " << cell(r) << " |";
  md << "\n|---|";
  for (std::size_t k = 0; k < d.responses.size(); ++k) md << "---|";
  md << "\n";
  for (const std::string& g : d.group_order) {
    md << "| " << cell(g) << " |";
    for (const std::string& r : d.responses) {
      std::size_t at = 0;
      const double v = d.peakOver(r, d.groups.at(g), at);
      if (v < 0) md << " - |";
      else md << " " << fmt(v) << " at " << d.speedOf(at) << " |";
    }
    md << "\n";
  }
}

void governingSection(std::ostream& md, const ReportData& d) {
  md << "\n## Governing cases\n\n| response | largest | case |\n|---|---|---|\n";
  for (const std::string& r : d.responses) {
    std::size_t at = 0;
    const double v = d.peakOver(r, d.every, at);
    md << "| " << cell(r) << " | " << (v < 0 ? "-" : fmt(v)) << " | " << (v < 0 ? "no finished case" : cell(caseLabel(d.st, at)))
       << " |\n";
  }
}

void limitsSection(std::ostream& md, const ReportData& d, std::vector<std::string>& notes) {
  bool any = false;
  for (const StudyPlot& p : d.st.plots) any = any || p.has_limit;
  if (!any) return;
  md << "\n## Limits\n\n| response | limit | largest | margin (limit - largest) | ratio | case |\n|---|---|---|---|---|---|\n";
  for (const StudyPlot& p : d.st.plots) {
    if (!p.has_limit) continue;
    std::size_t at = 0;
    const double v = d.peakOver(p.column, d.every, at);
    if (v < 0) {
      md << "| " << cell(p.column) << " | " << fmt(p.limit) << " | not in the table | | | |\n";
      notes.push_back("limit on \"" + p.column + "\": no finished case has that column");
      continue;
    }
    md << "| " << cell(p.column + " (" + p.limit_label + ")") << " | " << fmt(p.limit) << " | " << fmt(v) << " | "
       << fmt(p.limit - v) << " | " << fmt(v / p.limit) << " | " << cell(caseLabel(d.st, at)) << " |\n";
  }
}

/// The study's envelope along the deck (DIR/envelope.csv, study_envelope.cpp) and its deck
/// acceleration check (DIR/deck_acceleration.json), when the cases' scene asks for them: per
/// quantity the largest |value| over the deck, where and in which case; the governing case of
/// the deck acceleration with its margin; the plot along the deck.
void deckSection(std::ostream& md, const ReportData& d, const fs::path& root) {
  const bool complete = fs::exists(root / "envelope.csv");
  if (!complete && !fs::exists(root / "envelope.incomplete.csv")) return;
  const Table env = readTable(root / (complete ? "envelope.csv" : "envelope.incomplete.csv"));
  md << "\n## Envelope along the deck\n\n";
  if (!complete) md << "Incomplete: some cases failed or hold no envelope (`envelope.incomplete.csv`).\n\n";
  const int s_col = env.column("s [m]"), rail_col = env.column("rail");
  md << "| quantity | largest \\|value\\| | at s [m] | case | t [s] |\n|---|---|---|---|---|\n";
  for (const std::string& h : env.header) {
    if (h.size() < 4 || h.compare(h.size() - 4, 4, " max") != 0) continue;
    const std::string q = h.substr(0, h.size() - 4);
    double best = -1;
    std::string where, which, when;
    for (const char* side : {" max", " min"}) {
      const int c = env.column(q + side), cc = env.column(q + side + " case"), ct = env.column(q + side + " t [s]");
      if (c < 0 || cc < 0 || ct < 0) continue;
      for (const auto& row : env.rows) {
        const double v = std::abs(std::strtod(row[c].c_str(), nullptr));
        if (v <= best) continue;
        best = v;
        where = (rail_col >= 0 ? "rail " + row[rail_col] + ", " : std::string()) + row[s_col];
        which = cell(caseLabel(d.st, std::strtoul(row[cc].c_str(), nullptr, 10)));
        when = row[ct];
      }
    }
    if (best >= 0) md << "| " << cell(q) << " | " << fmt(best) << " | " << where << " | " << which << " | " << when << " |\n";
  }
  if (fs::exists(root / "deck_acceleration.json")) {
    std::ifstream in(root / "deck_acceleration.json");
    const ojson j = ojson::parse(in);
    const ojson& a = j;  // the governing case's deck_acceleration keys, at the top level
    md << "\nDeck acceleration (EN 1990 A2.4.4.2.1): governing " << cell(j.value("label", std::string("?")));
    if (a.contains("peak [m/s^2]")) md << ", peak " << fmt(a["peak [m/s^2]"].get<double>()) << " m/s^2";
    if (a.contains("s [m]")) md << " at s = " << fmt(a["s [m]"].get<double>()) << " m";
    if (a.contains("limit [m/s^2]"))
      md << ", limit " << fmt(a["limit [m/s^2]"].get<double>()) << " m/s^2, margin "
         << fmt(a["margin [m/s^2]"].get<double>()) << " m/s^2 (" << (a.value("within_limit", false) ? "within" : "exceeded") << ")";
    if (a.contains("cutoff [Hz]")) md << "; modes up to " << fmt(a["cutoff [Hz]"].get<double>()) << " Hz";
    md << (j.value("complete", true) ? "" : " (not every case checked)") << ".\n";
  }
  if (fs::exists(root / "plots" / "envelope.png")) md << "\n![envelope along the deck](plots/envelope.png)\n";
}

/// Each response against the speed, one curve per group, into DIR/report/ (with the study's
/// limit line where it has one).
void plotsSection(std::ostream& md, const ReportData& d, const fs::path& root, StudyReport& out) {
  md << "\n## Plots\n\n";
  if (d.speed < 0) {
    md << "(none: the study has no numeric axis to draw against)\n";
    out.notes.push_back("report: no plots, no numeric axis");
    return;
  }
  if (!gnuplotAvailable()) {
    md << "(none: gnuplot is not on PATH)\n";
    out.notes.push_back("report: gnuplot is not on PATH: no plots");
    return;
  }
  const fs::path pdir = root / "report";
  fs::create_directories(pdir);
  for (const std::string& r : d.responses) {
    StudyPlot plot{r, false, 0, ""};
    for (const StudyPlot& p : d.st.plots)
      if (p.column == r) plot = p;
    std::string why;
    const std::string png = detail::plotColumn(d.st, d.rows, plot, pdir, why, static_cast<std::size_t>(d.speed));
    if (png.empty()) {
      out.notes.push_back("report: " + why);
      continue;
    }
    out.plots.push_back(png);
    md << "![" << cell(r) << "](report/" << fs::path(png).filename().string() << ")\n\n";
  }
}

}  // namespace

StudyReport writeStudyReport(const Study& st, const std::string& dir, bool plots) {
  const fs::path root(dir);
  const ReportData d(st, root / "cases.csv");
  StudyReport out;
  std::ostringstream md;
  md << "# " << fs::path(st.path).filename().string() << "\n\n";
  const ojson doc = ojson::parse(st.scene_text);
  if (doc.contains("description") && doc["description"].is_string()) md << doc["description"].get<std::string>() << "\n\n";
  md << d.t.rows.size() << " cases";
  for (const StudyAxis& a : st.axes)
    md << "; " << axisColumn(a) << ": " << a.values.size() << " values, " << detail::unquoted(a.values.front()) << " .. "
       << detail::unquoted(a.values.back());
  md << ". Table: `cases.csv`.\n\n## Scene (case 0)\n\n";
  sceneTable(md, caseSceneText(st, 0));
  md << "\n## Structure modes kept\n\n";
  frequencyTable(md, st, out.notes);
  peaksSection(md, d);
  governingSection(md, d);
  limitsSection(md, d, out.notes);
  deckSection(md, d, root);
  if (plots) plotsSection(md, d, root, out);
  out.path = (root / "report.md").string();
  writeFileAtomic(out.path, md.str());
  return out;
}

}  // namespace flextrack
