// The paper's figures reproduced from its parameters (docs/validation/README.md): Fig. 3
// (example 1, midspan deflection against tau), Fig. 4 (example 2, truss tips), Fig. 5 (truss
// against the equivalent free-free beam series), and the classical moving-force dynamic
// amplification beside ours; trains of coaches against moving forces and masses
// (harness/coach_train.hpp).
// Writes DIR/figures.md and the CSV and PNG files it refers to.
//
// Usage: validate_figures [--quick | --full] [--root SOURCE_TREE] [--out DIR] [--only SECTION]
//   --only coach_train: that section alone (into DIR/figures.md)
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "harness/cases.hpp"
#include "harness/coach_train.hpp"
#include "harness/metrics.hpp"
#include "harness/report.hpp"

namespace h = flextrack::validation::harness;
namespace fs = flextrack::validation::series;
using h::num;

namespace {

std::string g(double v) { return num(v, 6); }

// Column `name` of a run, as a vector.
Eigen::VectorXd column(const flextrack::RunResult& r, const std::string& name) {
  for (std::size_t j = 0; j < r.columns.size(); ++j)
    if (r.columns[j] == name) {
      Eigen::VectorXd v(r.rows.size());
      for (std::size_t i = 0; i < r.rows.size(); ++i) v[i] = r.rows[i][j];
      return v;
    }
  throw std::runtime_error("no column '" + name + "'");
}

flextrack::RunResult runScene(const flextrack::Scene& sc) {
  const flextrack::ReducedModel model(sc.model);
  flextrack::RunResult r = flextrack::simulate(model, sc.run);
  if (!r.ok) throw std::runtime_error(sc.path + ": run failed: " + r.message);
  return r;
}

// Example 2 run as the scene gives it, with every structure DOF probed: total tip values and
// elastic tip values (total minus its M-orthogonal projection on the rigid-body modes).
struct TrussRun {
  Eigen::VectorXd tau, left, right, left_el, right_el;
};

TrussRun runTruss(flextrack::Scene sc) {
  const flextrack::FeModel& st = sc.model.structure;
  const int n = st.numDofs();
  sc.run.probes.clear();
  for (int node = 0; node < st.numNodes(); ++node)
    for (int c : {flextrack::Ux, flextrack::Uy, flextrack::Rz})
      if (st.dof(node, c) >= 0) {
        flextrack::Probe p;
        p.kind = flextrack::Probe::Kind::StructureDof;
        p.node = node;
        p.component = c;
        p.label = "d" + std::to_string(st.dof(node, c));
        sc.run.probes.push_back(p);
      }
  sc.run.energy = false;
  const flextrack::RunResult r = runScene(sc);
  Eigen::MatrixXd q(r.rows.size(), n);
  for (const flextrack::Probe& p : sc.run.probes) {
    const int d = st.dof(p.node, p.component);
    q.col(d) = column(r, p.label + (p.component == flextrack::Rz ? " [rad]" : " [m]"));
  }
  // Rigid modes: the zero eigenvalues of (K, M), dense (degenerate: only their span matters).
  const Eigen::MatrixXd M(st.M), K(st.K);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
  int nr = 0;
  while (nr < n && std::abs(es.eigenvalues()[nr]) <= 1e-10 * es.eigenvalues().cwiseAbs().maxCoeff()) ++nr;
  if (nr != 3) throw std::runtime_error("expected 3 rigid-body modes of the planar truss, found " + std::to_string(nr));
  const Eigen::MatrixXd Pr = es.eigenvectors().leftCols(nr);
  const Eigen::MatrixXd el = q - (q * M * Pr) * Pr.transpose();  // rows: q - Pr Pr^T M q
  TrussRun t;
  t.tau = column(r, "tau [-]");
  const int dl = st.dof(21, flextrack::Uy), dr = st.dof(41, flextrack::Uy);
  t.left = q.col(dl);
  t.right = q.col(dr);
  t.left_el = el.col(dl);
  t.right_el = el.col(dr);
  return t;
}

// Fig. 3: example 1 scenes as given (self-weight, static start, 12 modes, 4000 steps).
std::string fig3(const std::string& root, const std::string& out) {
  auto path = [&](double a, double mu, double gm) {
    return root + "/reference_models/example1_alpha" + g(a) + "_mu" + g(mu) + "_gamma" + g(gm) + ".json";
  };
  struct Panel { std::string title; std::vector<std::array<double, 3>> runs; };
  const std::vector<Panel> panels = {
      {"(a) mu = 0.2, gamma = 0: two speeds", {{0.25, 0.2, 0}, {0.5, 0.2, 0}}},
      {"(b) alpha = 0.5, gamma = 0: mass ratio", {{0.5, 0, 0}, {0.5, 0.2, 0}, {0.5, 0.5, 0}}},
      {"(c) alpha = 0.25, mu = 0.5: wheel spacing", {{0.25, 0.5, 0}, {0.25, 0.5, 0.1}, {0.25, 0.5, 0.2}}},
      {"(d) alpha = 0.5, mu = 0.5: wheel spacing", {{0.5, 0.5, 0}, {0.5, 0.5, 0.1}, {0.5, 0.5, 0.2}}}};
  std::string plot = "set multiplot layout 2,2 title 'Fig. 3: midspan deflection w/l, pinned-pinned beam, self-weight and vehicle'\n"
                     "set xlabel 'tau = v t / l'\nset ylabel 'w(l/2) / l'\nset key bottom left\n";
  h::Table t{{"alpha", "mu", "gamma", "min w(l/2)/l", "at tau", "static self-weight w/l"}};
  for (std::size_t k = 0; k < panels.size(); ++k) {
    plot += "set title '" + panels[k].title + "'\nplot";
    for (std::size_t i = 0; i < panels[k].runs.size(); ++i) {
      const auto [a, mu, gm] = panels[k].runs[i];
      const flextrack::Scene sc = flextrack::loadScene(path(a, mu, gm));
      const flextrack::RunResult r = runScene(sc);
      const Eigen::VectorXd tau = column(r, "tau [-]"), w = column(r, "midspan [m]") / sc.scales.length;
      const std::string name = "fig3_alpha" + g(a) + "_mu" + g(mu) + "_gamma" + g(gm);
      h::writeColumns(out + "/" + name + ".csv", {"tau", "w/l"}, {tau, w});
      plot += std::string(i ? "," : "") + " '" + name + ".csv' u 1:2 w l t 'alpha=" + g(a) + " mu=" + g(mu) + " gamma=" + g(gm) + "'";
      Eigen::Index imin;
      const double wmin = w.minCoeff(&imin);
      t.add({g(a), g(mu), g(gm), num(wmin, 4), num(tau[imin], 3), num(w[0], 4)});
    }
    plot += "\n";
  }
  h::gnuplot(out, "fig3", plot + "unset multiplot\n");
  return "### Fig. 3 (example 1)\n\nThe reference scenes reference_models/example1_alpha*_mu*_gamma*.json as given: "
         "l = 20 m, 40 elements, 12 modes, 1% modal damping, gravity on the beam and the wheels, start in static "
         "equilibrium (self-weight sag, front wheel on the left support), end when the rear wheel leaves. "
         "mu = 0 is the moving force (wheel inertia dropped, weight kept). w is the total midspan deflection "
         "(self-weight sag included), negative down.\n\n![Fig. 3](fig3.png)\n\n" + t.markdown() + "\n";
}

// Fig. 4: example 2 scenes, plus a massless vehicle (mu -> 0).
std::string fig4(const std::string& root, const std::string& out) {
  h::Table t{{"alpha", "mu", "left tip min/max w/l (total)", "right tip min/max w/l (total)",
              "left tip min/max (elastic)", "right tip min/max (elastic)"}};
  std::string plot = "set multiplot layout 2,2 title 'Fig. 4: free-free truss tips, TOTAL lateral displacement w/l (rigid-body motion included)'\n"
                     "set xlabel 'tau = v t / l'\nset ylabel 'w / l'\nset key bottom left\n";
  std::string plot_el = "set multiplot layout 2,2 title 'Fig. 4 (elastic part): tips minus the rigid-body motion (M-orthogonal projection)'\n"
                        "set xlabel 'tau = v t / l'\nset ylabel 'w_elastic / l'\nset key bottom left\n";
  struct P { const char* title; double a; const char* tip; };
  const P panels[4] = {{"(a) right tip, alpha = 0.2", 0.2, "right"}, {"(b) left tip, alpha = 0.2", 0.2, "left"},
                       {"(c) left tip, alpha = 0.4", 0.4, "left"}, {"(d) right tip, alpha = 0.4", 0.4, "right"}};
  for (double a : {0.2, 0.4})
    for (double mu : {0.0, 0.1, 0.5, 1.0}) {
      flextrack::Scene sc = flextrack::loadScene(root + "/reference_models/example2_alpha" + g(a) + "_mu" + g(mu == 0 ? 0.1 : mu) + ".json");
      if (mu == 0) sc.model.vehicle.M *= 1e-9;  // mu = 1e-10: the massless limit
      const TrussRun r = runTruss(sc);
      const double L = sc.scales.length;
      const std::string name = "fig4_alpha" + g(a) + "_mu" + g(mu);
      h::writeColumns(out + "/" + name + ".csv", {"tau", "left/l", "right/l", "left_elastic/l", "right_elastic/l"},
                      {r.tau, r.left / L, r.right / L, r.left_el / L, r.right_el / L});
      auto mm = [&](const Eigen::VectorXd& v) { return num(v.minCoeff() / L, 3) + " / " + num(v.maxCoeff() / L, 3); };
      t.add({g(a), mu == 0 ? "1e-10" : g(mu), mm(r.left), mm(r.right), mm(r.left_el), mm(r.right_el)});
    }
  for (const P& p : panels) {
    const int c = std::string(p.tip) == "left" ? 2 : 3;
    plot += "set title '" + std::string(p.title) + "'\nplot";
    plot_el += "set title '" + std::string(p.title) + "'\nplot";
    int i = 0;
    for (double mu : {0.0, 0.1, 0.5, 1.0}) {
      const std::string f = "'fig4_alpha" + g(p.a) + "_mu" + g(mu) + ".csv'";
      const std::string lab = " w l t 'mu=" + std::string(mu == 0 ? "0 (1e-10)" : g(mu)) + "'";
      plot += std::string(i ? "," : "") + " " + f + " u 1:" + std::to_string(c) + lab;
      plot_el += std::string(i ? "," : "") + " " + f + " u 1:" + std::to_string(c + 2) + lab;
      ++i;
    }
    plot += "\n";
    plot_el += "\n";
  }
  h::gnuplot(out, "fig4", plot + "unset multiplot\n");
  h::gnuplot(out, "fig4_elastic", plot_el + "unset multiplot\n");
  return "### Fig. 4 (example 2)\n\nreference_models/example2_*.json as given (calibrated truss, 15 modes, no gravity, "
         "no damping, initially in its first free-free mode with largest displacement l/100, the mass starting on the "
         "deflected left tip of the top chord). mu = 0 is the mu = 0.1 scene with the vehicle mass scaled by 1e-9. "
         "Tip values in fig4.png are TOTAL lateral displacements of the top-chord end nodes: the mass pushes the truss "
         "sideways and rotates it, and this rigid-body motion is as large as the vibration. fig4_elastic.png removes "
         "the rigid-body part (the projection on the three rigid-body modes, q - Phi_r Phi_r^T M q).\n\n"
         "![Fig. 4](fig4.png)\n\n![Fig. 4 elastic](fig4_elastic.png)\n\n" + t.markdown() + "\n";
}

// Fig. 5: truss against the equivalent free-free beam (series), mu = 0.5.
std::string fig5(const std::string& root, const std::string& out) {
  h::Table t{{"alpha", "tip", "max |truss - beam| / max|beam| (total)", "same, elastic part"}};
  std::string plot = "set multiplot layout 2,2 title 'Fig. 5: truss (reduced model) against the equivalent free-free beam (series), mu = 0.5'\n"
                     "set xlabel 'tau = v t / l'\nset ylabel 'w / l'\nset key bottom left\n";
  for (double a : {0.2, 0.4}) {
    const h::Case c{"ex2", "reference_models/example2_alpha" + g(a) + "_mu0.5.json", 2, a, 0.5, 0};
    const h::Prepared p = h::prepare(c, root);
    const TrussRun tr = runTruss(p.scene);
    Eigen::MatrixXd el;
    const h::History beam = h::runSeries(p, 32, tr.left[0], &el);
    const double L = p.length;
    const std::string name = "fig5_alpha" + g(a);
    h::writeColumns(out + "/" + name + ".csv",
                    {"tau", "truss_left/l", "beam_left/l", "truss_right/l", "beam_right/l", "truss_left_el/l",
                     "beam_left_el/l", "truss_right_el/l", "beam_right_el/l"},
                    {tr.tau, tr.left / L, beam.probes.col(0) / L, tr.right / L, beam.probes.col(1) / L,
                     tr.left_el / L, el.col(0) / L, tr.right_el / L, el.col(1) / L});
    t.add({g(a), "left", num(h::historyError(tr.left, beam.probes.col(0)).max_rel),
           num(h::historyError(tr.left_el, el.col(0)).max_rel)});
    t.add({g(a), "right", num(h::historyError(tr.right, beam.probes.col(1)).max_rel),
           num(h::historyError(tr.right_el, el.col(1)).max_rel)});
    const std::string f = "'" + name + ".csv'";
    plot += "set title 'alpha = " + g(a) + ", total'\nplot " + f + " u 1:2 w l t 'truss left', " + f +
            " u 1:3 w l dt 2 t 'beam left', " + f + " u 1:4 w l t 'truss right', " + f + " u 1:5 w l dt 2 t 'beam right'\n";
    plot += "set title 'alpha = " + g(a) + ", elastic part'\nplot " + f + " u 1:6 w l t 'truss left', " + f +
            " u 1:7 w l dt 2 t 'beam left', " + f + " u 1:8 w l t 'truss right', " + f + " u 1:9 w l dt 2 t 'beam right'\n";
  }
  h::gnuplot(out, "fig5", plot + "unset multiplot\n");
  return "### Fig. 5 (truss against the equivalent free-free beam)\n\nBeam: uniform free-free Euler-Bernoulli beam "
         "with the truss's length, mass and first flexible frequency (EI = rho (omega_1 / beta_1^2)^2), moving-mass "
         "Galerkin series with 32 flexible modes and the two rigid-body modes, starting in its first mode with the "
         "truss's initial left-tip value. Total and elastic (flexible modes only) displacements. The two are "
         "different structures: the difference measures how beam-like the calibrated truss is.\n\n"
         "![Fig. 5](fig5.png)\n\n" + t.markdown() + "\n";
}

// Classical dynamic amplification of a moving force.
std::string movingForceDaf(const std::string& root, bool quick) {
  const flextrack::Scene base = flextrack::loadScene(root + "/reference_models/example1_alpha0.5_mu0_gamma0.json");
  std::ifstream in(root + "/reference_models/example1_alpha0.5_mu0_gamma0.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const double EI = j["structure"]["E"].get<double>() * j["structure"]["I"].get<double>();
  const double rho = j["structure"]["mass_per_length"].get<double>();
  const double L = base.scales.length, W = base.wheel_weights.at(0);
  const double w_st = W * L * L * L / (48 * EI);
  fs::PinnedBeam b{L, EI, rho, 0.0};
  h::Table t{{"alpha", "series 1 mode: crossing / overall", "reduced m1 = 1: crossing / overall",
              "series 60 terms: crossing / overall", "reduced m1 = 32: crossing / overall"}};
  std::vector<double> alphas = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.62, 0.7, 0.8, 0.9, 1.0};
  if (quick) alphas = {0.25, 0.5, 0.62, 1.0};
  for (double a : alphas) {
    const double v = b.speedForAlpha(a), T1 = 2 * std::numbers::pi / b.omega(1);
    const double t_exit = L / v, t_end = t_exit + T1;
    const int nt = 2001;
    Eigen::VectorXd tt(nt);
    for (int i = 0; i < nt; ++i) tt[i] = t_end * i / (nt - 1);
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.5 * L);
    auto daf = [&](const Eigen::VectorXd& w, const Eigen::VectorXd& tv) {
      double c = 0, o = 0;
      for (Eigen::Index i = 0; i < w.size(); ++i) {
        o = std::max(o, std::abs(w[i]));
        if (tv[i] <= t_exit) c = std::max(c, std::abs(w[i]));
      }
      return num(c / w_st, 4) + " / " + num(o / w_st, 4);
    };
    const Eigen::VectorXd s1 = fs::movingForceDeflection(b, -W, v, x, tt, 1).col(0);
    const Eigen::VectorXd s60 = fs::movingForceDeflection(b, -W, v, x, tt, 60).col(0);
    std::string red[2];
    for (int k = 0; k < 2; ++k) {
      flextrack::Scene sc = base;
      sc.model.structure_modes = k == 0 ? 1 : 32;
      sc.model.structure_damping = flextrack::DampingSpec{};  // undamped, as the classical curve
      sc.model.gravity.setZero();
      sc.model.loads = {{flextrack::NodalLoad::Body::Vehicle, sc.model.wheels[0].node, flextrack::Uy, -W, {}}};
      sc.run.initial.kind = flextrack::InitialState::Kind::Rest;
      sc.run.motion = flextrack::makeConstantSpeed(0.0, v);
      sc.model.rails[0].exit_length = v * T1 + L;  // the free vibration after the exit
      sc.run.t_end = t_end;
      sc.run.output_dt = t_end / (nt - 1);
      sc.run.integrator.dt = t_end / 16000;
      sc.run.tau_speed = v;
      const flextrack::RunResult r = runScene(sc);
      red[k] = daf(column(r, "midspan [m]"), column(r, "t [s]"));
    }
    t.add({g(a), daf(s1, tt), red[0], daf(s60, tt), red[1]});
  }
  return "### Classical numbers: dynamic amplification of a moving force\n\n"
         "Definition here: DAF = max |w(l/2, t)| / (P l^3 / (48 EI)), undamped pinned-pinned beam, constant force P "
         "at constant speed, beam at rest before; *crossing* = max while the force is on the beam, *overall* = max "
         "over the crossing and one fundamental period after. Series: the closed-form moving-force modal series "
         "(Fryba 1999, Ch. 1) with 1 and 60 sine terms; reduced: the library's model of the 40-element FE beam "
         "(moving-force scene, damping removed, gravity only on the wheel) with 1 and 32 modes, generalized-alpha "
         "with 16000 steps. Literature: the classical value DAF ~ 1.74 near alpha ~ 0.62 (L. Fryba, Vibration of "
         "Solids and Structures under Moving Loads, 3rd ed., 1999, Ch. 1) is the ONE-term (first mode) solution, "
         "maximum of the midspan deflection over the whole motion; compare it with the one-mode columns. The value "
         "is quoted as the literature gives it; the book was not consulted here.\n\n" + t.markdown() + "\n";
}

