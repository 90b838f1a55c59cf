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

namespace h = flextrack::validation::harness;
namespace fv = flextrack::validation;
using h::num;

namespace {

struct Settings {
  bool quick = true;
  std::string root = ".";
  std::string out;
  int repeats = 3;                  // timing: median of this many runs (reduced model, series)
  // Simbody timing rows: one run each. They are timed by CPU time, which other jobs on the
  // machine change by a few percent (6-17 % under a load of 15, validation/harness/cpu_time.hpp),
  // against the factors of 10-1000 that the speed-up tables compare; a 40-element crossing costs
  // 50-80 s of CPU, and three of them per accuracy made the full matrix ~3 h of CPU.
  int simbody_repeats = 1;
  std::vector<h::Case> cases;
  std::vector<int> m1 = {2, 4, 8, 16, 32};  // plus "all"
  std::vector<int> steps = {1000, 4000};    // generalized-alpha steps over the run (timing rows)
  // rk8pd (Prince-Dormand 8(9)) tolerances (rtol = atol) of the timing rows, and the m1 it runs
  // with: the high-order rows that can reach Simbody's tightest errors (generalized-alpha is
  // second order). -1 = all modes.
  std::vector<double> rk8pd_tol = {1e-6, 1e-10};
  std::vector<int> rk8pd_m1 = {16, -1};
  // Budget of the rk8pd rows, as work: a row's budget of explicit steps at rk8pd's stability
  // limit (3.7 / omega_max of the kept modes; the library's guard refuses a run over it, and
  // the row is noted, not run) is rk8pd_work / n^3 for n kept modes, because each step makes 13
  // evaluations of the reduced system, each with a dense factorisation of M(s): measured 0.1
  // ms a step with the 36 modes of the 12-element beam, 2.3 ms with the truss's 126 (8507
  // steps, 20 s a run). 2e9 lets the 36-mode rows run (4.3e4 steps allowed, ~5000 taken) and
  // refuses the all-modes rows of the truss (1000 allowed) and of the 40-element beam (120
  // modes, 2.9e5 rad/s), where an explicit method is the wrong tool, which is the guard's point.
  double rk8pd_work = 2e9;
  // Gauss-Legendre collocation (implicit, A-stable, order 2 gauss_stages) rows with every mode
  // kept: steps over the run. Its step is not bounded by the top FE frequency, so these are the
  // rows that reach Simbody's tightest errors on the 40-element mesh.
  int gauss_stages = 3;
  std::vector<int> gauss_steps = {1000, 4000};
  // Example 2 (the truss, 126 modes, 20 s crossing) too: not in the quick (CI) matrix, where its
  // Gauss rows would cost more than the rest of the case (each step there is halved once).
  bool gauss_example2 = false;
  std::vector<int> conv_steps = {2000, 4000, 8000};  // all-modes convergence rows
  std::vector<double> simbody_acc = {1e-6};          // Simbody timing rows (the last one also in the convergence table)
  double simbody_ref = 1e-8;        // Simbody reference accuracy
  std::vector<int> series_n = {8, 16};
  int series_ref = 32;
  double force_margin = 0.05;       // wheel forces compared only this fraction of L from the ends
  // Simbody integrator. The full-order model's coordinates are all FE modes (consistent mass), up
  // to ~2e5 rad/s for the 40-element beam: CPodes (implicit BDF, Newton with a numerical
  // Jacobian of every coordinate) took minutes per millisecond; Runge-Kutta-Merson is limited by
  // stability to a step ~1e-5 s and is far cheaper per step.
  std::string simbody_integrator = "rkm";
  std::string only;                 // run only the cases whose name contains this
  int part = 0, parts = 1;          // run only the cases i with i mod parts = part (after --only)
  int elements = 0;                 // example 1 beam elements (0: the scene file's 40)
};

std::string g(double v) { return num(v, 6); }

h::Case ex1(double a, double mu, double gm) {
  const std::string tag = "alpha" + g(a) + "_mu" + g(mu) + "_gamma" + g(gm);
  return {"ex1_" + tag, "reference_models/example1_" + tag + ".json", 1, a, mu, gm};
}
h::Case ex2(double a, double mu) {
  const std::string tag = "alpha" + g(a) + "_mu" + g(mu);
  return {"ex2_" + tag, "reference_models/example2_" + tag + ".json", 2, a, mu, 0};
}

Settings parse(int argc, char** argv) {
  Settings s;
  double ref_override = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") s.quick = true;
    else if (a == "--full") s.quick = false;
    else if (a == "--root" && i + 1 < argc) s.root = argv[++i];
    else if (a == "--out" && i + 1 < argc) s.out = argv[++i];
    else if (a == "--simbody-integrator" && i + 1 < argc) s.simbody_integrator = argv[++i];
    else if (a == "--simbody-ref" && i + 1 < argc) ref_override = std::stod(argv[++i]);
    else if (a == "--only" && i + 1 < argc) s.only = argv[++i];
    else if (a == "--part" && i + 1 < argc) {
      // K/N: the cases i with i mod N = K (tools/validate.sh --jobs runs N such processes).
      const std::string v = argv[++i];
      const std::size_t slash = v.find('/');
      std::size_t used = 0;
      try {
        s.part = std::stoi(v.substr(0, slash), &used);
        s.parts = slash == std::string::npos ? 0 : std::stoi(v.substr(slash + 1));
      } catch (const std::exception&) {
        s.parts = 0;
      }
      if (slash == std::string::npos || used != slash || s.parts < 1 || s.part < 0 || s.part >= s.parts)
        throw std::invalid_argument("--part: found '" + v + "', expected K/N with 0 <= K < N");
    }
    else if (a == "--elements" && i + 1 < argc) s.elements = std::stoi(argv[++i]);
    else throw std::invalid_argument("unknown argument '" + a + "' (usage: validate [--quick|--full] [--root DIR] [--out DIR] "
                                     "[--simbody-integrator NAME] [--simbody-ref ACCURACY] [--only TEXT] [--part K/N] [--elements N])");
  }
  if (s.out.empty()) s.out = s.root + "/docs/validation/" + (s.quick ? "quick" : "full");
  if (s.quick) {
    // Two alpha, two mu, gamma = 0 and > 0, and example 2, in three cases. Example 1 on a
    // 12-element mesh of the same beam (36 DOFs): Simbody's explicit step is set by the top
    // FE frequency (2.9e5 rad/s with 40 elements, 1.8e4 with 12) and one 40-element crossing
    // took 530-940 s, a 12-element one 4 s.
    s.cases = {ex1(0.25, 0.2, 0), ex1(0.5, 0.5, 0.1), ex2(0.2, 0.5)};
    if (s.elements == 0) s.elements = 12;
    s.steps = {1000, 4000, 16000};
    s.simbody_acc = {1e-4, 1e-6};
  } else {
    for (double a : {0.25, 0.5})
      for (double mu : {0.0, 0.2, 0.5})
        for (double gm : {0.0, 0.1, 0.2}) s.cases.push_back(ex1(a, mu, gm));
    for (double a : {0.2, 0.4})
      for (double mu : {0.1, 0.5, 1.0}) s.cases.push_back(ex2(a, mu));
    s.repeats = 5;
    s.steps = {500, 1000, 4000, 16000};
    s.conv_steps = {1000, 4000, 16000, 64000};
    s.simbody_acc = {1e-4, 1e-6};
    s.simbody_ref = 1e-9;
    s.rk8pd_tol = {1e-6, 1e-8, 1e-10, 1e-12};
    s.rk8pd_m1 = {16, 32, -1};
    // 40 elements (120 modes, 2.7e5 rad/s): Gauss s = 3 reaches 3.0e-8 of the peak at 2000 steps,
    // 9.4e-10 at 8000 and 2.9e-10 at 12000 (ex1_alpha0.25_mu0.2_gamma0, tools/tight_error; 1.5,
    // 3.9 and 5.2 s a run): 2000 for Simbody's accuracy 1e-4 level, 12000 for its 1e-6 level.
    s.gauss_steps = {2000, 12000};
    s.gauss_example2 = true;
    // The scene files' 40-element mesh (the paper's): since the constraint accessor fix a
    // 40-element Simbody crossing takes ~40 s, not the 530-940 s that once made this 12.
    if (s.elements == 0) s.elements = -1;
    s.series_n = {4, 8, 16, 32, 64};
    s.series_ref = 128;
  }
  if (ref_override > 0) s.simbody_ref = ref_override;
  if (s.elements < 0) s.elements = 0;  // --elements -1: the scene files' 40 elements
  if (s.elements > 0)
    for (h::Case& c : s.cases)
      if (c.example == 1) {
        c.elements = s.elements;
        c.name += "_ne" + std::to_string(s.elements);
      }
  if (!s.only.empty()) {
    std::vector<h::Case> keep;
    for (const h::Case& c : s.cases)
      if (c.name.find(s.only) != std::string::npos) keep.push_back(c);
    s.cases = keep;
  }
  if (s.parts > 1) {
    std::vector<h::Case> keep;
    for (std::size_t i = 0; i < s.cases.size(); ++i)
      if (static_cast<int>(i % s.parts) == s.part) keep.push_back(s.cases[i]);
    s.cases = keep;
  }
  return s;
}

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

}  // namespace

