#pragma once
// Private header: the pieces of evaluate() (reduced_model_eval.cpp) that the low-rank form of
// Eq. (62) (reduced_model_lowrank.cpp) shares with it.

#include "flextrack/model/reduced_model.hpp"

namespace flextrack::detail {

/// The right-hand side F of Eq. (62) into ws.F at (s, s', s'') and t, from ws.B (and the
/// profile in ws, evaluateContact at the same s). O(n n_c); no allocation.
void evaluateLoad(const ReducedModel& model, Workspace& ws, double s, double s_dot, double s_ddot, double t);

}  // namespace flextrack::detail
