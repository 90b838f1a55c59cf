// Study files (study.hpp, docs/studies.md): the base scene, the axes and the case scenes.

#include "flextrack/study/study.hpp"
#include "flextrack/study/study_sweep.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace flextrack {

namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

/// Largest number of cases a study may have: a guard against a step of 1e-9 by mistake.
constexpr double kMaxCases = 1e7;

std::string readText(const std::string& path, const std::string& who) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open" + (who.empty() ? std::string() : " (" + who + ")"));
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

ojson parseJson(const std::string& text, const std::string& path) {
  try {
    return ojson::parse(text);
  } catch (const ojson::exception& e) {
    int line = 0, col = 0;
    std::size_t byte = 0;
    if (const auto* pe = dynamic_cast<const ojson::parse_error*>(&e)) byte = pe->byte > 0 ? pe->byte - 1 : 0;
    lineColumn(text, byte, line, col);
    throw InputError(path, "line " + std::to_string(line) + ", column " + std::to_string(col),
                     std::string("malformed JSON: ") + e.what());
  }
}

/// x rounded to 15 significant digits (what a range's arithmetic, from + i step, cannot
/// resolve anyway: its round-off is a few units of the 16th digit).
double round15(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  return std::strtod(buf, nullptr);
}

std::string compact(const ojson& v) { return v.dump(); }

void requireKeys(const ojson& obj, const std::string& file, const std::string& where,
                 const std::vector<std::string>& allowed) {
  for (const auto& [k, v] : obj.items()) {
    bool ok = false;
    for (const std::string& a : allowed) ok = ok || a == k;
    if (ok) continue;
    // As the scene reader (JsonValue::requireKeys): the nearest valid key and all of them.
    const std::string near = nearestKey(k, allowed);
    std::string valid;
    for (const std::string& a : allowed) valid += (valid.empty() ? "\"" : ", \"") + a + "\"";
    throw InputError(file, where.empty() ? k : where + "." + k,
                     "unknown key \"" + k + "\"" +
                         (near.empty() ? std::string() : " (did you mean \"" + near + "\"?)") +
                         "; valid keys here: " + valid + " (docs/studies.md)");
  }
}

double number(const ojson& obj, const char* key, const std::string& file, const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end()) throw InputError(file, where + "." + key, "missing, expected a number");
  if (!it->is_number() || !std::isfinite(it->get<double>()))
    throw InputError(file, where + "." + key, "found " + it->dump() + ", expected a finite number");
  return it->get<double>();
}

/// axis.unit: "km/h" or "m/s", the unit of the axis's numbers (a speed key); not with merge.
void readAxisUnit(const ojson& a, const std::string& file, const std::string& where, StudyAxis& ax) {
  const ojson& u = a["unit"];
  if (!u.is_string() || (u != "km/h" && u != "m/s"))
    throw InputError(file, where + ".unit", "found " + u.dump() + ", expected \"km/h\" or \"m/s\" (the unit of a speed key)");
  if (ax.merge) throw InputError(file, where + ".unit", "not with \"merge\": give the unit inside each object");
  ax.unit = u.get<std::string>();
}