int main(int argc, char** argv) {
  try {
    const Settings S = parse(argc, argv);
    std::filesystem::create_directories(S.out);
    const auto t_all = std::chrono::steady_clock::now();
    bool pass = true;
    std::string md;
    std::vector<CaseSummary> sums;
    h::Table acc{{"case", "m1", "defl. err vs full", "peak err vs full", "force err vs full", "defl. err vs series",
                  "peak err vs series", "force err vs series"}};
    h::Table conv{{"case", "gen-alpha steps", "dt [s]", "vs Simbody acc " + num(S.simbody_acc.back()),
                   "vs Simbody acc " + num(S.simbody_ref), "gen-alpha self-diff (vs finest)"}};
    h::Table timing{{"case", "method", "setting", "median CPU [s]", "defl. err vs Simbody ref"}};
    h::Table rates{{"case", "rate p (err ~ m1^-p, vs full)", "all-modes floor"}};
    h::Table sizes{{"case", "structure FE DOFs", "Simbody bodies", "coordinates", "constraints (multipliers)",
                    "steps at the reference accuracy", "CPU [s]"}};
    std::string conv_m1_csv = "case,m1,error\n";

    for (const h::Case& c : S.cases) {
      std::fprintf(stderr, "validate: %s\n", c.name.c_str());
      CaseSummary cs;
      cs.name = c.name;
      const h::Prepared p = h::prepare(c, S.root);
      const double span = p.scene.run.t_end - p.scene.run.t_start;
      const int scene_steps = static_cast<int>(std::lround(span / p.scene.run.integrator.dt));
      auto ga = [&](int steps) {
        flextrack::IntegratorOptions io = p.scene.run.integrator;
        io.kind = flextrack::IntegratorKind::GeneralizedAlpha;
        io.dt = span / steps;
        return io;
      };
      auto sim = [&](double a) {
        fv::FullOrderOptions o;
        o.accuracy = a;
        o.integrator = S.simbody_integrator;
        return o;
      };
      // Reduced runs at the scene's step (the accuracy table) for every m1.
      // Example 2: m1 counts the 3 rigid-body modes and the initial state is the first flexible
      // mode, so m1 >= 4.
      std::vector<int> m1s;
      for (int m : S.m1)
        if (c.example == 1 || m >= 4) m1s.push_back(m);
      m1s.push_back(-1);
      std::map<int, h::History> red;
      for (int m : m1s) red[m] = h::runReduced(p, m < 0 ? p.dofs : m, ga(scene_steps));
      for (auto& [m, r] : red)
        if (!r.ok) { pass = false; cs.notes += "reduced m1=" + std::to_string(m) + " failed: " + r.message + ". "; }
      Eigen::VectorXd q0;
      double tip0 = 0;
      if (c.example == 2) {
        // The library starts the truss in its first flexible mode with the largest translation
        // +amplitude; the independent mode below takes the sign the reduced run has at the left tip.
        tip0 = red[-1].probes(0, 0);
        const int tip = p.probe_dofs[0];
        q0 = h::firstFlexibleMode(p.scene.model.structure, p.scene.run.initial.amplitude, tip, tip0 >= 0 ? 1 : -1);
        if (std::abs(q0[tip] - tip0) > 1e-9 * std::abs(tip0)) {
          pass = false;
          cs.notes += "initial tip " + num(q0[tip]) + " (dense eigen) vs " + num(tip0) + " (library). ";
        }
      }
      const h::History ref = h::runSimbody(p, sim(S.simbody_ref), q0);
      cs.simbody_ok = ref.ok;
      sizes.add({c.name, std::to_string(p.dofs), std::to_string(ref.bodies), std::to_string(ref.coordinates),
                 std::to_string(ref.constraints), std::to_string(ref.steps), num(ref.seconds)});
      if (!ref.ok) { pass = false; cs.notes += "Simbody reference failed: " + ref.message + ". "; }
      const h::History ser = h::runSeries(p, c.example == 1 ? S.series_ref : 32, tip0);

      // Accuracy table and the rate in m1.
      std::vector<double> ms, es;
      for (int m : m1s) {
        const h::History& r = red[m];
        Errors ef, es_;
        if (ref.ok && r.ok) ef = compare(p, r, ref, S.force_margin);
        if (r.ok) es_ = compare(p, r, ser, S.force_margin);
        cs.vs_full[m] = ef;
        cs.vs_series[m] = es_;
        acc.add({c.name, m1Name(m, p.dofs), num(ef.defl), num(ef.peak), num(ef.force), num(es_.defl), num(es_.peak),
                 num(es_.force)});
        if (m > 0) {
          ms.push_back(m);
          es.push_back(ef.defl);
          conv_m1_csv += c.name + "," + std::to_string(m) + "," + num(ef.defl, 6) + "\n";
        }
      }
      const double floor = 2 * cs.vs_full[-1].defl;
      cs.rate = h::logLogRate(ms, es, floor);
      rates.add({c.name, num(cs.rate), num(cs.vs_full[-1].defl)});

      // History plot data: tau, probe 0 and wheel-0 load of reduced m1 = 2, 8, all, Simbody, series.
      {
        const double v = p.speed, L = p.length;
        Eigen::VectorXd tau = p.times * (v / L);
        std::vector<std::string> names = {"tau"};
        std::vector<Eigen::VectorXd> cols = {tau};
        auto add = [&](const std::string& n, const h::History& x) {
          if (x.probes.rows() != tau.size()) return;
          names.push_back(n + "_" + p.probe_names[0] + " [m]");
          cols.push_back(x.probes.col(0));
          names.push_back(n + "_load0 [N]");
          cols.push_back(x.loads.col(0));
        };
        if (red.count(2)) add("reduced_m1=2", red[2]);
        else add("reduced_m1=4", red[4]);
        add("reduced_m1=8", red[8]);
        add("reduced_all", red[-1]);
        add("simbody", ref);
        add(c.example == 1 ? "series" : "series_equivalent_beam", ser);
        h::writeColumns(S.out + "/history_" + c.name + ".csv", names, cols);
        std::string plot = "set multiplot layout 2,1 title '" + c.name + "'\nset xlabel 'tau = v t / l'\nset ylabel '" +
                           p.probe_names[0] + " Uy [m] (" + (c.example == 2 ? "total, rigid-body motion included" : "vehicle loads only") +
                           ")'\nset key outside right\nplot";
        const int nc = static_cast<int>(names.size());
        for (int j = 1; j < nc; j += 2) plot += std::string(j > 1 ? "," : "") + " 'history_" + c.name + ".csv' u 1:" + std::to_string(j + 1) + " w l";
        plot += "\nset ylabel 'wheel 0 load [N]'\nplot";
        for (int j = 2; j < nc; j += 2) plot += std::string(j > 2 ? "," : "") + " 'history_" + c.name + ".csv' u 1:" + std::to_string(j + 1) + " w l";
        plot += "\nunset multiplot\n";
        h::gnuplot(S.out, "history_" + c.name, plot);
      }

      // Convergence of the all-modes model against Simbody with the step and the tolerance.
      h::History sim_loose;
      if (ref.ok) {
        sim_loose = h::runSimbody(p, sim(S.simbody_acc.back()), q0);
        const h::History finest = h::runReduced(p, p.dofs, ga(S.conv_steps.back()));
        for (int st : S.conv_steps) {
          const h::History r = st == S.conv_steps.back() ? finest : h::runReduced(p, p.dofs, ga(st));
          const double d_loose = sim_loose.ok ? compare(p, r, sim_loose, S.force_margin).defl : NAN;
          conv.add({c.name, std::to_string(st), num(span / st), num(d_loose), num(compare(p, r, ref, S.force_margin).defl),
                    num(compare(p, r, finest, S.force_margin).defl)});
        }
        const double sim_diff = sim_loose.ok ? compare(p, sim_loose, ref, S.force_margin).defl : NAN;
        if (sim_loose.ok)
          conv.add({c.name, "Simbody acc " + num(S.simbody_acc.back()) + " vs " + num(S.simbody_ref), "", "",
                    num(sim_diff), ""});
        // Check: all modes at the scene's step agree with Simbody to the integration errors.
        // Generalized-alpha is second order, so its error at step h is estimated from the
        // difference to the finest run (step h / r) as d r^2 / (r^2 - 1) (Richardson); Simbody's
        // own error is at most its change between the loose accuracy and the reference. The
        // factor 1.5 covers the estimate's own error (the order is reached only asymptotically).
        const int fine = S.conv_steps.back();
        if (scene_steps < fine && sim_loose.ok) {
          const double r = static_cast<double>(fine) / scene_steps;
          const double est = compare(p, red[-1], finest, S.force_margin).defl * r * r / (r * r - 1) + sim_diff;
          const double got = cs.vs_full[-1].defl;
          cs.check = "all modes vs Simbody " + num(got) + ", integration-error estimate " + num(est) +
                     (got <= 1.5 * est ? " (within 1.5x: pass)" : " (MORE than 1.5x: FAIL)");
          if (!(got <= 1.5 * est)) {
            pass = false;
            cs.notes += "all-modes model differs from Simbody by " + num(got) + ", more than 1.5 x the integration-error estimate " + num(est) + ". ";
          }
        }
      }

      // Error against run time (median of repeats).
      if (ref.ok) {
        for (int m : m1s)
          for (int st : S.steps) {
            const h::History r = timed(S.repeats, [&] { return h::runReduced(p, m < 0 ? p.dofs : m, ga(st)); });
            if (!r.ok) continue;
            cs.timing.push_back({"reduced", "m1=" + m1Name(m, p.dofs) + " steps=" + std::to_string(st), r.seconds,
                                 compare(p, r, ref, S.force_margin).defl, 0, m});
          }
        // The same reduced model with the high-order adaptive integrator (restarted at every
        // switch point like generalized-alpha): rows of kind 3, which the equal-error
        // speed-up tables below consider with the generalized-alpha ones.
        for (int m : S.rk8pd_m1)
          for (double tol : S.rk8pd_tol) {
            if (m > p.dofs) continue;
            flextrack::IntegratorOptions io = p.scene.run.integrator;
            io.kind = flextrack::IntegratorKind::RungeKutta8;
            io.rtol = io.atol = tol;
            io.dt = span / scene_steps;  // first trial step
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
                                     std::to_string(r.steps) + " steps)", r.seconds,
                                 compare(p, r, ref, S.force_margin).defl, 3, m});
          }
        // All modes with the Gauss-Legendre collocation integrator (fixed step, implicit).
        for (int st : S.gauss_steps) {
          if (c.example == 2 && !S.gauss_example2) break;
          flextrack::IntegratorOptions io = p.scene.run.integrator;
          io.kind = flextrack::IntegratorKind::Gauss;
          io.stages = S.gauss_stages;
          io.dt = span / st;
          const std::string name = "gauss" + std::to_string(2 * S.gauss_stages);
          const h::History r = timed(S.repeats, [&] { return h::runReduced(p, p.dofs, io); });
          if (!r.ok) {
            pass = false;
            cs.notes += name + " steps=" + std::to_string(st) + " failed: " + r.message + ". ";
            continue;
          }
          cs.timing.push_back({"reduced " + name, name + " m1=" + m1Name(-1, p.dofs) + " steps=" + std::to_string(st) +
                                   " (" + std::to_string(r.steps) + " steps)", r.seconds,
                               compare(p, r, ref, S.force_margin).defl, 4, -1});
        }
        const int sim_repeats = S.simbody_repeats;
        for (double a : S.simbody_acc) {
          // One repeat: the convergence run at this accuracy is that repeat (no second run).
          const h::History r = sim_repeats == 1 && a == S.simbody_acc.back() && sim_loose.t.size() > 0
                                   ? sim_loose
                                   : timed(sim_repeats, [&] { return h::runSimbody(p, sim(a), q0); });
          if (!r.ok) { cs.notes += "Simbody acc " + num(a) + " failed: " + r.message + ". "; continue; }
          cs.timing.push_back({"Simbody", "accuracy=" + num(a), r.seconds, compare(p, r, ref, S.force_margin).defl, 1, 0});
        }
        cs.timing.push_back({"Simbody", "accuracy=" + num(S.simbody_ref) + " (reference)", ref.seconds, 0, 1, 0});
        if (c.example == 1)
          for (int n : S.series_n) {
            const h::History r = timed(S.repeats, [&] { return h::runSeries(p, n); });
            cs.timing.push_back({"series", "N=" + std::to_string(n), r.seconds, compare(p, r, ref, S.force_margin).defl, 2, 0});
          }
        std::string csv = "kind,seconds,error,method,setting\n";
        for (const TimingRow& t : cs.timing) {
          timing.add({c.name, t.method, t.setting, num(t.seconds), num(t.error)});
          csv += std::to_string(t.kind) + "," + num(t.seconds, 6) + "," + num(std::max(t.error, 1e-16), 6) + "," + t.method + "," + t.setting + "\n";
        }
        h::writeText(S.out + "/timing_" + c.name + ".csv", csv);
        h::gnuplot(S.out, "timing_" + c.name,
                   "set logscale xy\nset xlabel 'median CPU time [s]'\nset ylabel 'max deflection error / peak (vs Simbody acc " +
                       num(S.simbody_ref) + ")'\nset title 'error against run time: " + c.name + "'\nset key top right\n"
                       "f='timing_" + c.name + ".csv'\n"
                       "plot f u ($1==0?$2:1/0):3 t 'reduced (m1, gen-alpha steps)' w p pt 7, "
                       "f u ($1==3?$2:1/0):3 t 'reduced (m1, rk8pd tolerance)' w p pt 13 ps 1.5, "
                       "f u ($1==4?$2:1/0):3 t 'reduced (all modes, Gauss collocation steps)' w p pt 11 ps 1.5, "
                       "f u ($1==1?$2:1/0):3 t 'Simbody full order (accuracy)' w p pt 5 ps 1.5, "
                       "f u ($1==2?$2:1/0):3 t 'series (N modes)' w p pt 9 ps 1.5\n");
      }
      sums.push_back(cs);
    }

    // Error against m1, all cases.
    h::writeText(S.out + "/convergence_m1.csv", conv_m1_csv);
    {
      std::string plot = "set logscale xy\nset xlabel 'm1 (structure modes)'\nset ylabel 'max deflection error / peak, vs Simbody'\n"
                         "set title 'reduced model against the full-order model'\nset key outside right\nset xtics (2,4,8,16,32)\nplot";
      for (std::size_t i = 0; i < sums.size(); ++i)
        plot += std::string(i ? "," : "") + " 'convergence_m1.csv' u (strcol(1) eq '" + sums[i].name + "' ? $2 : 1/0):3 t '" +
                sums[i].name + "' w lp";
      h::gnuplot(S.out, "convergence_m1", plot + "\n");
    }

    // Headline numbers.
    double worst8 = 0, worst32 = 0;
    std::string worst8_case, worst32_case;
    h::Table speed{{"case", "Simbody setting", "Simbody error", "Simbody CPU [s]", "fastest reduced at <= that error",
                    "reduced CPU [s]", "speed-up"}};
    for (const CaseSummary& cs : sums) {
      if (!cs.simbody_ok) continue;
      if (cs.vs_full.at(8).defl > worst8) worst8 = cs.vs_full.at(8).defl, worst8_case = cs.name;
      if (cs.vs_full.at(32).defl > worst32) worst32 = cs.vs_full.at(32).defl, worst32_case = cs.name;
      for (const TimingRow& s : cs.timing) {
        if (s.kind != 1 || s.error == 0) continue;
        const TimingRow* best = nullptr;
        for (const TimingRow& r : cs.timing)
          if (r.reduced() && r.error <= s.error && (!best || r.seconds < best->seconds)) best = &r;
        if (best)
          speed.add({cs.name, s.setting, num(s.error), num(s.seconds), best->setting + " (err " + num(best->error) + ")",
                     num(best->seconds), num(s.seconds / best->seconds)});
        else
          speed.add({cs.name, s.setting, num(s.error), num(s.seconds), "none reaches it", "", ""});
      }
    }
    // At an engineering error level: Simbody's cost does not fall below its stability-limited
    // step (its loosest setting is already far more accurate than needed), so the comparison
    // is its cheapest run against the cheapest reduced run that meets the level.
    h::Table eng{{"case", "error level", "fastest reduced meeting it", "reduced CPU [s]", "cheapest Simbody run",
                  "Simbody CPU [s]", "speed-up"}};
    for (const CaseSummary& cs : sums) {
      if (!cs.simbody_ok) continue;
      const TimingRow* cheap = nullptr;
      for (const TimingRow& s : cs.timing)
        if (s.kind == 1 && (!cheap || s.seconds < cheap->seconds)) cheap = &s;
      if (!cheap) continue;
      for (double level : {1e-2, 1e-3, 1e-4}) {
        const TimingRow* best = nullptr;
        for (const TimingRow& r : cs.timing)
          if (r.reduced() && r.error <= level && (!best || r.seconds < best->seconds)) best = &r;
        if (best && cheap->error <= level)
          eng.add({cs.name, num(level), best->setting + " (err " + num(best->error) + ")", num(best->seconds),
                   cheap->setting + " (err " + num(cheap->error) + ")", num(cheap->seconds), num(cheap->seconds / best->seconds)});
        else
          eng.add({cs.name, num(level), best ? best->setting : "none reaches it", best ? num(best->seconds) : "",
                   cheap->setting, num(cheap->seconds), ""});
      }
    }
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();

    md += "## Validation matrix (" + std::string(S.quick ? "quick" : "full") + ")\n\n";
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
          (S.elements > 0 ? std::to_string(S.elements) : std::string("40")) + "-element FE "
          "beam. Series (example 2): the EQUIVALENT free-free beam (same length, mass and first frequency), not the truss: "
          "its errors measure how beam-like the truss is (Fig. 5), not the reduced model.\n\n"
          "Example 1 here is run with the vehicle loads only (no self-weight; see validation/harness/cases.hpp for why).\n\n";
    md += "### Full-order models\n\nOne Simbody Slider per coordinate (consistent mass: every FE mode of the "
          "unconstrained structure is a coordinate), one custom rheonomic constraint per wheel with a multiplier per "
          "translation.\n\n" + sizes.markdown() + "\n";
    md += "### Headline\n\n";
    md += "- Example 1 mesh: " + (S.elements > 0 ? std::to_string(S.elements) : std::string("40")) +
          " beam elements" + (S.elements > 0 ? std::string(" (not the scene files' 40: the CI budget)") : std::string(" (the scene files' mesh)")) +
          "; example 2: the calibrated truss of the scene files.\n";
    md += "- Worst reduced-vs-full-order deflection error at m1 = 8: " + num(worst8) + " (" + worst8_case + "); at m1 = 32: " +
          num(worst32) + " (" + worst32_case + ").\n";
    md += "- Speed-up over Simbody at equal error: table below (fastest reduced setting whose error against the Simbody "
          "reference is not larger than that of the Simbody setting).\n\n";
    md += "### Accuracy\n\n" + acc.markdown() + "\n";
    md += "### Convergence in m1\n\n![error against m1](convergence_m1.png)\n\n" + rates.markdown() + "\n";
    std::string checks;
    for (const CaseSummary& cs : sums)
      if (!cs.check.empty()) checks += "- " + cs.name + ": " + cs.check + "\n";
    md += "### All modes against Simbody: step and tolerance\n\nChecked (exit status): at the scene's step the all-modes "
          "model's difference from Simbody is within 1.5 times the estimated integration errors (generalized-alpha by "
          "Richardson from the finest run, Simbody by its change between the two accuracies).\n\n" + checks + "\nThe reduced model with all " +
          std::string("modes is the full FE model in modal coordinates; its difference from Simbody must fall as the "
                      "generalized-alpha step and the Simbody accuracy are refined, down to the size of the integration "
                      "errors themselves (last row per case: Simbody's own change between its two accuracies).\n\n") +
          conv.markdown() + "\n";
    md += "### Error against run time\n\nCPU time of the process (not wall time, so that other jobs on a shared machine do not enter it): median of " + std::to_string(S.repeats) +
          " runs in this process for the reduced model and the series, " + std::to_string(S.simbody_repeats) +
          " for Simbody, model construction included (eigen-solve for the reduced model, Simbody system build).\n\n";
    for (const CaseSummary& cs : sums)
      if (cs.simbody_ok) md += "![timing " + cs.name + "](timing_" + cs.name + ".png)\n";
    md += "\n" + timing.markdown() + "\n### Speed-up at equal error\n\n" + speed.markdown() + "\n";
    md += "### Speed-up at an engineering error level\n\nMax deflection error / peak against the Simbody reference; "
          "Simbody's cheapest setting (its step is limited by stability, not by the accuracy asked) against the "
          "cheapest reduced run within the level.\n\n" + eng.markdown() + "\n";
    md += "### Histories\n\n";
    for (const CaseSummary& cs : sums) md += "![" + cs.name + "](history_" + cs.name + ".png)\n";
    std::string notes;
    for (const CaseSummary& cs : sums)
      if (!cs.notes.empty()) notes += "- " + cs.name + ": " + cs.notes + "\n";
    md += "\n### Failures\n\n" + (notes.empty() ? std::string("None: every run completed.\n") : notes);
    h::writeText(S.out + "/matrix.md", md);
    h::writeText(S.out + "/accuracy.csv", acc.csv());
    h::writeText(S.out + "/convergence_steps.csv", conv.csv());
    h::writeText(S.out + "/timing.csv", timing.csv());
    h::writeText(S.out + "/speedup.csv", speed.csv());
    h::writeText(S.out + "/speedup_levels.csv", eng.csv());
    h::writeText(S.out + "/rates.csv", rates.csv());
    std::fprintf(stderr, "validate: wrote %s/matrix.md in %.1f s%s\n", S.out.c_str(), total, pass ? "" : " (FAILURES)");
    return pass ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "validate: %s\n", e.what());
    return 2;
  }
}
