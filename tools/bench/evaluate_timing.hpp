#pragma once
// The timing loop of the per-evaluate benchmarks (bench_irregularity, bench_offset): the
// median seconds per flextrack::evaluate() over `repeats` batches of `steps` calls at
// successive s from 0 to `length` (a first batch warms up and is dropped).

#include <flextrack/algorithm/evaluate.hpp>
#include <flextrack/model/reduced_model.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace flextrack::bench {

inline double timeEvaluate(const ReducedModel& model, double length, double s_dot, double s_ddot, int steps,
                           int repeats) {
  using Clock = std::chrono::steady_clock;
  Workspace ws(model);
  std::vector<double> batch;
  double sink = 0;
  for (int r = 0; r <= repeats; ++r) {
    const auto t0 = Clock::now();
    for (int i = 0; i < steps; ++i) {
      const double s = length * (i + 0.5) / steps;
      evaluate(model, ws, s, s_dot, s_ddot, 0.0, Side::kAhead);
      sink += ws.F(0);
    }
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count() / steps;
    if (r > 0) batch.push_back(dt);  // the first batch warms up
  }
  std::nth_element(batch.begin(), batch.begin() + batch.size() / 2, batch.end());
  if (sink == 12345.678) std::puts("");  // keep the loop
  return batch[batch.size() / 2];
}

/// The options of those benchmarks: --steps N (calls a batch), --repeats R (batches),
/// --check RATIO (exit 1 when a ratio the benchmark checks exceeds it; 0: no check).
struct TimingOptions {
  int steps = 20000, repeats = 11;
  double check = 0;
};

inline TimingOptions timingOptions(int argc, char** argv) {
  TimingOptions o;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--steps")) o.steps = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--repeats")) o.repeats = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--check")) o.check = std::atof(argv[i + 1]);
  }
  return o;
}

}  // namespace flextrack::bench