StudyAxis readAxis(const ojson& a, const std::string& file, const std::string& where) {
  if (!a.is_object()) throw InputError(file, where, "found " + a.dump() + ", expected an axis object {\"key\", ...}");
  requireKeys(a, file, where, {"key", "values", "from", "to", "step", "count", "spacing", "merge", "unit"});
  StudyAxis ax;
  ax.where = where;
  const auto k = a.find("key");
  if (k == a.end() || !k->is_string() || k->get<std::string>().empty())
    throw InputError(file, where + ".key", "missing or not a string, expected a dotted scene key such as "
                                           "\"nondimensional.alpha\"");
  ax.key = k->get<std::string>();
  if (a.contains("merge")) {
    if (!a["merge"].is_boolean()) throw InputError(file, where + ".merge", "found " + a["merge"].dump() + ", expected true or false");
    ax.merge = a["merge"].get<bool>();
    if (ax.merge && !a.contains("values"))
      throw InputError(file, where + ".merge", "a merge axis needs \"values\": a list of objects");
  }
  if (a.contains("unit")) readAxisUnit(a, file, where, ax);
  if (a.contains("values")) {
    for (const char* other : {"from", "to", "step", "count", "spacing"})
      if (a.contains(other))
        throw InputError(file, where + "." + other, "given with \"values\": give a list or a range, not both");
    const ojson& v = a["values"];
    if (!v.is_array()) throw InputError(file, where + ".values", "found " + v.dump() + ", expected a list");
    if (v.empty()) throw InputError(file, where + ".values", "found an empty list, expected at least one value");
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i].is_number() && !std::isfinite(v[i].get<double>()))
        throw InputError(file, where + ".values[" + std::to_string(i) + "]", "expected a finite number");
      if (!ax.unit.empty() && !v[i].is_number())
        throw InputError(file, where + ".values[" + std::to_string(i) + "]",
                         "found " + v[i].dump() + ", expected a number in " + ax.unit + " (the axis has \"unit\")");
      if (ax.merge && !v[i].is_object())
        throw InputError(file, where + ".values[" + std::to_string(i) + "]",
                         "found " + v[i].dump() + ", expected an object (a merge patch: \"merge\" is true)");
      ax.numeric = ax.numeric && v[i].is_number();
      ax.values.push_back(compact(v[i]));
    }
    return ax;
  }
  if (!a.contains("from"))
    throw InputError(file, where, "no values: expected \"values\": [...] or a range {\"from\", \"to\", \"step\"} "
                                  "or {\"from\", \"to\", \"count\"}");
  const double from = number(a, "from", file, where), to = number(a, "to", file, where);
  const bool has_step = a.contains("step"), has_count = a.contains("count");
  if (has_step == has_count) throw InputError(file, where, "a range needs exactly one of \"step\" and \"count\"");
  std::vector<double> xs;
  if (has_step) {
    if (a.contains("spacing")) throw InputError(file, where + ".spacing", "only used with \"count\"");
    const double h = number(a, "step", file, where);
    if (!(h > 0)) throw InputError(file, where + ".step", "found " + a["step"].dump() + ", expected a step > 0");
    if (to < from) throw InputError(file, where + ".to", "found " + a["to"].dump() + ", expected to >= from");
    // The last value is `to` when it lies on the grid to round-off (1e-9 of a step).
    const double n = std::floor((to - from) / h + 1e-9);
    if (n + 1 > kMaxCases) throw InputError(file, where + ".step", "gives more than 1e7 values");
    for (long i = 0; i <= static_cast<long>(n); ++i) xs.push_back(round15(from + i * h));
  } else {
    const ojson& c = a["count"];
    if (!c.is_number_integer() || c.get<long>() < 1)
      throw InputError(file, where + ".count", "found " + c.dump() + ", expected an integer >= 1");
    const long count = c.get<long>();
    if (count > kMaxCases) throw InputError(file, where + ".count", "found " + c.dump() + ", more than 1e7");
    std::string spacing = "linear";
    if (a.contains("spacing")) {
      if (!a["spacing"].is_string() || (a["spacing"] != "linear" && a["spacing"] != "log"))
        throw InputError(file, where + ".spacing", "found " + a["spacing"].dump() + ", expected \"linear\" or \"log\"");
      spacing = a["spacing"].get<std::string>();
    }
    if (spacing == "log" && !(from > 0 && to > 0))
      throw InputError(file, where, "log spacing needs from > 0 and to > 0");
    for (long i = 0; i < count; ++i) {
      const double f = count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(count - 1);
      double x = spacing == "log" ? from * std::pow(to / from, f) : from + f * (to - from);
      if (i == count - 1 && count > 1) x = to;
      xs.push_back(round15(x));
    }
  }
  for (double x : xs) ax.values.push_back(compact(ojson(x)));
  return ax;
}

StudyPlot readPlot(const ojson& p, const std::string& file, const std::string& where) {
  if (!p.is_object()) throw InputError(file, where, "found " + p.dump() + ", expected {\"column\", \"limit\"}");
  requireKeys(p, file, where, {"column", "limit", "limit_label"});
  StudyPlot out;
  if (!p.contains("column") || !p["column"].is_string())
    throw InputError(file, where + ".column", "missing, expected a cases.csv column name such as \"mid [m] max\"");
  out.column = p["column"].get<std::string>();
  if (p.contains("limit")) {
    out.has_limit = true;
    out.limit = number(p, "limit", file, where);
  }
  if (p.contains("limit_label")) {
    if (!p["limit_label"].is_string()) throw InputError(file, where + ".limit_label", "expected a string");
    out.limit_label = p["limit_label"].get<std::string>();
  }
  return out;
}

/// "vehicle.masses.0" -> {"vehicle", "masses", "0"}.
std::vector<std::string> splitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

