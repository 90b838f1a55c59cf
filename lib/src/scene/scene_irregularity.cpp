// The scene's "track": {"irregularity": ...} section (docs/scene-format.md, "track"): rail
// profiles r(sigma) as a table (inline or a CSV file), harmonics, or a random profile of a PSD.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include "flextrack/common/errors.hpp"
#include "flextrack/track/irregularity.hpp"
#include "scene/scene_readers.hpp"

namespace flextrack::detail {
namespace {

// A two-column text table "sigma, r" (comma, semicolon, tab or space separated); lines that
// are empty or start with '#' are skipped, and so is a first line that is not numeric (a
// header). Errors name the file and the line.
void readProfileFile(const std::string& path, std::vector<double>& sigma, std::vector<double>& r) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the profile table");
  std::string line;
  int n = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++n;
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t' || c == '\r') c = ' ';
    std::size_t p = line.find_first_not_of(' ');
    if (p == std::string::npos || line[p] == '#') continue;
    std::istringstream is(line);
    double a = 0, b = 0;
    std::string rest;
    const bool ok = static_cast<bool>(is >> a >> b) && !(is >> rest);
    if (!ok && first && !(std::isdigit(static_cast<unsigned char>(line[p])) || line[p] == '-' || line[p] == '+' || line[p] == '.')) {
      first = false;  // a header line
      continue;
    }
    first = false;
    if (!ok) throw InputError(path, "line " + std::to_string(n), "found \"" + line + "\", expected two numbers: sigma [m], r [m]");
    if (!std::isfinite(a) || !std::isfinite(b)) throw InputError(path, "line " + std::to_string(n), "found a non-finite value");
    if (!sigma.empty() && !(a > sigma.back()))
      throw InputError(path, "line " + std::to_string(n),
                       "found sigma = " + fmt(a) + " m after " + fmt(sigma.back()) +
                           " m, expected strictly increasing rail coordinates");
    sigma.push_back(a);
    r.push_back(b);
  }
  if (sigma.size() < 3)
    throw InputError(path, "", "found " + std::to_string(sigma.size()) + " rows, expected at least 3 (sigma, r) rows");
}

SpectrumKind readSpectrum(const JsonValue& v, bool lateral) {
  const std::string k = v.choice({"iso8608", "german_low", "german_high"});
  if (k == "iso8608") return SpectrumKind::Iso8608;
  if (k == "german_low") return lateral ? SpectrumKind::GermanLowLateral : SpectrumKind::GermanLow;
  return lateral ? SpectrumKind::GermanHighLateral : SpectrumKind::GermanHigh;
}

// A "table" profile: sigma and r given, or from a file; it must cover [lo, hi].
std::shared_ptr<const RailProfile> readTableProfile(const std::string& scene_path, const JsonValue& v, double lo,
                                                    double hi) {
  v.requireKeys({"type", "sigma", "r", "file", "interpolation"});
  // "spline" (default): the natural cubic spline, C2. "linear": piecewise linear, its kinks
  // are switch points of the run (docs/theory.md, "Switch points: the velocity jump").
  const TableInterpolation interp = v.has("interpolation") && v.at("interpolation").choice({"spline", "linear"}) == "linear"
                                        ? TableInterpolation::Linear
                                        : TableInterpolation::Spline;
  std::vector<double> sigma, r;
  std::string where;
  if (v.has("file")) {
    if (v.has("sigma") || v.has("r")) v.at("file").failMessage("give either \"file\" or \"sigma\" and \"r\", not both");
    const std::string path = resolvePath(scene_path, v.at("file"));
    readProfileFile(path, sigma, r);
    where = "file";
  } else {
    const JsonValue sv = v.at("sigma", "rail coordinates [m], strictly increasing (or \"file\")");
    const std::vector<JsonValue> items = sv.array(3);
    for (std::size_t i = 0; i < items.size(); ++i) {
      sigma.push_back(items[i].number());
      if (i > 0 && !(sigma[i] > sigma[i - 1]))
        items[i].fail("a rail coordinate greater than the previous one, " + fmt(sigma[i - 1]) +
                      " m (the table must be strictly increasing in sigma)");
    }
    const JsonValue rv = v.at("r", "profile offsets [m], one per sigma");
    const std::vector<JsonValue> ri = rv.array();
    if (ri.size() != sigma.size()) rv.fail(std::to_string(sigma.size()) + " offsets (one per sigma)");
    for (const JsonValue& x : ri) r.push_back(x.number());
    where = "sigma";
  }
  auto p = wrap(v, [&] { return std::make_shared<const RailProfile>(RailProfile::table(sigma, r, interp)); });
  if (lo < p->sigmaMin() || hi > p->sigmaMax())
    v.at(where).failMessage("the table covers sigma = " + fmt(p->sigmaMin()) + " .. " + fmt(p->sigmaMax()) +
                            " m, but the wheels on this rail run over sigma = " + fmt(lo) + " .. " + fmt(hi) +
                            " m during the run: the profile is shorter than the run");
  return p;
}

