// tight_error: one example-1 case of the validation matrix at tight error, without the rest of
// the matrix: the Simbody reference (or one saved by an earlier call), then reduced runs with
// the integrators asked for, each with its CPU time (median of --repeats) and its deflection
// error against the reference (max over midspan and quarter span of max_t |w - w_ref| / max|w_ref|,
// as validate's "defl. err").
//
// usage: tight_error ALPHA MU GAMMA [--root DIR] [--elements N] [--ref ACCURACY] [--repeats N]
//                    [--save-ref FILE] [--load-ref FILE] [--ref-run RUN] [--simbody ACCURACY]... RUN...
//   --ref-run RUN: the reference is that reduced run (not Simbody): the integrators' own
//                  convergence, without the difference between the two models.
//   RUN: gauss:S:STEPS | radau:S:STEPS | ga:STEPS | rk8pd:TOL, all with every mode kept
//        (m1 = all), or with :m1=M appended; file:PATH, a history saved by --save-ref.
// Exit status 0 when every run completed.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "harness/cases.hpp"
#include "harness/metrics.hpp"
#include "harness/report.hpp"

namespace h = flextrack::validation::harness;
namespace fv = flextrack::validation;

namespace {

double deflectionError(const h::History& x, const h::History& ref) {
  double e = 0;
  for (Eigen::Index j = 0; j < ref.probes.cols(); ++j)
    e = std::max(e, h::historyError(x.probes.col(j), ref.probes.col(j)).max_rel);
  return e;
}

void save(const h::History& r, const std::string& path) {
  std::ofstream out(path);
  out.precision(17);
  out << r.t.size() << " " << r.probes.cols() << " " << r.seconds << "\n";
  for (Eigen::Index i = 0; i < r.t.size(); ++i) {
    out << r.t[i];
    for (Eigen::Index j = 0; j < r.probes.cols(); ++j) out << " " << r.probes(i, j);
    out << "\n";
  }
}

h::History load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  h::History r;
  long n = 0, np = 0;
  in >> n >> np >> r.seconds;
  r.t.resize(n);
  r.probes.resize(n, np);
  for (long i = 0; i < n; ++i) {
    in >> r.t[i];
    for (long j = 0; j < np; ++j) in >> r.probes(i, j);
  }
  if (!in) throw std::runtime_error(path + ": truncated");
  return r;
}

using h::timed;

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 4) throw std::invalid_argument("usage: tight_error ALPHA MU GAMMA [options] RUN...");
    const double alpha = std::stod(argv[1]), mu = std::stod(argv[2]), gm = std::stod(argv[3]);
    std::string root = ".", save_ref, load_ref, ref_run;
    int elements = 0, repeats = 3;
    double ref_acc = 1e-9;
    std::vector<double> simbody;
    std::vector<std::string> runs;
    for (int i = 4; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&] {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return std::string(argv[++i]);
      };
      if (a == "--root") root = next();
      else if (a == "--elements") elements = std::stoi(next());
      else if (a == "--ref") ref_acc = std::stod(next());
      else if (a == "--repeats") repeats = std::stoi(next());
      else if (a == "--save-ref") save_ref = next();
      else if (a == "--load-ref") load_ref = next();
      else if (a == "--ref-run") ref_run = next();
      else if (a == "--simbody") simbody.push_back(std::stod(next()));
      else runs.push_back(a);
    }
    auto g = [](double v) { return h::num(v, 6); };
    const std::string tag = "alpha" + g(alpha) + "_mu" + g(mu) + "_gamma" + g(gm);
    h::Case c{"ex1_" + tag, "reference_models/example1_" + tag + ".json", 1, alpha, mu, gm, elements};
    const h::Prepared p = h::prepare(c, root);
    const double span = p.scene.run.t_end - p.scene.run.t_start;
    auto sim = [&](double acc) {
      fv::FullOrderOptions o;
      o.accuracy = acc;
      o.integrator = "rkm";
      return o;
    };
    auto options = [&](const std::string& spec, int& m1) {
      std::vector<std::string> f;
      std::stringstream ss(spec);
      for (std::string x; std::getline(ss, x, ':');) f.push_back(x);
      m1 = p.dofs;
      if (!f.empty() && f.back().rfind("m1=", 0) == 0) m1 = std::stoi(f.back().substr(3)), f.pop_back();
      flextrack::IntegratorOptions io = p.scene.run.integrator;
      if (f.size() == 3 && (f[0] == "gauss" || f[0] == "radau")) {
        io.kind = f[0] == "gauss" ? flextrack::IntegratorKind::Gauss : flextrack::IntegratorKind::Radau;
        io.stages = std::stoi(f[1]);
        io.dt = span / std::stod(f[2]);
      } else if (f.size() == 2 && f[0] == "ga") {
        io.kind = flextrack::IntegratorKind::GeneralizedAlpha;
        io.dt = span / std::stod(f[1]);
      } else if (f.size() == 2 && f[0] == "rk8pd") {
        io.kind = flextrack::IntegratorKind::RungeKutta8;
        io.rtol = io.atol = std::stod(f[1]);
      } else {
        throw std::invalid_argument("run '" + spec + "': expected gauss:S:STEPS, radau:S:STEPS, ga:STEPS or rk8pd:TOL");
      }
      return io;
    };
    h::History ref;
    if (!ref_run.empty()) {
      int m1 = 0;
      const flextrack::IntegratorOptions io = options(ref_run, m1);
      ref = h::runReduced(p, m1, io, 1e12);
    } else {
      ref = load_ref.empty() ? h::runSimbody(p, sim(ref_acc)) : load(load_ref);
    }
    if (!ref.ok) throw std::runtime_error("Simbody reference failed: " + ref.message);
    if (!save_ref.empty()) save(ref, save_ref);
    std::printf("# %s, %d structure DOFs, crossing %.6g s; reference Simbody rkm accuracy %g (%s), CPU %.3g s\n",
                c.name.c_str(), p.dofs, span, ref_acc,
                ref_run.empty() ? (load_ref.empty() ? "run here" : load_ref.c_str()) : ("NOT Simbody: reduced " + ref_run).c_str(),
                ref.seconds);
    std::printf("# method | setting | steps | median CPU [s] | defl. err vs reference\n");
    bool ok = true;
    for (double acc : simbody) {
      const h::History r = h::runSimbody(p, sim(acc));
      std::printf("Simbody | accuracy=%g | %ld | %.4g | %.3g\n", acc, r.steps, r.seconds, r.ok ? deflectionError(r, ref) : NAN);
      ok = ok && r.ok;
    }
    for (const std::string& spec : runs) {
      if (spec.rfind("file:", 0) == 0) {  // a saved history (--save-ref), e.g. Simbody's against a reduced reference
        const h::History r = load(spec.substr(5));
        std::printf("saved | %s | | | %.3g\n", spec.c_str(), deflectionError(r, ref));
        continue;
      }
      int m1 = p.dofs;
      const flextrack::IntegratorOptions io = options(spec, m1);
      const h::History r = timed(repeats, [&] { return h::runReduced(p, m1, io, 1e12); });
      if (!r.ok) std::printf("# %s failed: %s\n", spec.c_str(), r.message.c_str());
      else std::printf("reduced | %s m1=%d | %ld | %.4g | %.3g\n", spec.c_str(), m1, r.steps, r.seconds, deflectionError(r, ref));
      std::fflush(stdout);
      ok = ok && r.ok;
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tight_error: %s\n", e.what());
    return 2;
  }
}
