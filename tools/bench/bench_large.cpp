/// @file
/// Benchmark of the reduction at scale: a long space-frame deck
/// (makeSpaceFrameDeck: 3 x 2 nodes per station, 36 DOFs a station, all 3D beams, two rails on
/// the top chords) of a given size is written as Matrix Market + JSON mesh (the files a user
/// brings), then read back in a separate process and reduced, and the per-step cost is timed.
///
///   bench_large generate --dofs N --out DIR     write DIR/M.mtx, K.mtx, mesh.json, rails.json
///   bench_large measure DIR --m1 M [--steps S]  read, reduce, time steps; prints one line
///
/// `measure` prints: DOFs, m1, read time and peak RSS after the read (readFeModel, its checks
/// included), the precompute time (ReducedModel: eigen-solve and constant blocks) and the
/// process's peak RSS after it (getrusage), and the median per-step time of generalized-alpha
/// steps (the wheel crossing the whole deck; nothing per step depends on the FE size).
/// tools/bench/bench_large.sh runs the sizes and m1 values; docs/benchmarks.md has figures.

#include <flextrack/fe/fe_model.hpp>
#include <flextrack/integrators/integrator.hpp>
#include <flextrack/io/matrix_market.hpp>
#include <flextrack/track/motion.hpp>
#include <flextrack/common/progress.hpp>
#include <flextrack/model/reduced_model.hpp>
#include <flextrack/simulation/simulation.hpp>
#include <flextrack/linalg/sparse_cholesky.hpp>

#include "linalg/block_lanczos.hpp"  // lastSparseSolve(): the Ritz values, for --modes-out
#include "flextrack/algorithm/evaluate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
using namespace flextrack;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

constexpr int kNy = 3, kNz = 2;           // nodes across and levels
constexpr double kBay = 2.0, kCell = 2.0, kDepth = 1.5;

BeamSection member() {
  BeamSection s;  // steel tube-like member
  s.E = 210e9;
  s.G = 81e9;
  s.A = 4e-3;
  s.Iz = s.Iy = 2e-5;
  s.J = 4e-5;
  s.rho = 7850;
  return s;
}

