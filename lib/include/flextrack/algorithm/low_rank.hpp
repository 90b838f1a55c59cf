#pragma once
/// @file
/// Eq. (62) in its diagonal-plus-low-rank form (integrator.hpp, LowRankForm).

#include "flextrack/integrators/integrator.hpp"
#include "flextrack/model/term_set.hpp"
#include "flextrack/model/workspace.hpp"
#include "flextrack/track/side.hpp"

namespace flextrack {

class ReducedModel;

/// true when Eq. (62) of this model, with these terms, has the diagonal-plus-low-rank form of
/// evaluateLowRank: the structure's damping diagonal in its modes (none, modal, Rayleigh; a
/// damping matrix projected on the modes is dense).
bool hasLowRankForm(const ReducedModel& model, const TermSet& terms);
/// Rank of that form: r = n_c + m2.
int lowRankOf(const ReducedModel& model);

/// Eq. (62) at (s, s', s'') and t in the form X = diag(dX) + L Y_X (integrator.hpp,
/// LowRankForm), with L = [B^T 0; 0 I_m2] (n x (n_c + m2)): every coupling of the modal
/// coordinates runs through the wheels' n_c rows B = G phi_1b and the vehicle's m2 modes, so
///   M0 = diag(1) + L [Mcc B, Mnc^T; Mnc B, 0],
///   C  = diag(D1, diag Dnn) + L [Dcc B + 2 s' Mcc B_s, Dnc^T; Dnc B + 2 s' Mnc B_s, Dnn - diag Dnn],
///   K  = diag(Lambda_1, Lambda_2) + L [Kcc B + s'' Mcc B_s + s'^2 Mcc B_ss + s' Dcc B_s, 0; (the same with Mnc, Dnc), 0]
/// (each term only when ws.terms has it, as evaluate()). Also fills ws.B, B_s, B_ss and ws.F;
/// not ws.M0, C, K. O(n r^2); no allocation. Requires hasLowRankForm (not checked per call)
/// and form sized n x r (form.resize(model.size(), lowRankOf(model))).
void evaluateLowRank(const ReducedModel& model, Workspace& ws, double s, double s_dot, double s_ddot, double t,
                     Side side, LowRankForm& form);

}  // namespace flextrack
