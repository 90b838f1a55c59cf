// Validation matrix (docs/validation/README.md): the reduced model (m1 = 2, 4, 8, 16, 32 and all
// modes) against the Simbody full-order Lagrange-multiplier model and the GSL series, error
// against run time, and convergence. Writes DIR/matrix.md and the CSV and PNG files it refers to.
//
// Usage: validate [--quick | --full] [--root SOURCE_TREE] [--out DIR] [--only TEXT] [--part K/N]
//   --part K/N: only the cases i with i mod N = K (tools/validate.sh --jobs N runs N of them)
// Exit status 0 when every run completed and the checks stated in the report hold, else 1.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "harness/cases.hpp"
#include "harness/metrics.hpp"
#include "harness/report.hpp"
#include "validate_settings.hpp"

namespace h = flextrack::validation::harness;
namespace fv = flextrack::validation;
using h::num;

namespace {

using flextrack::validation::matrix::parse;
using flextrack::validation::matrix::Settings;

// Worst errors of a run against a reference on the same samples.
struct Errors {
  double defl = 0;   // max over probes of max_t |x - ref| / max_t |ref|
  double peak = 0;   // signed peak error of the probe with the largest |peak error|
  double force = 0;  // max over wheels of max over on-span samples |F - F_ref| / scale_k
};

Errors compare(const h::Prepared& p, const h::History& x, const h::History& ref, double margin) {
  Errors e;
  for (Eigen::Index j = 0; j < ref.probes.cols(); ++j) {
    const h::HistoryError he = h::historyError(x.probes.col(j), ref.probes.col(j));
    e.defl = std::max(e.defl, he.max_rel);
    if (std::abs(he.peak_rel) > std::abs(e.peak)) e.peak = he.peak_rel;
  }
  const auto mask = h::wheelOnSpan(p, margin);
  for (Eigen::Index k = 0; k < ref.loads.cols(); ++k) {
    // Scale: the static wheel weight (example 1) or the largest reference force (example 2).
    double scale = p.wheel_weight[k];
    if (!(scale > 0))
      for (Eigen::Index i = 0; i < ref.loads.rows(); ++i)
        if (mask[k][i]) scale = std::max(scale, std::abs(ref.loads(i, k)));
    if (scale > 0) e.force = std::max(e.force, h::maskedMaxError(x.loads.col(k), ref.loads.col(k), mask[k], scale));
  }
  return e;
}

struct TimingRow {
  std::string method, setting;
  double seconds = 0, error = 0;
  int kind = 0;  // 0 reduced (generalized-alpha), 1 Simbody, 2 series, 3 reduced rk8pd, 4 reduced Gauss (for the plot)
  bool reduced() const { return kind == 0 || kind == 3 || kind == 4; }
  int m1 = 0;
};

using h::timed;

struct CaseSummary {
  std::string name;
  bool simbody_ok = false;
  std::map<int, Errors> vs_full, vs_series;  // by m1 (-1 = all)
  double rate = 0;
  std::vector<TimingRow> timing;
  std::string notes;
  std::string check;  // the all-modes-vs-Simbody check, as reported
};

std::string m1Name(int m1, int all) { return m1 < 0 ? "all (" + std::to_string(all) + ")" : std::to_string(m1); }

// The matrix-wide tables, filled case by case.
struct Tables {
  h::Table acc, conv, timing, rates, sizes;
  std::string conv_m1_csv = "case,m1,error\n";
  explicit Tables(const Settings& S)
      : acc{{"case", "m1", "defl. err vs full", "peak err vs full", "force err vs full", "defl. err vs series",
             "peak err vs series", "force err vs series"}},
        conv{{"case", "gen-alpha steps", "dt [s]", "vs Simbody acc " + num(S.simbody_acc.back()),
              "vs Simbody acc " + num(S.simbody_ref), "gen-alpha self-diff (vs finest)"}},
        timing{{"case", "method", "setting", "median CPU [s]", "defl. err vs Simbody ref"}},
        rates{{"case", "rate p (err ~ m1^-p, vs full)", "all-modes floor"}},
        sizes{{"case", "structure FE DOFs", "Simbody bodies", "coordinates", "constraints (multipliers)",
               "steps at the reference accuracy", "CPU [s]"}} {}
};

// One case being run: the prepared scene and what its phases share.
struct CaseRun {
  const Settings& S;
  const h::Case& c;
  const h::Prepared p;
  const double span;     // run time [s]
  const int scene_steps;  // the scene's generalized-alpha steps over the run
  std::vector<int> m1s;   // the m1 of the accuracy table (-1 = all modes)
  Eigen::VectorXd q0;     // example 2: the independent initial mode of the Simbody run
  double tip0 = 0;        // example 2: the reduced run's initial left-tip value