// Lower triangle as a symmetric Matrix Market file (half the size of writeMatrixMarket's
// general layout).
void writeSymmetric(const std::string& path, const Eigen::SparseMatrix<double>& A) {
  std::ofstream out(path);
  long long nnz = 0;
  for (int c = 0; c < A.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
      if (it.row() >= c && it.value() != 0) ++nnz;
  out << "%%MatrixMarket matrix coordinate real symmetric\n% bench_large space-frame deck\n"
      << A.rows() << ' ' << A.cols() << ' ' << nnz << '\n';
  out.precision(17);
  for (int c = 0; c < A.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
      if (it.row() >= c && it.value() != 0) out << it.row() + 1 << ' ' << c + 1 << ' ' << it.value() << '\n';
  if (!out) throw std::runtime_error("writing " + path + " failed");
}

int generate(long dofs, const std::string& dir) {
  const int bays = std::max(1, static_cast<int>(std::lround(static_cast<double>(dofs) / (6 * kNy * kNz)))) - 1;
  FeModel deck = makeSpaceFrameDeck(bays, kBay, kNy, kCell, kNz, kDepth, member(), MassKind::Consistent);
  std::filesystem::create_directories(dir);
  writeSymmetric(dir + "/M.mtx", deck.M);
  writeSymmetric(dir + "/K.mtx", deck.K);
  writeFeModel(deck, dir + "/M_general_unused.mtx", dir + "/K_general_unused.mtx", dir + "/mesh.json");
  std::filesystem::remove(dir + "/M_general_unused.mtx");
  std::filesystem::remove(dir + "/K_general_unused.mtx");
  std::ofstream(dir + "/rails.json") << "{\"bays\": " << bays << "}\n";
  std::printf("generated %s: %d bays, %d nodes, %d DOFs\n", dir.c_str(), bays, deck.numNodes(), deck.numDofs());
  return 0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

class ReducedSystem final : public SecondOrderSystem {
 public:
  ReducedSystem(const ReducedModel& model, Workspace& ws, const MotionProfile& motion)
      : model_(model), ws_(ws), motion_(motion) {}
  int size() const override { return model_.size(); }
  void evaluate(double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C,
                Eigen::Ref<Eigen::MatrixXd> K, Eigen::Ref<Eigen::VectorXd> F) override {
    flextrack::evaluate(model_, ws_, motion_.s(t), motion_.sDot(t), motion_.sDdot(t), t);
    M = ws_.M0;
    C = ws_.C;
    K = ws_.K;
    F = ws_.F;
  }

 private:
  const ReducedModel& model_;
  Workspace& ws_;
  const MotionProfile& motion_;
};

int measure(const std::string& dir, int m1, int steps, const std::string& modes_out) {
  int bays = 0;
  {
    std::ifstream in(dir + "/rails.json");
    std::string s((std::istreambuf_iterator<char>(in)), {});
    bays = std::stoi(s.substr(s.find(':') + 1));
  }
  const Clock::time_point t_read = Clock::now();
  FeModel deck = readFeModel(dir + "/M.mtx", dir + "/K.mtx", dir + "/mesh.json");
  const double read_s = secondsSince(t_read);
  const double read_rss = peakRssBytes();
  // Pinned at x = 0 (bottom nodes: translations), rollers at x = L (bottom nodes: Uy, Uz).
  std::vector<Support> sup;
  for (int j = 0; j < kNy; ++j) {
    Support a{j, {}}, b{bays * kNy * kNz + j, {}};
    a.fixed[Ux] = a.fixed[Uy] = a.fixed[Uz] = true;
    b.fixed[Uy] = b.fixed[Uz] = true;
    sup.push_back(a);
    sup.push_back(b);
  }
  applySupports(deck, sup);

  ModelSpec spec;
  spec.structure = std::move(deck);
  spec.structure_modes = m1;
  spec.structure_damping.kind = DampingSpec::Kind::Modal;
  spec.structure_damping.ratio = 0.01;
  const double length = kBay * bays;
  // Two wheels of a 20 t axle on the top outer chords (lines (0, top) and (ny-1, top)).
  Eigen::MatrixX3d wp(2, 3);
  wp << 0.0, 0.0, kDepth, 0.0, kCell * (kNy - 1), kDepth;
  spec.vehicle = makeWheelSet(3, Eigen::Vector2d(1e4, 1e4), wp);
  for (int line : {(kNz - 1) * kNy + 0, (kNz - 1) * kNy + kNy - 1}) {
    Rail r;
    for (int i = 0; i < bays; ++i) r.elements.push_back(line * bays + i);
    r.approach_length = r.exit_length = 1.0;
    spec.rails.push_back(r);
  }
  spec.wheels = {Wheel{0, 0}, Wheel{1, 1}};
  spec.gravity = Eigen::Vector3d(0, 0, -9.81);
  spec.prune_phi1 = true;  // as flextrack run does

  const Clock::time_point t_build = Clock::now();
  const ReducedModel model(std::move(spec));
  const double build_s = secondsSince(t_build);
  const double build_rss = peakRssBytes();

  // Generalized-alpha steps, the wheels sweeping the deck once over all batches.
  const double dt = 1e-3;
  const int repeats = 7;
  const long total = static_cast<long>(repeats + 1) * steps;
  const std::shared_ptr<const MotionProfile> motion = makeConstantSpeed(0.0, 0.98 * length / (total * dt));
  Workspace ws(model);
  ws.terms = termsForRun(model, *motion, 0.0, total * dt);
  IntegratorOptions io;
  io.kind = IntegratorKind::GeneralizedAlpha;
  io.dt = dt;
  io.rho_inf = 0.9;
  std::unique_ptr<Integrator> integrator = makeIntegrator(io);
  ReducedSystem system(model, ws, *motion);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.size());
  integrator->initialize(system, 0.0, zero, zero);
  std::vector<double> per_step;
  for (int r = 0; r <= repeats; ++r) {
    const Clock::time_point start = Clock::now();
    for (int k = 0; k < steps; ++k) {
      const StepStatus status = integrator->advanceTo(integrator->t() + dt);
      if (!status.ok) throw std::runtime_error("step failed: " + status.message);
    }
    if (r > 0) per_step.push_back(secondsSince(start) / steps);
  }
  if (!integrator->d().allFinite()) throw std::runtime_error("non-finite state");
  if (!modes_out.empty()) {
    // lambda and the (pruned) mode shapes, to compare two eigensolvers' modes (docs/benchmarks.md).
    std::ofstream os(modes_out);
    const Modes& md = model.structureModes();
    const Eigen::MatrixXd& rows = model.phi1b();  // phi_1 at the rail DOFs (the rest is pruned)
    os.precision(17);
    // Line 2: lambda after Rayleigh-Ritz (phi^T K phi); line 3: the Lanczos Ritz values.
    os << md.lambda.size() << ' ' << rows.rows() << '\n' << md.lambda.transpose() << '\n'
       << lastSparseSolve().ritz_lambda.transpose() << '\n' << rows << '\n';
    if (!os) throw std::runtime_error("cannot write " + modes_out);
  }
  // lambda_1's round-off floor and the spread of its two estimates as shares of it
  // (Modes::lambda_roundoff, lambda_spread): near 1 the model does not know its first frequency.
  const Modes& md = model.structureModes();
  auto share = [&](const Eigen::VectorXd& v) { return v.size() > 0 && md.lambda(0) > 0 ? v(0) / md.lambda(0) : 0.0; };
  std::printf("%9d %5d %9.2f %10s %12.2f %12s %12.2f   omega_1 %.4g rad/s, lambda_1 floor %.2g spread %.2g  (%s)\n",
              model.spec().structure.numDofs(), model.m1(), read_s, formatBytes(read_rss).c_str(), build_s,
              formatBytes(build_rss).c_str(), 1e6 * median(per_step), std::sqrt(md.lambda(0)),
              share(md.lambda_roundoff), share(md.lambda_spread), SparseCholesky::backend());
  return 0;
}

}  // namespace

/// `read DIR`: the time of each file's reader alone (readMatrixMarket of K and M, then the
/// whole readFeModel with its mesh and checks), for the text readers' cost at size.
int readOnly(const std::string& dir) {
  Clock::time_point t = Clock::now();
  const Eigen::SparseMatrix<double> K = readMatrixMarket(dir + "/K.mtx");
  const double k_s = secondsSince(t);
  t = Clock::now();
  const Eigen::SparseMatrix<double> M = readMatrixMarket(dir + "/M.mtx");
  const double m_s = secondsSince(t);
  t = Clock::now();
  const FeModel mesh = readMesh(dir + "/mesh.json");
  const double mesh_s = secondsSince(t);
  t = Clock::now();
  const FeModel deck = readFeModel(dir + "/M.mtx", dir + "/K.mtx", dir + "/mesh.json");
  const double all_s = secondsSince(t);
  std::printf("read %s: K.mtx %.2f s (%ld nonzeros), M.mtx %.2f s (%ld), mesh.json %.2f s (%d nodes), readFeModel %.2f s "
              "(%d DOFs; the rest is its checks: symmetry, Cholesky of M and of K + sigma M), peak RSS %.2f GB\n",
              dir.c_str(), k_s, static_cast<long>(K.nonZeros()), m_s, static_cast<long>(M.nonZeros()), mesh_s,
              mesh.numNodes(), all_s, deck.numDofs(), peakRssBytes() / 1e9);
  return 0;
}

int main(int argc, char** argv) {
  try {
    setProgressSink([](const std::string& line) { std::cerr << line << std::endl; });
    const std::vector<std::string> a(argv + 1, argv + argc);
    auto opt = [&](const std::string& name, const std::string& fallback) {
      for (std::size_t i = 0; i + 1 < a.size(); ++i)
        if (a[i] == name) return a[i + 1];
      return fallback;
    };
    if (a.size() >= 1 && a[0] == "generate") return generate(std::stol(opt("--dofs", "10000")), opt("--out", "deck"));
    if (a.size() >= 2 && a[0] == "measure")
      return measure(a[1], std::stoi(opt("--m1", "20")), std::stoi(opt("--steps", "500")), opt("--modes-out", ""));
    if (a.size() >= 2 && a[0] == "read") return readOnly(a[1]);
    if (a.size() >= 1 && a[0] == "header") {
      std::printf("%9s %5s %9s %10s %12s %12s %12s\n", "DOFs", "m1", "read [s]", "read RSS", "build [s]", "peak RSS",
                  "step [us]");
      return 0;
    }
    std::fprintf(stderr, "usage: bench_large generate --dofs N --out DIR | measure DIR --m1 M [--steps S] [--modes-out FILE] | read DIR | header\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_large: %s\n", e.what());
    return 1;
  }
}