bool isIndex(const std::string& s) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

/// The scene reader's spelling of a key path: "vehicle.masses.0" -> "vehicle.masses[0]".
std::string sceneSpelling(const std::string& key) {
  std::string out;
  for (const std::string& p : splitKey(key)) out += isIndex(p) ? "[" + p + "]" : (out.empty() ? "" : ".") + p;
  return out;
}

/// Set `key` in `doc` to `value`; objects missing on the way are created (the scene reader
/// then names a key it does not know). @return "" or why the path does not fit.
std::string setKey(ojson& doc, const std::string& key, const ojson& value, bool merge = false) {
  const std::vector<std::string> parts = splitKey(key);
  ojson* node = &doc;
  std::string at;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    const bool last = i + 1 == parts.size();
    if (p.empty()) return "an empty segment in the key path";
    if (node->is_array()) {
      if (!isIndex(p)) return "\"" + (at.empty() ? std::string("the scene") : at) + "\" is a list: \"" + p +
                              "\" is not an index";
      const std::size_t k = std::stoul(p);
      if (k >= node->size())
        return "index " + p + " is past the end of \"" + at + "\" (" + std::to_string(node->size()) + " entries)";
      node = &(*node)[k];
    } else if (node->is_object()) {
      if (!last && !node->contains(p)) (*node)[p] = ojson::object();
      node = &(*node)[p];
    } else {
      return "\"" + at + "\" is " + node->dump() + ", which has no key \"" + p + "\"";
    }
    at += (at.empty() ? "" : ".") + p;
    if (last) {
      if (merge) node->merge_patch(value);  // RFC 7386: keys set, null removes, the rest kept
      else *node = value;
    }
  }
  return "";
}

/// The JSON an axis sets at its key for value `i`: the value, or {"unit": value} with a unit.
ojson axisValue(const StudyAxis& a, std::size_t i) {
  const ojson v = ojson::parse(a.values[i]);
  if (a.unit.empty()) return v;
  ojson o = ojson::object();
  o[a.unit] = v;
  return o;
}

/// The base scene: "scene" is a file path (relative to the study) or an inline scene object.
/// Sets st.scene_path and st.scene_text.
ojson readBaseScene(const ojson& doc, const std::string& path, Study& st) {
  ojson scene;
  const auto sc = doc.find("scene");
  if (sc == doc.end()) throw InputError(path, "scene", "missing, expected a scene file path or an inline scene");
  if (sc->is_string()) {
    fs::path p = sc->get<std::string>();
    if (p.is_relative()) p = fs::path(path).parent_path() / p;
    st.scene_path = p.lexically_normal().string();
    st.scene_text = readText(st.scene_path, "the scene of study " + path);
    scene = parseJson(st.scene_text, st.scene_path);
  } else if (sc->is_object()) {
    st.scene_path = path;
    scene = *sc;
    st.scene_text = scene.dump(2);
  } else {
    throw InputError(path, "scene", "found " + sc->dump() + ", expected a scene file path or an inline scene object");
  }
  if (!scene.is_object()) throw InputError(st.scene_path, "", "expected a scene object at the top level");
  return scene;
}

/// "axes": each a distinct key whose path fits the base scene.
void readAxes(const ojson& doc, const std::string& path, const ojson& scene, Study& st) {
  const auto ax = doc.find("axes");
  if (ax == doc.end() || !ax->is_array() || ax->empty())
    throw InputError(path, "axes", "missing or empty, expected a list of axes [{\"key\", \"values\"}, ...]");
  for (std::size_t i = 0; i < ax->size(); ++i) {
    StudyAxis a = readAxis((*ax)[i], path, "axes[" + std::to_string(i) + "]");
    for (const StudyAxis& b : st.axes)
      if (b.key == a.key) throw InputError(path, a.where + ".key", "\"" + a.key + "\" is already swept by " + b.where);
    // The key path must fit the base scene (a typo below a number, an index past the end).
    ojson probe = scene;
    const std::string why = setKey(probe, a.key, axisValue(a, 0), a.merge);
    if (!why.empty()) throw InputError(path, a.where + ".key", "\"" + a.key + "\": " + why);
    st.axes.push_back(std::move(a));
  }
}

