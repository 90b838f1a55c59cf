/// @file
/// Benchmark: the per-step cost of a contact offset (rails[r].offset) must not grow with the
/// structure's size: the offset adds fixed 3 x 3 work to each wheel stencil, and B, B_s, B_ss
/// are formed from the stencils as before (O(n_c x 12 x m1)). A 2-wheel vehicle on a 3D
/// pinned beam of 100 m with 100, 1000 and 10000 elements (606 .. 60006 DOFs), m1 = 16;
/// flextrack::evaluate() (Eq. 62 at one s) timed while the wheels sweep the span, without and
/// with an offset {0.3 m normal, 0.2 m lateral}. Prints the median time per evaluate() over
/// --repeats batches (the first dropped), the ratio with/without the offset at each size and the
/// ratios to the 100-element runs, all measured in this process.
///
/// Usage: bench_offset [--steps N] [--repeats N] [--check RATIO]
///   --check RATIO: exit 1 if, with the offset, the 10000-element beam costs more than RATIO
///   times the 100-element one.

#include <flextrack/fe/fe_model.hpp>
#include <flextrack/model/reduced_model.hpp>

#include "evaluate_timing.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {

using namespace flextrack;
using Clock = std::chrono::steady_clock;
constexpr double kL = 100.0;

ModelSpec spec(int elements, bool offset) {
  BeamSection s;
  s.E = 210e9;
  s.A = 0.2;
  s.Iz = 0.5;
  s.Iy = 0.3;
  s.J = 0.1;
  s.G = 81e9;
  s.rho = 7850;
  ModelSpec sp;
  sp.structure = makeBeam(3, kL, elements, s, MassKind::Consistent, BeamEnds::PinnedPinned);
  sp.structure_modes = 16;
  sp.structure_damping.kind = DampingSpec::Kind::Modal;
  sp.structure_damping.ratio = 0.01;
  Rail r;
  for (int e = 0; e < elements; ++e) r.elements.push_back(e);
  r.approach_length = 10;
  r.exit_length = 10;
  if (offset) r.offset = Eigen::Vector3d(0, -0.2, 0.3);
  sp.rails = {r};
  Eigen::MatrixX3d w(2, 3);
  w << 0.0, 0, 0, -5.0, 0, 0;
  for (int k = 0; k < 2; ++k) w.row(k) += r.offset.transpose();
  sp.vehicle = makeWheelSet(3, Eigen::Vector2d(10000, 10000), w);
  sp.wheels = {Wheel{0, 0}, Wheel{1, 0}};
  sp.gravity = Eigen::Vector3d(0, 0, -9.81);
  sp.prune_phi1 = true;
  return sp;
}

}  // namespace

// Median seconds per evaluate() over `repeats` batches of `steps` calls, s sweeping 0 .. L.
double timeEvaluate(const ReducedModel& model, int steps, int repeats) {
  return bench::timeEvaluate(model, kL, 20.0, 0.5, steps, repeats);
}

int main(int argc, char** argv) {
  const bench::TimingOptions opt = bench::timingOptions(argc, argv);
  const int steps = opt.steps, repeats = opt.repeats;
  const double check = opt.check;
  const std::vector<int> sizes = {100, 1000, 10000};
  std::vector<double> t0, t1;
  for (int n : sizes) {
    t0.push_back(timeEvaluate(ReducedModel(spec(n, false)), steps, repeats));
    t1.push_back(timeEvaluate(ReducedModel(spec(n, true)), steps, repeats));
  }
  std::printf("%-10s %14s %14s %12s %16s %16s\n", "elements", "us no offset", "us offset", "offset/none",
              "none/100 el", "offset/100 el");
  for (std::size_t i = 0; i < sizes.size(); ++i)
    std::printf("%-10d %14.3f %14.3f %12.3f %16.3f %16.3f\n", sizes[i], 1e6 * t0[i], 1e6 * t1[i], t1[i] / t0[i],
                t0[i] / t0[0], t1[i] / t1[0]);
  if (check > 0 && t1.back() / t1.front() > check) {
    std::printf("FAIL: with the offset the %d-element beam costs %.2f times the %d-element one (limit %.2f)\n",
                sizes.back(), t1.back() / t1.front(), sizes.front(), check);
    return 1;
  }
  return 0;
}