// The command line: --quick | --full, --root, --out.
struct Arguments {
  bool quick = true;
  std::string root = ".", out;
  std::string only;  ///< "" = every section; "coach_train": the trains of coaches alone
};

Arguments parseArguments(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string v = argv[i];
    if (v == "--quick") a.quick = true;
    else if (v == "--full") a.quick = false;
    else if (v == "--root" && i + 1 < argc) a.root = argv[++i];
    else if (v == "--out" && i + 1 < argc) a.out = argv[++i];
    else if (v == "--only" && i + 1 < argc && std::string(argv[i + 1]) == "coach_train") a.only = argv[++i];
    else throw std::invalid_argument("unknown argument '" + v + "'");
  }
  if (a.out.empty()) a.out = a.root + "/docs/validation/" + (a.quick ? "quick" : "full");
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args = parseArguments(argc, argv);
    const std::string& root = args.root;
    const std::string& out = args.out;
    std::filesystem::create_directories(out);
    const auto t_all = std::chrono::steady_clock::now();
    std::string md = "## The paper's figures from its parameters\n\n";
    if (args.only.empty()) {
      md += fig3(root, out);
      md += fig4(root, out);
      md += fig5(root, out);
      md += movingForceDaf(root, args.quick);
    }
    bool coaches_ok = true;
    md += h::coachTrainSection(root, out, coaches_ok);
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
    md += "Figures run time: " + num(total, 4) + " s.\n";
    h::writeText(out + "/figures.md", md);
    std::fprintf(stderr, "validate_figures: wrote %s/figures.md in %.1f s\n", out.c_str(), total);
    if (!coaches_ok) {
      std::fprintf(stderr, "validate_figures: a coach-train check failed (coach_train.csv)\n");
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "validate_figures: %s\n", e.what());
    return 2;
  }
}
