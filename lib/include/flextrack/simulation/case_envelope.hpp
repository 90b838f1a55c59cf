#pragma once
/// @file
/// The envelope of one run: for every output column but the time its largest and smallest
/// value (and largest |value|) with the time and the vehicle position s where each first
/// occurs, the number of rows and the first and last time, and the smallest normal contact
/// force of each wheel (negative: the rail would have to pull the wheel down, i.e. the wheel
/// lifts off). What summary.json's maxima, the DAF, the wheel-force notes (reportRun) and a
/// sweep's table row are made of. A sweep case takes it from an EnvelopeRecorder of the run
/// loop (no history in memory); `flextrack run`, which keeps the history, from the rows. The
/// two give the same doubles (tests/simulation/observers_test.cpp, tests/study/study_test.cpp).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flextrack/simulation/observers.hpp"
#include "flextrack/simulation/simulation.hpp"

namespace flextrack {

/// Envelope of a run.
struct CaseEnvelope {
  long rows = 0;                        ///< output rows seen
  double t_first = 0, t_last = 0;       ///< their first and last time [s]
  std::vector<ColumnEnvelope> columns;  ///< every column but "t [s]", in history order
  /// The smallest normal contact force of each wheel over the output rows: F_c . g/|g| (the
  /// force of the vehicle on the structure along gravity, > 0 in compression). Only with
  /// gravity and wheel-force columns (output.wheel_forces); else empty.
  std::vector<WheelEnvelope> wheels;
  /// The smallest of those over every wheel (the first wheel on ties).
  bool has_wheel_force = false;
  double min_wheel_force = 0;       ///< [N]
  double t_min_wheel_force = 0;     ///< [s]
  double s_min_wheel_force = 0;     ///< [m]
  int min_force_wheel = -1;         ///< which wheel
  bool liftOff() const { return has_wheel_force && min_wheel_force < 0; }
  /// The envelope of column `name`, or nullptr.
  const ColumnEnvelope* column(const std::string& name) const;
};

/// The extremes of columns found between the output rows (RunResult::peaks) in place of the
/// rows' extremes of the same column in `env` where they are larger (smaller, for a minimum).
void takePeaks(const std::vector<ColumnEnvelope>& peaks, CaseEnvelope& env);

/// Envelope of `result`'s rows, with RunResult::peaks taken (takePeaks) (its rows so far if the run failed; no rows: empty).
/// @param gravity the direction the wheels' normal forces are counted along: contactNormal()
///   (observers.hpp), or the scene's gravity [m/s^2] where the rails are normal to it (level)
/// @param dim 2 or 3: wheel force columns F_w<k>_x, _y (, _z) [N]
CaseEnvelope envelopeOf(const RunResult& result, const Eigen::Vector3d& gravity, int dim);

/// Envelope kept by `recorder` during the run whose RunResult::columns are `columns`. The
/// wheels' forces are the recorder's (the contact forces the F_w columns print), kept only
/// when those columns are in the history, as envelopeOf(RunResult) does.
CaseEnvelope envelopeOf(const EnvelopeRecorder& recorder, const std::vector<std::string>& columns);

}  // namespace flextrack