  CaseRun(const Settings& s, const h::Case& cs)
      : S(s), c(cs), p(h::prepare(cs, s.root)), span(p.scene.run.t_end - p.scene.run.t_start),
        scene_steps(static_cast<int>(std::lround(span / p.scene.run.integrator.dt))) {
    // Example 2: m1 counts the 3 rigid-body modes and the initial state is the first flexible
    // mode, so m1 >= 4.
    for (int m : S.m1)
      if (c.example == 1 || m >= 4) m1s.push_back(m);
    m1s.push_back(-1);
  }
  flextrack::IntegratorOptions ga(int steps) const {
    flextrack::IntegratorOptions io = p.scene.run.integrator;
    io.kind = flextrack::IntegratorKind::GeneralizedAlpha;
    io.dt = span / steps;
    return io;
  }
  fv::FullOrderOptions sim(double a) const {
    fv::FullOrderOptions o;
    o.accuracy = a;
    o.integrator = S.simbody_integrator;
    return o;
  }
  Errors cmp(const h::History& x, const h::History& ref) const { return compare(p, x, ref, S.force_margin); }
};

// Reduced runs at the scene's step (the accuracy table) for every m1.
std::map<int, h::History> reducedRuns(const CaseRun& cr, CaseSummary& cs, bool& pass) {
  std::map<int, h::History> red;
  for (int m : cr.m1s) red[m] = h::runReduced(cr.p, m < 0 ? cr.p.dofs : m, cr.ga(cr.scene_steps));
  for (auto& [m, r] : red)
    if (!r.ok) { pass = false; cs.notes += "reduced m1=" + std::to_string(m) + " failed: " + r.message + ". "; }
  return red;
}

// Example 2: the library starts the truss in its first flexible mode with the largest translation
// +amplitude; the independent mode computed here takes the sign the reduced run has at the left tip.
void trussInitialState(CaseRun& cr, const h::History& all_modes, CaseSummary& cs, bool& pass) {
  if (cr.c.example != 2) return;
  const h::Prepared& p = cr.p;
  cr.tip0 = all_modes.probes(0, 0);
  const int tip = p.probe_dofs[0];
  cr.q0 = h::firstFlexibleMode(p.scene.model.structure, p.scene.run.initial.amplitude, tip, cr.tip0 >= 0 ? 1 : -1);
  if (std::abs(cr.q0[tip] - cr.tip0) > 1e-9 * std::abs(cr.tip0)) {
    pass = false;
    cs.notes += "initial tip " + num(cr.q0[tip]) + " (dense eigen) vs " + num(cr.tip0) + " (library). ";
  }
}

// Accuracy table and the rate in m1.
void accuracyRows(const CaseRun& cr, const std::map<int, h::History>& red, const h::History& ref,
                  const h::History& ser, CaseSummary& cs, Tables& T) {
  std::vector<double> ms, es;
  for (int m : cr.m1s) {
    const h::History& r = red.at(m);
    Errors ef, es_;
    if (ref.ok && r.ok) ef = cr.cmp(r, ref);
    if (r.ok) es_ = cr.cmp(r, ser);
    cs.vs_full[m] = ef;
    cs.vs_series[m] = es_;
    T.acc.add({cr.c.name, m1Name(m, cr.p.dofs), num(ef.defl), num(ef.peak), num(ef.force), num(es_.defl), num(es_.peak),
               num(es_.force)});
    if (m > 0) {
      ms.push_back(m);
      es.push_back(ef.defl);
      T.conv_m1_csv += cr.c.name + "," + std::to_string(m) + "," + num(ef.defl, 6) + "\n";
    }
  }
  const double floor = 2 * cs.vs_full[-1].defl;
  cs.rate = h::logLogRate(ms, es, floor);
  T.rates.add({cr.c.name, num(cs.rate), num(cs.vs_full[-1].defl)});
}

// History plot data: tau, probe 0 and wheel-0 load of reduced m1 = 2, 8, all, Simbody, series.
void writeHistoryPlot(const CaseRun& cr, const std::map<int, h::History>& red, const h::History& ref,
                      const h::History& ser) {
  const h::Prepared& p = cr.p;
  const std::string& name = cr.c.name;
  const Eigen::VectorXd tau = p.times * (p.speed / p.length);
  std::vector<std::string> names = {"tau"};
  std::vector<Eigen::VectorXd> cols = {tau};
  auto add = [&](const std::string& n, const h::History& x) {
    if (x.probes.rows() != tau.size()) return;
    names.push_back(n + "_" + p.probe_names[0] + " [m]");
    cols.push_back(x.probes.col(0));
    names.push_back(n + "_load0 [N]");
    cols.push_back(x.loads.col(0));
  };
  // The run of an m1 (an empty history, which adds no column, for an m1 not run).
  const h::History none;
  auto run = [&](int m) -> const h::History& {
    const auto it = red.find(m);
    return it == red.end() ? none : it->second;
  };
  if (red.count(2)) add("reduced_m1=2", run(2));
  else add("reduced_m1=4", run(4));
  add("reduced_m1=8", run(8));
  add("reduced_all", run(-1));
  add("simbody", ref);
  add(cr.c.example == 1 ? "series" : "series_equivalent_beam", ser);
  h::writeColumns(cr.S.out + "/history_" + name + ".csv", names, cols);
  std::string plot = "set multiplot layout 2,1 title '" + name + "'\nset xlabel 'tau = v t / l'\nset ylabel '" +
                     p.probe_names[0] + " Uy [m] (" + (cr.c.example == 2 ? "total, rigid-body motion included" : "vehicle loads only") +
                     ")'\nset key outside right\nplot";
  const int nc = static_cast<int>(names.size());
  for (int j = 1; j < nc; j += 2) plot += std::string(j > 1 ? "," : "") + " 'history_" + name + ".csv' u 1:" + std::to_string(j + 1) + " w l";
  plot += "\nset ylabel 'wheel 0 load [N]'\nplot";
  for (int j = 2; j < nc; j += 2) plot += std::string(j > 2 ? "," : "") + " 'history_" + name + ".csv' u 1:" + std::to_string(j + 1) + " w l";
  plot += "\nunset multiplot\n";
  h::gnuplot(cr.S.out, "history_" + name, plot);
}

// Convergence of the all-modes model against Simbody with the step and the tolerance, and the
// check of the all-modes run against Simbody. Returns the Simbody run at the loosest accuracy.
h::History convergenceRows(const CaseRun& cr, const h::History& all_modes, const h::History& ref,
                           CaseSummary& cs, Tables& T, bool& pass) {
  const Settings& S = cr.S;
  const h::History sim_loose = h::runSimbody(cr.p, cr.sim(S.simbody_acc.back()), cr.q0);
  const h::History finest = h::runReduced(cr.p, cr.p.dofs, cr.ga(S.conv_steps.back()));
  for (int st : S.conv_steps) {
    const h::History r = st == S.conv_steps.back() ? finest : h::runReduced(cr.p, cr.p.dofs, cr.ga(st));
    const double d_loose = sim_loose.ok ? cr.cmp(r, sim_loose).defl : NAN;
    T.conv.add({cr.c.name, std::to_string(st), num(cr.span / st), num(d_loose), num(cr.cmp(r, ref).defl),
                num(cr.cmp(r, finest).defl)});
  }
  const double sim_diff = sim_loose.ok ? cr.cmp(sim_loose, ref).defl : NAN;
  if (sim_loose.ok)
    T.conv.add({cr.c.name, "Simbody acc " + num(S.simbody_acc.back()) + " vs " + num(S.simbody_ref), "", "",
                num(sim_diff), ""});
  // Check: all modes at the scene's step agree with Simbody to the integration errors.
  // Generalized-alpha is second order, so its error at step h is estimated from the
  // difference to the finest run (step h / r) as d r^2 / (r^2 - 1) (Richardson); Simbody's
  // own error is at most its change between the loose accuracy and the reference. The
  // factor 1.5 covers the estimate's own error (the order is reached only asymptotically).
  const int fine = S.conv_steps.back();
  if (cr.scene_steps < fine && sim_loose.ok) {
    const double r = static_cast<double>(fine) / cr.scene_steps;
    const double est = cr.cmp(all_modes, finest).defl * r * r / (r * r - 1) + sim_diff;
    const double got = cs.vs_full[-1].defl;
    cs.check = "all modes vs Simbody " + num(got) + ", integration-error estimate " + num(est) +
               (got <= 1.5 * est ? " (within 1.5x: pass)" : " (MORE than 1.5x: FAIL)");
    if (!(got <= 1.5 * est)) {
      pass = false;
      cs.notes += "all-modes model differs from Simbody by " + num(got) + ", more than 1.5 x the integration-error estimate " + num(est) + ". ";
    }
  }
  return sim_loose;
}

// Timing rows of the reduced model with generalized-alpha, every m1 and step count.
void gaTimingRows(const CaseRun& cr, const h::History& ref, CaseSummary& cs) {
  for (int m : cr.m1s)
    for (int st : cr.S.steps) {
      const h::History r = timed(cr.S.repeats, [&] { return h::runReduced(cr.p, m < 0 ? cr.p.dofs : m, cr.ga(st)); });
      if (!r.ok) continue;
      cs.timing.push_back({"reduced", "m1=" + m1Name(m, cr.p.dofs) + " steps=" + std::to_string(st), r.seconds,
                           cr.cmp(r, ref).defl, 0, m});
    }
}

// The same reduced model with the high-order adaptive integrator (restarted at every switch
// point like generalized-alpha): rows of kind 3, which the equal-error speed-up tables consider
// with the generalized-alpha ones.
void rk8pdTimingRows(const CaseRun& cr, const h::History& ref, CaseSummary& cs) {
  const Settings& S = cr.S;
  const h::Prepared& p = cr.p;
  for (int m : S.rk8pd_m1)
    for (double tol : S.rk8pd_tol) {
      if (m > p.dofs) continue;
      flextrack::IntegratorOptions io = p.scene.run.integrator;
      io.kind = flextrack::IntegratorKind::RungeKutta8;
      io.rtol = io.atol = tol;
      io.dt = cr.span / cr.scene_steps;  // first trial step
      const int n = m < 0 ? p.dofs : m;
      const double step_limit = S.rk8pd_work / (static_cast<double>(n) * n * n);
      const h::History r = timed(S.repeats, [&] { return h::runReduced(p, n, io, step_limit); });
      if (!r.ok) {
        cs.notes += "rk8pd m1=" + m1Name(m, p.dofs) + " tol=" + num(tol) + " not run: " + r.message + ". ";
        // The guard's estimate does not depend on the tolerance: no other tolerance of this m1.
        if (r.message.find("stability limit") != std::string::npos) break;
        continue;
      }
      cs.timing.push_back({"reduced rk8pd", "rk8pd m1=" + m1Name(m, p.dofs) + " tol=" + num(tol) + " (" +
                               std::to_string(r.steps) + " steps)", r.seconds, cr.cmp(r, ref).defl, 3, m});
    }
}

// All modes with the Gauss-Legendre collocation integrator (fixed step, implicit): kind 4.
void gaussTimingRows(const CaseRun& cr, const h::History& ref, CaseSummary& cs, bool& pass) {
  const Settings& S = cr.S;
  for (int st : S.gauss_steps) {
    if (cr.c.example == 2 && !S.gauss_example2) break;
    flextrack::IntegratorOptions io = cr.p.scene.run.integrator;
    io.kind = flextrack::IntegratorKind::Gauss;
    io.stages = S.gauss_stages;
    io.dt = cr.span / st;
    const std::string name = "gauss" + std::to_string(2 * S.gauss_stages);
    const h::History r = timed(S.repeats, [&] { return h::runReduced(cr.p, cr.p.dofs, io); });
    if (!r.ok) {
      pass = false;
      cs.notes += name + " steps=" + std::to_string(st) + " failed: " + r.message + ". ";
      continue;
    }
    cs.timing.push_back({"reduced " + name, name + " m1=" + m1Name(-1, cr.p.dofs) + " steps=" + std::to_string(st) +
                             " (" + std::to_string(r.steps) + " steps)", r.seconds, cr.cmp(r, ref).defl, 4, -1});
  }
}

// Simbody at each timing accuracy and its reference (kind 1), the series (kind 2, example 1).
void referenceTimingRows(const CaseRun& cr, const h::History& ref, const h::History& sim_loose, CaseSummary& cs) {
  const Settings& S = cr.S;
  const int sim_repeats = S.simbody_repeats;
  for (double a : S.simbody_acc) {
    // One repeat: the convergence run at this accuracy is that repeat (no second run).
    const h::History r = sim_repeats == 1 && a == S.simbody_acc.back() && sim_loose.t.size() > 0
                             ? sim_loose
                             : timed(sim_repeats, [&] { return h::runSimbody(cr.p, cr.sim(a), cr.q0); });
    if (!r.ok) { cs.notes += "Simbody acc " + num(a) + " failed: " + r.message + ". "; continue; }
    cs.timing.push_back({"Simbody", "accuracy=" + num(a), r.seconds, cr.cmp(r, ref).defl, 1, 0});
  }
  cs.timing.push_back({"Simbody", "accuracy=" + num(S.simbody_ref) + " (reference)", ref.seconds, 0, 1, 0});
  if (cr.c.example == 1)
    for (int n : S.series_n) {
      const h::History r = timed(S.repeats, [&] { return h::runSeries(cr.p, n); });
      cs.timing.push_back({"series", "N=" + std::to_string(n), r.seconds, cr.cmp(r, ref).defl, 2, 0});
    }
}

// The case's timing rows into the table, its CSV file and its error-against-run-time plot.
void writeTiming(const CaseRun& cr, const CaseSummary& cs, Tables& T) {
  const std::string& name = cr.c.name;
  std::string csv = "kind,seconds,error,method,setting\n";
  for (const TimingRow& t : cs.timing) {
    T.timing.add({name, t.method, t.setting, num(t.seconds), num(t.error)});
    csv += std::to_string(t.kind) + "," + num(t.seconds, 6) + "," + num(std::max(t.error, 1e-16), 6) + "," + t.method + "," + t.setting + "\n";
  }
  h::writeText(cr.S.out + "/timing_" + name + ".csv", csv);
  h::gnuplot(cr.S.out, "timing_" + name,
             "set logscale xy\nset xlabel 'median CPU time [s]'\nset ylabel 'max deflection error / peak (vs Simbody acc " +
                 num(cr.S.simbody_ref) + ")'\nset title 'error against run time: " + name + "'\nset key top right\n"
                 "f='timing_" + name + ".csv'\n"
                 "plot f u ($1==0?$2:1/0):3 t 'reduced (m1, gen-alpha steps)' w p pt 7, "
                 "f u ($1==3?$2:1/0):3 t 'reduced (m1, rk8pd tolerance)' w p pt 13 ps 1.5, "
                 "f u ($1==4?$2:1/0):3 t 'reduced (all modes, Gauss collocation steps)' w p pt 11 ps 1.5, "
                 "f u ($1==1?$2:1/0):3 t 'Simbody full order (accuracy)' w p pt 5 ps 1.5, "
                 "f u ($1==2?$2:1/0):3 t 'series (N modes)' w p pt 9 ps 1.5\n");
}

// One case: every run, its rows in the tables, its history and timing files.
CaseSummary runCase(const Settings& S, const h::Case& c, Tables& T, bool& pass) {
  std::fprintf(stderr, "validate: %s\n", c.name.c_str());
  CaseSummary cs;
  cs.name = c.name;
  CaseRun cr(S, c);
  const std::map<int, h::History> red = reducedRuns(cr, cs, pass);
  trussInitialState(cr, red.at(-1), cs, pass);
  const h::History ref = h::runSimbody(cr.p, cr.sim(S.simbody_ref), cr.q0);
  cs.simbody_ok = ref.ok;
  T.sizes.add({c.name, std::to_string(cr.p.dofs), std::to_string(ref.bodies), std::to_string(ref.coordinates),
               std::to_string(ref.constraints), std::to_string(ref.steps), num(ref.seconds)});
  if (!ref.ok) { pass = false; cs.notes += "Simbody reference failed: " + ref.message + ". "; }
  const h::History ser = h::runSeries(cr.p, c.example == 1 ? S.series_ref : 32, cr.tip0);
  accuracyRows(cr, red, ref, ser, cs, T);
  writeHistoryPlot(cr, red, ref, ser);
  if (!ref.ok) return cs;
  const h::History sim_loose = convergenceRows(cr, red.at(-1), ref, cs, T, pass);
  // Error against run time (median of repeats).
  gaTimingRows(cr, ref, cs);
  rk8pdTimingRows(cr, ref, cs);
  gaussTimingRows(cr, ref, cs, pass);
  referenceTimingRows(cr, ref, sim_loose, cs);
  writeTiming(cr, cs, T);
  return cs;
}

// Error against m1, all cases.
void writeConvergenceM1(const Settings& S, const std::vector<CaseSummary>& sums, const std::string& csv) {
  h::writeText(S.out + "/convergence_m1.csv", csv);
  std::string plot = "set logscale xy\nset xlabel 'm1 (structure modes)'\nset ylabel 'max deflection error / peak, vs Simbody'\n"
                     "set title 'reduced model against the full-order model'\nset key outside right\nset xtics (2,4,8,16,32)\nplot";
  for (std::size_t i = 0; i < sums.size(); ++i)
    plot += std::string(i ? "," : "") + " 'convergence_m1.csv' u (strcol(1) eq '" + sums[i].name + "' ? $2 : 1/0):3 t '" +
            sums[i].name + "' w lp";
  h::gnuplot(S.out, "convergence_m1", plot + "\n");
}

// The fastest reduced row with an error <= `error` (nullptr: none).
const TimingRow* fastestReduced(const CaseSummary& cs, double error) {
  const TimingRow* best = nullptr;
  for (const TimingRow& r : cs.timing)
    if (r.reduced() && r.error <= error && (!best || r.seconds < best->seconds)) best = &r;
  return best;
}

// Speed-up at equal error: each Simbody setting against the fastest reduced row at <= its error.
h::Table speedupTable(const std::vector<CaseSummary>& sums) {
  h::Table speed{{"case", "Simbody setting", "Simbody error", "Simbody CPU [s]", "fastest reduced at <= that error",
                  "reduced CPU [s]", "speed-up"}};
  for (const CaseSummary& cs : sums) {
    if (!cs.simbody_ok) continue;
    for (const TimingRow& s : cs.timing) {
      if (s.kind != 1 || s.error == 0) continue;
      if (const TimingRow* best = fastestReduced(cs, s.error))
        speed.add({cs.name, s.setting, num(s.error), num(s.seconds), best->setting + " (err " + num(best->error) + ")",
                   num(best->seconds), num(s.seconds / best->seconds)});
      else
        speed.add({cs.name, s.setting, num(s.error), num(s.seconds), "none reaches it", "", ""});
    }
  }
  return speed;
}

// At an engineering error level: Simbody's cost does not fall below its stability-limited
// step (its loosest setting is already far more accurate than needed), so the comparison
// is its cheapest run against the cheapest reduced run that meets the level.
h::Table engineeringTable(const std::vector<CaseSummary>& sums) {
  h::Table eng{{"case", "error level", "fastest reduced meeting it", "reduced CPU [s]", "cheapest Simbody run",
                "Simbody CPU [s]", "speed-up"}};
  for (const CaseSummary& cs : sums) {
    if (!cs.simbody_ok) continue;
    const TimingRow* cheap = nullptr;
    for (const TimingRow& s : cs.timing)
      if (s.kind == 1 && (!cheap || s.seconds < cheap->seconds)) cheap = &s;
    if (!cheap) continue;
    for (double level : {1e-2, 1e-3, 1e-4}) {
      const TimingRow* best = fastestReduced(cs, level);
      if (best && cheap->error <= level)
        eng.add({cs.name, num(level), best->setting + " (err " + num(best->error) + ")", num(best->seconds),
                 cheap->setting + " (err " + num(cheap->error) + ")", num(cheap->seconds), num(cheap->seconds / best->seconds)});
      else
        eng.add({cs.name, num(level), best ? best->setting : "none reaches it", best ? num(best->seconds) : "",
                 cheap->setting, num(cheap->seconds), ""});
    }
  }
  return eng;
}

// The example 1 mesh as the report names it.
std::string meshElements(const Settings& S) { return S.elements > 0 ? std::to_string(S.elements) : std::string("40"); }

// The report's opening: run time, definitions, full-order model sizes.
std::string introMarkdown(const Settings& S, const Tables& T, double total) {
  std::string md = "## Validation matrix (" + std::string(S.quick ? "quick" : "full") + ")\n\n";
  md += "Matrix run time: " + num(total, 4) + " s (this program, all cases; build excluded).\n\n";
  md += "Definitions. Errors are over the crossing (t = 0 until the last wheel leaves), on the 400+1 output samples "
        "shared by every method. *defl. err* = max_t |w - w_ref| / max_t |w_ref|, worst over the probes (example 1: "
        "midspan and quarter span; example 2: left and right tips of the top chord, TOTAL displacement). *peak err* = "
        "(max|w| - max|w_ref|) / max|w_ref| (signed) of the probe where it is largest. *force err* = max |F - F_ref| over "
        "the samples where the wheel is on the span and at least " + num(S.force_margin) + " L from both ends, divided by "
        "the wheel's static weight (example 2: by the largest reference force). Reduced model: generalized-alpha "
        "(rho_inf = 0.9) with the scene's step, m1 structure modes. Full order: Simbody, all FE DOFs (consistent mass: "
        "all modes as coordinates), Lagrange multipliers for the rail constraint, Simbody integrator " + S.simbody_integrator +
        " (rkm: Runge-Kutta-Merson) at accuracy " +
        num(S.simbody_ref) + ". Series (example 1): pinned-pinned moving-mass Galerkin series, N = " +
        std::to_string(S.series_ref) + " sine modes, GSL rk8pd; it is the continuous beam, the others the " +
        meshElements(S) + "-element FE "
        "beam. Series (example 2): the EQUIVALENT free-free beam (same length, mass and first frequency), not the truss: "
        "its errors measure how beam-like the truss is (Fig. 5), not the reduced model.\n\n"
        "Example 1 here is run with the vehicle loads only (no self-weight; see validation/harness/cases.hpp for why).\n\n";
  md += "### Full-order models\n\nOne Simbody Slider per coordinate (consistent mass: every FE mode of the "
        "unconstrained structure is a coordinate), one custom rheonomic constraint per wheel with a multiplier per "
        "translation.\n\n" + T.sizes.markdown() + "\n";
  return md;
}

// Headline: the mesh, the worst reduced-vs-full-order errors at m1 = 8 and 32.
std::string headlineMarkdown(const Settings& S, const std::vector<CaseSummary>& sums) {
  double worst8 = 0, worst32 = 0;
  std::string worst8_case, worst32_case;
  for (const CaseSummary& cs : sums) {
    if (!cs.simbody_ok) continue;
    if (cs.vs_full.at(8).defl > worst8) worst8 = cs.vs_full.at(8).defl, worst8_case = cs.name;
    if (cs.vs_full.at(32).defl > worst32) worst32 = cs.vs_full.at(32).defl, worst32_case = cs.name;
  }
  std::string md = "### Headline\n\n";
  md += "- Example 1 mesh: " + meshElements(S) + " beam elements" +
        (S.elements > 0 ? std::string(" (not the scene files' 40: the CI budget)") : std::string(" (the scene files' mesh)")) +
        "; example 2: the calibrated truss of the scene files.\n";
  md += "- Worst reduced-vs-full-order deflection error at m1 = 8: " + num(worst8) + " (" + worst8_case + "); at m1 = 32: " +
        num(worst32) + " (" + worst32_case + ").\n";
  md += "- Speed-up over Simbody at equal error: table below (fastest reduced setting whose error against the Simbody "
        "reference is not larger than that of the Simbody setting).\n\n";
  return md;
}

// Accuracy, convergence in m1, the all-modes check and the step/tolerance convergence.
std::string accuracyMarkdown(const Tables& T, const std::vector<CaseSummary>& sums) {
  std::string md = "### Accuracy\n\n" + T.acc.markdown() + "\n";
  md += "### Convergence in m1\n\n![error against m1](convergence_m1.png)\n\n" + T.rates.markdown() + "\n";
  std::string checks;
  for (const CaseSummary& cs : sums)
    if (!cs.check.empty()) checks += "- " + cs.name + ": " + cs.check + "\n";
  md += "### All modes against Simbody: step and tolerance\n\nChecked (exit status): at the scene's step the all-modes "
        "model's difference from Simbody is within 1.5 times the estimated integration errors (generalized-alpha by "
        "Richardson from the finest run, Simbody by its change between the two accuracies).\n\n" + checks + "\nThe reduced model with all " +
        std::string("modes is the full FE model in modal coordinates; its difference from Simbody must fall as the "
                    "generalized-alpha step and the Simbody accuracy are refined, down to the size of the integration "
                    "errors themselves (last row per case: Simbody's own change between its two accuracies).\n\n") +
        T.conv.markdown() + "\n";
  return md;
}

// Error against run time, the two speed-up tables, the histories and the failures.
std::string timingMarkdown(const Settings& S, const Tables& T, const std::vector<CaseSummary>& sums,
                           const h::Table& speed, const h::Table& eng) {
  std::string md = "### Error against run time\n\nCPU time of the process (not wall time, so that other jobs on a shared machine do not enter it): median of " + std::to_string(S.repeats) +
                   " runs in this process for the reduced model and the series, " + std::to_string(S.simbody_repeats) +
                   " for Simbody, model construction included (eigen-solve for the reduced model, Simbody system build).\n\n";
  for (const CaseSummary& cs : sums)
    if (cs.simbody_ok) md += "![timing " + cs.name + "](timing_" + cs.name + ".png)\n";
  md += "\n" + T.timing.markdown() + "\n### Speed-up at equal error\n\n" + speed.markdown() + "\n";
  md += "### Speed-up at an engineering error level\n\nMax deflection error / peak against the Simbody reference; "
        "Simbody's cheapest setting (its step is limited by stability, not by the accuracy asked) against the "
        "cheapest reduced run within the level.\n\n" + eng.markdown() + "\n";
  md += "### Histories\n\n";
  for (const CaseSummary& cs : sums) md += "![" + cs.name + "](history_" + cs.name + ".png)\n";
  std::string notes;
  for (const CaseSummary& cs : sums)
    if (!cs.notes.empty()) notes += "- " + cs.name + ": " + cs.notes + "\n";
  md += "\n### Failures\n\n" + (notes.empty() ? std::string("None: every run completed.\n") : notes);
  return md;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Settings S = parse(argc, argv);
    std::filesystem::create_directories(S.out);
    const auto t_all = std::chrono::steady_clock::now();
    bool pass = true;
    Tables T(S);
    std::vector<CaseSummary> sums;
    for (const h::Case& c : S.cases) sums.push_back(runCase(S, c, T, pass));
    writeConvergenceM1(S, sums, T.conv_m1_csv);
    const h::Table speed = speedupTable(sums);
    const h::Table eng = engineeringTable(sums);
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
    const std::string md = introMarkdown(S, T, total) + headlineMarkdown(S, sums) + accuracyMarkdown(T, sums) +
                           timingMarkdown(S, T, sums, speed, eng);
    h::writeText(S.out + "/matrix.md", md);
    h::writeText(S.out + "/accuracy.csv", T.acc.csv());
    h::writeText(S.out + "/convergence_steps.csv", T.conv.csv());
    h::writeText(S.out + "/timing.csv", T.timing.csv());
    h::writeText(S.out + "/speedup.csv", speed.csv());
    h::writeText(S.out + "/speedup_levels.csv", eng.csv());
    h::writeText(S.out + "/rates.csv", T.rates.csv());
    std::fprintf(stderr, "validate: wrote %s/matrix.md in %.1f s%s\n", S.out.c_str(), total, pass ? "" : " (FAILURES)");
    return pass ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "validate: %s\n", e.what());
    return 2;
  }
}
