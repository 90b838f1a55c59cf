#pragma once
/// @file
/// Settings of the validation matrix (validate.cpp): what the quick (CI) and the full (release)
/// matrices run, and the command line.
#include <stdexcept>
#include <string>
#include <vector>

#include "harness/cases.hpp"
#include "harness/report.hpp"

namespace flextrack::validation::matrix {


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
  std::vector<harness::Case> cases;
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

inline std::string g(double v) { return harness::num(v, 6); }

inline harness::Case ex1(double a, double mu, double gm) {
  const std::string tag = "alpha" + g(a) + "_mu" + g(mu) + "_gamma" + g(gm);
  return {"ex1_" + tag, "reference_models/example1_" + tag + ".json", 1, a, mu, gm};
}
inline harness::Case ex2(double a, double mu) {
  const std::string tag = "alpha" + g(a) + "_mu" + g(mu);
  return {"ex2_" + tag, "reference_models/example2_" + tag + ".json", 2, a, mu, 0};
}

// The command line into `s`; returns the --simbody-ref override (0: none).
inline double readArguments(int argc, char** argv, Settings& s) {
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
  return ref_override;
}

// The quick (CI) matrix.
inline void setQuick(Settings& s) {
  // Two alpha, two mu, gamma = 0 and > 0, and example 2, in three cases. Example 1 on a
  // 12-element mesh of the same beam (36 DOFs): Simbody's explicit step is set by the top
  // FE frequency (2.9e5 rad/s with 40 elements, 1.8e4 with 12) and one 40-element crossing
  // took 530-940 s, a 12-element one 4 s.
  s.cases = {ex1(0.25, 0.2, 0), ex1(0.5, 0.5, 0.1), ex2(0.2, 0.5)};
  if (s.elements == 0) s.elements = 12;
  s.steps = {1000, 4000, 16000};
  s.simbody_acc = {1e-4, 1e-6};
}

// The full (release) matrix: every reference scene.
inline void setFull(Settings& s) {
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
  // The scene files' 40-element mesh (the paper's): a 40-element Simbody crossing takes ~40 s.
  if (s.elements == 0) s.elements = -1;
  s.series_n = {4, 8, 16, 32, 64};
  s.series_ref = 128;
}

// The example 1 mesh override, then --only and --part.
inline void selectCases(Settings& s) {
  if (s.elements < 0) s.elements = 0;  // --elements -1: the scene files' 40 elements
  if (s.elements > 0)
    for (harness::Case& c : s.cases)
      if (c.example == 1) {
        c.elements = s.elements;
        c.name += "_ne" + std::to_string(s.elements);
      }
  if (!s.only.empty()) {
    std::vector<harness::Case> keep;
    for (const harness::Case& c : s.cases)
      if (c.name.find(s.only) != std::string::npos) keep.push_back(c);
    s.cases = keep;
  }
  if (s.parts > 1) {
    std::vector<harness::Case> keep;
    for (std::size_t i = 0; i < s.cases.size(); ++i)
      if (static_cast<int>(i % s.parts) == s.part) keep.push_back(s.cases[i]);
    s.cases = keep;
  }
}

inline Settings parse(int argc, char** argv) {
  Settings s;
  const double ref_override = readArguments(argc, argv, s);
  if (s.out.empty()) s.out = s.root + "/docs/validation/" + (s.quick ? "quick" : "full");
  if (s.quick) setQuick(s);
  else setFull(s);
  if (ref_override > 0) s.simbody_ref = ref_override;
  selectCases(s);
  return s;
}

}  // namespace flextrack::validation::matrix
