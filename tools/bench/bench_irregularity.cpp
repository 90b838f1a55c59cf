/// @file
/// Benchmark: the per-step cost of a track irregularity must not grow with the profile's
/// table size (the profile is evaluated at the wheels only, with the table
/// interval cached per wheel). A 2-wheel vehicle on a 100 m pinned beam (200 elements,
/// m1 = 16); flextrack::evaluate() (Eq. 62 at one s) timed while the wheels sweep the span,
/// for: straight rails (the baseline), and tables of 1e2, 1e4 and 1e6 points over the track,
/// and a sum of 8 harmonics. Prints the median time per evaluate() over --repeats batches
/// (the first dropped) and the ratios to the straight-rail and to the 1e2-point runs measured
/// in the same process.
///
/// Usage: bench_irregularity [--steps N] [--repeats N] [--check RATIO]
///   --check RATIO: exit 1 if the 1e6-point table costs more than RATIO times the 1e2-point one.

#include <flextrack/fe/fe_model.hpp>
#include <flextrack/track/irregularity.hpp>
#include <flextrack/model/reduced_model.hpp>

#include "evaluate_timing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace flextrack;
using Clock = std::chrono::steady_clock;
constexpr double kL = 100.0;

ModelSpec baseSpec() {
  BeamSection s;
  s.E = 210e9;
  s.A = 0.2;
  s.Iz = 0.5;
  s.rho = 7850;
  ModelSpec spec;
  spec.structure = makeBeam(2, kL, 200, s, MassKind::Consistent, BeamEnds::PinnedPinned);
  spec.structure_modes = 16;
  spec.structure_damping.kind = DampingSpec::Kind::Modal;
  spec.structure_damping.ratio = 0.01;
  Eigen::MatrixX3d w(2, 3);
  w << 0.0, 0, 0, -5.0, 0, 0;
  spec.vehicle = makeWheelSet(2, Eigen::Vector2d(10000, 10000), w);
  spec.wheels = {Wheel{0, 0}, Wheel{1, 0}};
  Rail r;
  for (int e = 0; e < 200; ++e) r.elements.push_back(e);
  r.approach_length = 10;
  r.exit_length = 10;
  spec.rails = {r};
  spec.gravity = Eigen::Vector3d(0, -9.81, 0);
  return spec;
}

std::shared_ptr<TrackIrregularity> table(int n) {
  std::vector<double> x(n), y(n);
  for (int i = 0; i < n; ++i) {
    x[i] = -20.0 + 140.0 * i / (n - 1);
    y[i] = 1e-3 * std::sin(0.7 * x[i]) + 5e-4 * std::sin(2.3 * x[i]);
  }
  auto ti = std::make_shared<TrackIrregularity>();
  ti->rails = {RailIrregularity{std::make_shared<RailProfile>(RailProfile::table(x, y)), nullptr}};
  return ti;
}

std::shared_ptr<TrackIrregularity> harmonics(int n) {
  std::vector<Harmonic> h;
  for (int i = 0; i < n; ++i) h.push_back({1e-3 / (i + 1), 1.0 + 3.0 * i, 0.1 * i});
  auto ti = std::make_shared<TrackIrregularity>();
  ti->rails = {RailIrregularity{std::make_shared<RailProfile>(RailProfile::harmonics(h)), nullptr}};
  return ti;
}

}  // namespace

// Median seconds per evaluate() over `repeats` batches of `steps` calls, s sweeping 0 .. L.
double timeEvaluate(const ReducedModel& model, int steps, int repeats) {
  return bench::timeEvaluate(model, kL, 20.0, 0.0, steps, repeats);
}

int main(int argc, char** argv) {
  const bench::TimingOptions opt = bench::timingOptions(argc, argv);
  const int steps = opt.steps, repeats = opt.repeats;
  const double check = opt.check;
  struct Case {
    std::string name;
    std::shared_ptr<TrackIrregularity> irr;
  };
  const std::vector<Case> cases = {{"straight rails", nullptr},
                                   {"table 1e2 points", table(100)},
                                   {"table 1e4 points", table(10000)},
                                   {"table 1e6 points", table(1000000)},
                                   {"8 harmonics", harmonics(8)}};
  std::vector<double> t;
  for (const Case& c : cases) {
    ModelSpec spec = baseSpec();
    spec.irregularity = c.irr;
    const ReducedModel model(spec);
    t.push_back(timeEvaluate(model, steps, repeats));
  }
  std::printf("%-18s %14s %14s %14s\n", "profile", "us/evaluate", "/straight", "/table 1e2");
  for (std::size_t i = 0; i < cases.size(); ++i)
    std::printf("%-18s %14.3f %14.3f %14.3f\n", cases[i].name.c_str(), 1e6 * t[i], t[i] / t[0], t[i] / t[1]);
  if (check > 0 && t[3] / t[1] > check) {
    std::printf("FAIL: the 1e6-point table costs %.2f times the 1e2-point one (limit %.2f)\n", t[3] / t[1], check);
    return 1;
  }
  return 0;
}