/// "combine" (zipped axes of equal lengths, or a grid of at most kMaxCases cases),
/// "keep_histories" and "plots".
void readStudyOptions(const ojson& doc, const std::string& path, Study& st) {
  if (auto c = doc.find("combine"); c != doc.end()) {
    if (!c->is_string() || (*c != "grid" && *c != "zip"))
      throw InputError(path, "combine", "found " + c->dump() + ", expected \"grid\" or \"zip\"");
    st.zip = *c == "zip";
  }
  if (st.zip)
    for (const StudyAxis& a : st.axes)
      if (a.values.size() != st.axes[0].values.size())
        throw InputError(path, a.where, "has " + std::to_string(a.values.size()) + " values, " + st.axes[0].where +
                                            " has " + std::to_string(st.axes[0].values.size()) +
                                            ": zipped axes need as many values each");
  if (!st.zip) {
    double n = 1;
    for (const StudyAxis& a : st.axes) n *= static_cast<double>(a.values.size());
    if (n > kMaxCases) throw InputError(path, "axes", "the grid has more than 1e7 cases");
  }
  if (auto k = doc.find("keep_histories"); k != doc.end()) {
    if (!k->is_boolean()) throw InputError(path, "keep_histories", "found " + k->dump() + ", expected true or false");
    st.keep_histories = k->get<bool>();
  }
  if (auto p = doc.find("plots"); p != doc.end()) {
    if (!p->is_array()) throw InputError(path, "plots", "found " + p->dump() + ", expected a list");
    for (std::size_t i = 0; i < p->size(); ++i)
      st.plots.push_back(readPlot((*p)[i], path, "plots[" + std::to_string(i) + "]"));
  }
}

/// The study in a canonical form (study.json of a sweep directory): what makes two studies
/// the same study.
std::string canonicalStudy(const Study& st, const ojson& scene) {
  ojson canon = ojson::object();
  canon["scene"] = scene;
  // The scene's path as an absolute path without symbolic links: the same study started as
  // /abs/dir/s.json or as s.json from /abs/dir is the same study (a relative spelling would
  // also resolve the scene's files against whatever directory --merge runs in).
  {
    std::error_code ec;
    const fs::path abs = fs::weakly_canonical(fs::absolute(st.scene_path), ec);
    canon["scene_path"] = ec ? fs::absolute(st.scene_path).lexically_normal().string() : abs.string();
  }
  canon["axes"] = ojson::array();
  for (const StudyAxis& a : st.axes) {
    ojson vals = ojson::array();
    for (const std::string& v : a.values) vals.push_back(ojson::parse(v));
    canon["axes"].push_back({{"key", a.key}, {"values", vals}});
    if (a.merge) canon["axes"].back()["merge"] = true;
    if (!a.unit.empty()) canon["axes"].back()["unit"] = a.unit;
  }
  canon["combine"] = st.zip ? "zip" : "grid";
  canon["keep_histories"] = st.keep_histories;
  canon["plots"] = ojson::array();
  for (const StudyPlot& p : st.plots) {
    ojson o = {{"column", p.column}};
    if (p.has_limit) o["limit"] = p.limit;
    if (!p.limit_label.empty()) o["limit_label"] = p.limit_label;
    canon["plots"].push_back(o);
  }
  return canon.dump(2) + "\n";
}

}  // namespace

Study parseStudy(const std::string& text, const std::string& path) {
  const ojson doc = parseJson(text, path);
  if (!doc.is_object()) throw InputError(path, "", "expected a JSON object at the top level");
  requireKeys(doc, path, "", {"description", "scene", "axes", "combine", "keep_histories", "plots"});
  Study st;
  st.path = path;
  const ojson scene = readBaseScene(doc, path, st);
  readAxes(doc, path, scene, st);
  readStudyOptions(doc, path, st);
  st.canonical = canonicalStudy(st, scene);
  st.structures = std::make_shared<StructureCache>();
  return st;
}

