#pragma once
/// @file
/// The warning of a momentum balance that does not close (docs/scene-format.md, "Warnings";
/// docs/theory.md, "Momentum"): reportRun adds it to the run's warnings.

#include <string>
#include <vector>

#include "flextrack/simulation/simulation.hpp"

namespace flextrack {

/// A run whose angular-momentum residual (RunResult::momentum_residual_max) exceeds this share
/// of its scale (RunResult::momentum_scale) gets a warning (momentum_notes.cpp says why).
constexpr double kMomentumBalanceWarning = 1e-2;

/// One note when the residual exceeds kMomentumBalanceWarning of its scale and its round-off
/// (RunResult::momentum_roundoff); none without RunSpec::momentum (scale 0).
std::vector<std::string> momentumBalanceNotes(const RunResult& result);

}  // namespace flextrack