// A "harmonics" profile: a sum of sines.
std::shared_ptr<const RailProfile> readHarmonicsProfile(const JsonValue& v) {
  v.requireKeys({"type", "components"});
  std::vector<Harmonic> h;
  for (const JsonValue& c : v.at("components", "[{\"amplitude\", \"wavelength\", \"phase\"}, ...]").array(1)) {
    c.requireKeys({"amplitude", "wavelength", "phase"});
    Harmonic x;
    x.amplitude = c.at("amplitude", "amplitude [m]").number();
    x.wavelength = c.at("wavelength", "wavelength > 0 [m]").positive();
    x.phase = c.number("phase", 0.0);
    h.push_back(x);
  }
  return wrap(v, [&] { return std::make_shared<const RailProfile>(RailProfile::harmonics(h)); });
}

// A "psd" profile: generated from a spectrum over [lo, hi] (or over its given length).
std::shared_ptr<const RailProfile> readPsdProfile(const JsonValue& v, bool lateral, double lo, double hi) {
  v.requireKeys({"type", "spectrum", "class", "wavelength_min", "wavelength_max", "seed", "length"});
  PsdSpec ps;
  ps.kind = readSpectrum(v.at("spectrum", "\"iso8608\", \"german_low\" or \"german_high\""), lateral);
  if (ps.kind == SpectrumKind::Iso8608) {
    const std::string c = v.at("class", "an ISO 8608 class \"A\" .. \"H\"").choice({"A", "B", "C", "D", "E", "F", "G", "H"});
    ps.iso_class = c[0] - 'A';
    // ISO 8608's spatial-frequency band 0.011 .. 2.83 cycles/m.
    ps.wavelength_min = v.has("wavelength_min") ? v.at("wavelength_min").positive() : 1 / 2.83;
    ps.wavelength_max = v.has("wavelength_max") ? v.at("wavelength_max").positive() : 1 / 0.011;
  } else {
    if (v.has("class")) v.at("class").failMessage("\"class\" is for the iso8608 spectrum");
    ps.wavelength_min = v.positive("wavelength_min");
    ps.wavelength_max = v.positive("wavelength_max");
  }
  if (!(ps.wavelength_max > ps.wavelength_min))
    v.at(v.has("wavelength_max") ? "wavelength_max" : "wavelength_min")
        .fail("wavelength_max > wavelength_min = " + fmt(ps.wavelength_min) + " m");
  if (v.has("seed")) {
    const JsonValue s = v.at("seed");
    if (!s.json().is_number_unsigned()) s.fail("a non-negative integer seed");
    ps.seed = s.json().get<std::uint64_t>();
  }
  // Phases referred to sigma = 0 (the rail's first node); the period is `length` if given (the
  // same profile for runs of any extent: a sweep over speeds), else the run's range + 2 m.
  ps.sigma_start = 0.0;
  const double need = hi - lo;
  if (v.has("length")) {
    ps.length = v.at("length").positive();
    if (need > ps.length && need > 10 * ps.wavelength_max)
      v.at("length").failMessage("the random profile repeats after " + fmt(std::max(ps.length, 10 * ps.wavelength_max)) +
                                 " m, but the wheels on this rail run over sigma = " + fmt(lo) + " .. " + fmt(hi) +
                                 " m during the run: the profile is shorter than the run");
  } else {
    ps.length = need + 2.0;
  }
  return wrap(v, [&] { return std::make_shared<const RailProfile>(generatePsdProfile(ps).profile); });
}

