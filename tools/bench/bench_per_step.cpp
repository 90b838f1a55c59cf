/// @file
/// Benchmark: the per-step cost of the reduced model must not grow with the finite-element
/// model: nothing per step may scale with n_1 or n_2, the DOF counts of the two FE models.
///
/// Pinned-pinned planar beams of 1e2, 1e3 and 1e4 elements, the same m1 modes kept, a point
/// mass crossing at constant speed with gravity. For each size it times
///   - the precompute: ReducedModel construction (eigen-solve, constant blocks, rail tables);
///   - flextrack::evaluate() alone (Eq. 62 at one s), and
///   - one generalized-alpha step (makeIntegrator; the step evaluates Eq. 62 once and factorizes
///     the m1 x m1 iteration matrix),
/// each as the median over repeated batches of many calls, and prints them with the ratios to
/// the 1e2 baseline measured in the same process. The wheel sweeps the whole span during the
/// timed steps, so a rail lookup that searched the elements would show up here.
///
/// Usage: bench_per_step [--m1 N] [--steps N] [--repeats N] [--elements N,N,...] [--check RATIO]
///   --elements: the mesh sizes (default 100,1000,10000; the first is the baseline);
///   --check RATIO: exit 1 if a per-step ratio exceeds RATIO (default: report only).
/// Wall-clock figures on a shared machine are noisy; tools/bench/callgrind_per_step.sh counts
/// the instructions of one step instead (repeatable).

#include <flextrack/fe/fe_model.hpp>
#include <flextrack/integrators/integrator.hpp>
#include <flextrack/track/motion.hpp>
#include <flextrack/algorithm/evaluate.hpp>
#include <flextrack/model/reduced_model.hpp>
#include <flextrack/simulation/simulation.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Eq. (62) with s = s(t) prescribed, as the integrator sees it. evaluate() fills the
/// workspace; the copy into the integrator's buffers is m x m, independent of the FE size.
class ReducedSystem final : public flextrack::SecondOrderSystem {
 public:
  ReducedSystem(const flextrack::ReducedModel& model, flextrack::Workspace& ws,
                const flextrack::MotionProfile& motion)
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
  const flextrack::ReducedModel& model_;
  flextrack::Workspace& ws_;
  const flextrack::MotionProfile& motion_;
};

struct Options {
  int m1 = 16;
  int steps = 2000;   // per timed batch
  int repeats = 15;   // batches; the median is reported
  double check = 0;   // 0: report only
  std::vector<int> elements = {100, 1000, 10000};
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(name) + " needs a value");
      return std::string(argv[++i]);
    };
    if (a == "--m1") o.m1 = std::stoi(value("--m1"));
    else if (a == "--steps") o.steps = std::stoi(value("--steps"));
    else if (a == "--repeats") o.repeats = std::stoi(value("--repeats"));
    else if (a == "--check") o.check = std::stod(value("--check"));
    else if (a == "--elements") {
      o.elements.clear();
      const std::string list = value("--elements");
      for (std::size_t pos = 0; pos <= list.size();) {
        const std::size_t comma = std::min(list.find(',', pos), list.size());
        o.elements.push_back(std::stoi(list.substr(pos, comma - pos)));
        pos = comma + 1;
      }
    }
    else if (a == "--help" || a == "-h") {
      std::printf("usage: bench_per_step [--m1 N] [--steps N] [--repeats N] [--elements N,N,...] "
                  "[--check RATIO]\n");
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown argument '" + a + "'");
    }
  }
  if (o.m1 < 1 || o.steps < 1 || o.repeats < 1 || o.check < 0)
    throw std::invalid_argument("--m1, --steps, --repeats must be >= 1 and --check >= 0");
  for (int e : o.elements)
    if (e < 2) throw std::invalid_argument("--elements: found " + std::to_string(e) + ", expected >= 2");
  return o;
}

struct Row {
  int elements = 0;
  int dofs = 0;
  double build_s = 0;        // ReducedModel construction, wall clock
  double evaluate_us = 0;    // median per call
  double step_us = 0;        // median per generalized-alpha step
};

