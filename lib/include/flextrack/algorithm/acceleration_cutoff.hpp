#pragma once
/// @file
/// The frequency range of a structure acceleration (EN 1990 Annex A2, A2.4.4.2.1): the
/// acceleration summed over the kept structure modes whose frequency is at most a cutoff.
/// docs/scene-format.md ("acceleration_cutoff") states the rule and how the standard is read.

#include <Eigen/Core>
#include <string>

#include "flextrack/reduction/modal.hpp"

namespace flextrack {

/// Which structure modes an acceleration is summed over.
struct AccelerationCutoff {
  enum class Kind {
    None,   ///< every kept mode
    Hz,     ///< the kept modes with f <= hz
    En1990  ///< the kept modes with f <= max(30 Hz, 1.5 f_1, f_3) (en1990CutoffHz)
  };
  Kind kind = Kind::None;
  double hz = 0;  ///< Kind::Hz: the cutoff frequency [Hz] (> 0)
  bool active() const { return kind != Kind::None; }
};

/// The EN 1990 A2.4.4.2.1 cutoff, max(30 Hz, 1.5 f_1, f_3) [Hz], of the flexible structure
/// frequencies `flexible_hz` (ascending, f_1 first). With fewer than three of them f_3 is not
/// known and the cutoff is max(30 Hz, 1.5 f_1) or, when that falls below the last frequency
/// given, infinity (every given mode is then inside the range: resolveCutoff warns).
/// @throws std::invalid_argument if `flexible_hz` is empty.
double en1990CutoffHz(const Eigen::VectorXd& flexible_hz);

/// A cutoff applied to the kept structure modes of a model.
struct ResolvedCutoff {
  bool active = false;      ///< false: AccelerationCutoff::Kind::None (mask all ones)
  double hz = 0;            ///< the cutoff [Hz] (infinity: en1990 with f_3 not kept)
  Eigen::VectorXd mask;     ///< m1: 1 for a mode summed (f_j <= hz; rigid modes, f = 0, always), else 0
  int flexible_kept = 0;    ///< flexible modes the model keeps
  int flexible_below = 0;   ///< of them, the ones with f <= hz
  /// "" or the warning: no flexible mode is kept below the cutoff, or the cutoff lies above
  /// the highest kept mode (the modes between it and the cutoff are missing from the sum).
  std::string warning;
  /// "en1990: max(30 Hz, 1.5 f1 = ..., f3 = ...) = ... Hz" or "30 Hz": for summaries.
  std::string rule;
};

/// The mask of `cutoff` on `modes` (the model's structure modes: lambda, rigid and
/// zero-energy counts); `where` names the scene key in the warning ("output.probes[2]").
ResolvedCutoff resolveCutoff(const AccelerationCutoff& cutoff, const Modes& modes, const std::string& where);

}  // namespace flextrack