Study loadSweepStudy(const std::string& dir) {
  const std::string path = (fs::path(dir) / "study.json").string();
  if (!fs::exists(path)) throw InputError(path, "", "missing: " + dir + " is not a flextrack sweep directory");
  const std::string text = readText(path, "");
  const ojson doc = parseJson(text, path);
  Study st;
  try {
    st.path = path;
    st.scene_path = doc.at("scene_path").get<std::string>();
    st.scene_text = doc.at("scene").dump(2);
    for (std::size_t i = 0; i < doc.at("axes").size(); ++i) {
      const ojson& a = doc["axes"][i];
      StudyAxis ax;
      ax.key = a.at("key").get<std::string>();
      ax.where = "axes[" + std::to_string(i) + "]";
      ax.merge = a.value("merge", false);
      ax.unit = a.value("unit", std::string());
      for (const ojson& v : a.at("values")) {
        ax.values.push_back(compact(v));
        ax.numeric = ax.numeric && v.is_number();
      }
      st.axes.push_back(ax);
    }
    st.zip = doc.at("combine") == "zip";
    st.keep_histories = doc.at("keep_histories").get<bool>();
    for (const ojson& p : doc.at("plots")) {
      StudyPlot sp;
      sp.column = p.at("column").get<std::string>();
      if (p.contains("limit")) sp.has_limit = true, sp.limit = p["limit"].get<double>();
      if (p.contains("limit_label")) sp.limit_label = p["limit_label"].get<std::string>();
      st.plots.push_back(sp);
    }
  } catch (const ojson::exception& e) {
    throw InputError(path, "", std::string("not a study written by flextrack sweep: ") + e.what());
  }
  st.canonical = text;
  st.structures = std::make_shared<StructureCache>();
  return st;
}

Study loadStudy(const std::string& path) { return parseStudy(readText(path, ""), path); }

bool sameCases(const std::string& a, const std::string& b) {
  if (a == b) return true;
  try {
    ojson ja = ojson::parse(a), jb = ojson::parse(b);
    ja.erase("plots");
    jb.erase("plots");
    return ja == jb;
  } catch (const ojson::exception&) {
    return false;  // a study.json that is not JSON is not this study
  }
}

std::string axisColumn(const StudyAxis& a) { return a.unit.empty() ? a.key : a.key + " [" + a.unit + "]"; }

std::size_t caseCount(const Study& st) {
  if (st.axes.empty()) return 0;
  if (st.zip) return st.axes[0].values.size();
  std::size_t n = 1;
  for (const StudyAxis& a : st.axes) n *= a.values.size();
  return n;
}

std::vector<std::size_t> caseValueIndices(const Study& st, std::size_t index) {
  std::vector<std::size_t> out(st.axes.size());
  if (st.zip) {
    for (std::size_t& v : out) v = index;
    return out;
  }
  for (std::size_t k = st.axes.size(); k-- > 0;) {
    out[k] = index % st.axes[k].values.size();
    index /= st.axes[k].values.size();
  }
  return out;
}

std::string caseLabel(const Study& st, std::size_t index) {
  const std::vector<std::size_t> vi = caseValueIndices(st, index);
  std::string s = "case " + std::to_string(index) + " (";
  for (std::size_t k = 0; k < st.axes.size(); ++k)
    s += (k ? ", " : "") + st.axes[k].key + " = " + st.axes[k].values[vi[k]] +
         (st.axes[k].unit.empty() ? "" : " " + st.axes[k].unit);
  return s + ")";
}

std::string caseSceneText(const Study& st, std::size_t index) {
  ojson doc = ojson::parse(st.scene_text);
  const std::vector<std::size_t> vi = caseValueIndices(st, index);
  for (std::size_t k = 0; k < st.axes.size(); ++k) {
    const StudyAxis& a = st.axes[k];
    const std::string why = setKey(doc, a.key, axisValue(a, vi[k]), a.merge);
    if (!why.empty())
      throw InputError(st.path, a.where + ".key", "\"" + a.key + "\" = " + a.values[vi[k]] + " in " +
                                                      caseLabel(st, index) + ": " + why);
  }
  return doc.dump(2);
}

Scene caseScene(const Study& st, std::size_t index) {
  const std::string text = caseSceneText(st, index);
  try {
    return parseScene(text, st.scene_path, st.structures.get());
  } catch (const InputError& e) {
    // Name the axis whose key the scene reader refused, when the error is at or below it.
    const std::vector<std::size_t> vi = caseValueIndices(st, index);
    for (std::size_t k = 0; k < st.axes.size(); ++k) {
      const std::string sp = sceneSpelling(st.axes[k].key);
      const std::string& loc = e.location();
      if (!loc.empty() && (loc.rfind(sp, 0) == 0 || sp.rfind(loc, 0) == 0))
        throw InputError(st.path, st.axes[k].where,
                         "key \"" + st.axes[k].key + "\", value " + st.axes[k].values[vi[k]] + ", " +
                             caseLabel(st, index) + ": the scene reader says: " + e.what());
    }
    throw InputError(st.path, "axes", caseLabel(st, index) + ": the scene reader says: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(st.path, "axes", caseLabel(st, index) + ": " + e.what());
  }
}

}  // namespace flextrack
