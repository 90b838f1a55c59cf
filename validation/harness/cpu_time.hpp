#pragma once
/// @file
/// The clock of the validation timings: CPU time of this process (all its threads), not wall
/// time. The harness runs one method at a time, so the CPU time of a run is what that run
/// cost; wall time also counts the time other jobs on a shared machine took the cores from it
/// (seen on 2026-12-17: with the load average at 11-16 on 2 cores, a Simbody crossing at
/// accuracy 1e-4 took 232 s of wall time, 4.5x the 52 s its 1e-9 reference had taken minutes
/// before on the then idle machine, which inverts the error-against-run-time tables).

#include <ctime>

namespace flextrack::validation {

/// Seconds of CPU time used by this process so far (CLOCK_PROCESS_CPUTIME_ID).
inline double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace flextrack::validation