// One profile. [lo, hi]: the rail coordinates the wheels on this rail visit during the run.
std::shared_ptr<const RailProfile> readProfile(const std::string& scene_path, const JsonValue& v, bool lateral,
                                               double lo, double hi) {
  const std::string type = v.at("type", "\"table\", \"harmonics\" or \"psd\"").choice({"table", "harmonics", "psd"});
  if (type == "table") return readTableProfile(scene_path, v, lo, hi);
  if (type == "harmonics") return readHarmonicsProfile(v);
  return readPsdProfile(v, lateral, lo, hi);
}

RailIrregularity readRail(const std::string& scene_path, const JsonValue& v, int dim, double lo, double hi) {
  RailIrregularity ri;
  if (v.has("type")) {  // shorthand: one vertical profile
    ri.vertical = readProfile(scene_path, v, false, lo, hi);
    return ri;
  }
  v.requireKeys({"vertical", "lateral"});
  if (!v.has("vertical") && !v.has("lateral")) v.fail("an object with \"vertical\" and/or \"lateral\" profiles (or a profile with \"type\")");
  if (auto x = v.find("vertical")) ri.vertical = readProfile(scene_path, *x, false, lo, hi);
  if (auto x = v.find("lateral")) {
    if (dim != 3) x->failMessage("a planar (dim 2) model has no lateral direction: give \"vertical\" only");
    ri.lateral = readProfile(scene_path, *x, true, lo, hi);
  }
  return ri;
}

}  // namespace

std::shared_ptr<const TrackIrregularity> readTrackIrregularity(const std::string& scene_path, const JsonValue& track,
                                                               int dim, const std::vector<double>& sigma_lo,
                                                               const std::vector<double>& sigma_hi) {
  track.requireKeys({"irregularity", "normal"});  // "normal": scene_track_normal.cpp
  const std::optional<JsonValue> iv = track.find("irregularity");
  if (!iv) return nullptr;
  const int nr = static_cast<int>(sigma_lo.size());
  auto ti = std::make_shared<TrackIrregularity>();
  if (iv->has("rails")) {
    iv->requireKeys({"rails"});
    const JsonValue rv = iv->at("rails");
    const std::vector<JsonValue> items = rv.array();
    if (static_cast<int>(items.size()) != nr) rv.fail(std::to_string(nr) + " entries (one per rail; {} for a straight rail)");
    for (int r = 0; r < nr; ++r) {
      if (items[r].json().is_object() && items[r].json().empty()) {
        ti->rails.emplace_back();
        continue;
      }
      ti->rails.push_back(readRail(scene_path, items[r], dim, sigma_lo[r], sigma_hi[r]));
    }
  } else {
    // The same profile on every rail: read once over the rail coordinates of all wheels.
    double lo = sigma_lo[0], hi = sigma_hi[0];
    for (int r = 1; r < nr; ++r) lo = std::min(lo, sigma_lo[r]), hi = std::max(hi, sigma_hi[r]);
    ti->rails.assign(nr, readRail(scene_path, *iv, dim, lo, hi));
  }
  return ti;
}

}  // namespace flextrack::detail
