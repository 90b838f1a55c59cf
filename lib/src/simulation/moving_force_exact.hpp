#pragma once
// The event-driven walk of a "modal_exact" run of moving forces (docs/theory.md, "The exact
// moving-force integrator"; simulate() in simulation.cpp dispatches to it): from one switch
// point to the next in one closed-form step per mode, the output rows inside a segment from
// the same closed form, the maxima of the probes between rows from it too.

#include <vector>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/observers.hpp"
#include "flextrack/simulation/simulation.hpp"

namespace flextrack::detail {

/// Whether simulate() takes the event-driven path for `run` (with the terms `terms` of the
/// run): integrator modal_exact, a moving-force model (Workspace::contact_matrices false, no
/// s-dependent stiffness K~0 p), motion at a constant non-zero speed, no track irregularity, no
/// time-varying nodal load, no energy or momentum columns (their balances integrate powers on
/// the steps of the generic walk). Every other run takes the generic walk (stepper.hpp).
bool takesMovingForcePath(const ReducedModel& model, const RunSpec& run, const TermSet& terms);

/// The run on the event-driven path: the columns, the rows handed to `observers` (the run's
/// column observers first, as simulate() orders them), res.ok / message, the counters
/// (res.stats: one step per segment between switch points, load_evaluations 0,
/// factorizations 0), res.lift_off from the constant wheel loads, and the observers' finish().
/// Observers see start(), fill() and record() at each output row, and finish(); advance(),
/// restart(), beforeSwitch() and afterSwitch() are not called (no step inside a segment, no
/// velocity update: a moving force has no mass at the contact).
/// @throws std::invalid_argument as the generic walk (a wheel beyond all track at the start,
///   a mode the exact integrator refuses).
void runMovingForces(const ReducedModel& model, const RunSpec& run, const TermSet& terms,
                     const std::vector<RunObserver*>& observers, RunResult& res);

}  // namespace flextrack::detail
