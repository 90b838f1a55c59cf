#pragma once
/// @file
/// The per-step evaluation of Eq. (62) at (s, s', s''): the contact matrices B(s) and the
/// matrices M0, C, K and the right-hand side F, into a Workspace, without allocating.

#include "flextrack/model/workspace.hpp"

namespace flextrack {

class ReducedModel;

/// Fill ws.B, ws.B_s, ws.B_ss at s (wheel stencils, `side` as ContactKinematics::stencil).
void evaluateContact(const ReducedModel& model, Workspace& ws, double s, int side);

/// Eq. (62) at (s, s', s'') and time t (for time-varying loads): fills ws.M0, ws.C, ws.K, ws.F.
/// Only the terms in ws.terms are computed. No allocation.
void evaluate(const ReducedModel& model, Workspace& ws, double s, double s_dot, double s_ddot,
              double t, int side = +1);

}  // namespace flextrack
