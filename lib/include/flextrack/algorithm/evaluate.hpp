#pragma once
/// @file
/// The per-step evaluation of Eq. (62) at (s, s', s''): the contact matrices B(s) and the
/// matrices M0, C, K and the right-hand side F, into a Workspace, without allocating.

#include "flextrack/model/workspace.hpp"
#include "flextrack/track/side.hpp"

namespace flextrack {

class ReducedModel;

/// Fill ws.B, ws.B_s, ws.B_ss at s (wheel stencils, `side` as ContactKinematics::stencil).
void evaluateContact(const ReducedModel& model, Workspace& ws, double s, Side side);

/// Eq. (62) at (s, s', s'') and time t (for time-varying loads): fills ws.M0, ws.C, ws.K, ws.F.
/// Only the terms in ws.terms are computed. No allocation.
void evaluate(const ReducedModel& model, Workspace& ws, double s, double s_dot, double s_ddot,
              double t, Side side = Side::kAhead);

/// evaluate(), but M0, C, K are recomputed only when they can differ from those ws holds:
/// they depend on s, s', s'' only through products of B, B_s, B_ss with Mcc, Kcc, Dcc, Mnc, Dnc
/// (Eqs. 51-57), so they are the same (the same values) for every s when those blocks are all
/// zero (moving forces: ws.matrix_version 0) and for every s where no wheel is on the structure
/// (B = 0: version 1). Elsewhere version -1: recomputed every call. F is always computed.
/// No allocation. ws.terms must not change between calls.
void evaluateReusing(const ReducedModel& model, Workspace& ws, double s, double s_dot, double s_ddot,
                     double t, Side side = Side::kAhead);

}  // namespace flextrack