Row measure(int elements, const Options& o) {
  // A steel box girder, 100 m, pinned-pinned; a 20 t point mass (mu ~ 0.13).
  const double length = 100.0, dt = 1e-3;
  flextrack::BeamSection section;
  section.E = 210e9;
  section.A = 0.2;
  section.Iz = 0.5;
  section.rho = 7850;

  flextrack::ModelSpec spec;
  spec.structure = flextrack::makeBeam(2, length, elements, section,
                                       flextrack::MassKind::Consistent,
                                       flextrack::BeamEnds::PinnedPinned);
  spec.structure_modes = o.m1;
  spec.structure_damping.kind = flextrack::DampingSpec::Kind::Modal;
  spec.structure_damping.ratio = 0.01;
  spec.vehicle = flextrack::makePointMass(2, 2e4, Eigen::Vector3d::Zero());
  flextrack::Rail rail;
  for (int e = 0; e < elements; ++e) rail.elements.push_back(e);
  spec.rails = {rail};
  spec.wheels = {flextrack::Wheel{0, 0}};
  spec.gravity = Eigen::Vector3d(0, -9.81, 0);

  Row row;
  row.elements = elements;
  row.dofs = spec.structure.numDofs();
  const Clock::time_point t0 = Clock::now();
  const flextrack::ReducedModel model(std::move(spec));
  row.build_s = secondsSince(t0);

  // Warm-up plus the timed batches sweep the span once, ending short of the far support.
  const long total = static_cast<long>(o.repeats + 1) * o.steps;
  const double speed = 0.98 * length / (2.0 * total * dt);  // evaluate and step sweeps
  const std::shared_ptr<const flextrack::MotionProfile> motion =
      flextrack::makeConstantSpeed(0.005 * length, speed);
  flextrack::Workspace ws(model);
  const double t_end = 2.0 * total * dt;
  ws.terms = flextrack::termsForRun(model, *motion, 0.0, t_end);

  // evaluate() alone.
  std::vector<double> per_call;
  double sink = 0;
  double t = 0;
  for (int r = 0; r <= o.repeats; ++r) {
    const Clock::time_point start = Clock::now();
    for (int k = 0; k < o.steps; ++k, t += dt) {
      flextrack::evaluate(model, ws, motion->s(t), motion->sDot(t), motion->sDdot(t), t);
      sink += ws.F(0);
    }
    if (r > 0) per_call.push_back(secondsSince(start) / o.steps);  // batch 0 warms up
  }
  row.evaluate_us = 1e6 * median(per_call);

  // One generalized-alpha step per advanceTo, from rest, continuing the sweep.
  flextrack::IntegratorOptions io;
  io.kind = flextrack::IntegratorKind::GeneralizedAlpha;
  io.dt = dt;
  io.rho_inf = 0.9;
  std::unique_ptr<flextrack::Integrator> integrator = flextrack::makeIntegrator(io);
  ReducedSystem system(model, ws, *motion);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.size());
  integrator->initialize(system, t, zero, zero);
  std::vector<double> per_step;
  for (int r = 0; r <= o.repeats; ++r) {
    const Clock::time_point start = Clock::now();
    for (int k = 0; k < o.steps; ++k) {
      const flextrack::StepStatus status = integrator->advanceTo(integrator->t() + dt);
      if (!status.ok) throw std::runtime_error("step failed: " + status.message);
    }
    if (r > 0) per_step.push_back(secondsSince(start) / o.steps);
  }
  row.step_us = 1e6 * median(per_step);
  sink += integrator->d()(0);
  if (!std::isfinite(sink)) throw std::runtime_error("non-finite state");
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    std::printf("bench_per_step: pinned-pinned planar beam, point mass, m1 = %d, "
                "median of %d batches x %d calls\n\n",
                o.m1, o.repeats, o.steps);
    std::vector<Row> rows;
    for (int elements : o.elements) rows.push_back(measure(elements, o));

    const Row& base = rows.front();
    std::printf("%9s %7s %10s %9s %13s %9s %10s %9s\n", "elements", "dofs", "build [s]",
                "build x", "evaluate [us]", "eval x", "step [us]", "step x");
    double worst = 0;
    for (const Row& r : rows) {
      const double eval_ratio = r.evaluate_us / base.evaluate_us;
      const double step_ratio = r.step_us / base.step_us;
      worst = std::max({worst, eval_ratio, step_ratio});
      std::printf("%9d %7d %10.4f %9.2f %13.3f %9.2f %10.3f %9.2f\n", r.elements, r.dofs,
                  r.build_s, r.build_s / base.build_s, r.evaluate_us, eval_ratio, r.step_us,
                  step_ratio);
    }
    std::printf("\nlargest per-step ratio against %d elements: %.2f "
                "(flat means ~1 while the model grows 100x)\n",
                base.elements, worst);
    if (o.check > 0 && worst > o.check) {
      std::printf("FAIL: per-step cost grows with the structure (ratio %.2f > %.2f)\n", worst,
                  o.check);
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_per_step: %s\n", e.what());
    return 2;
  }
}
