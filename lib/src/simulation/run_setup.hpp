#pragma once
// The parts of a run that are set up once before the time loop (simulate() in simulation.cpp):
// probe rows, the initial displacement, the refusal of explicit Runge-Kutta on stiff systems.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flextrack/algorithm/section_forces.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/simulation.hpp"

namespace flextrack::detail {

/// A probe as a fixed linear functional of the state: value = r1 . eta_1 + rc . (q_2b - s p_s)
/// + rn . eta_2.
struct ProbeRows {
  Eigen::VectorXd r1, rc, rn;  ///< on eta_1, on q_2b (elastic part), on eta_2
  Probe::Quantity quantity = Probe::Quantity::Displacement;  ///< the same rows on the derivatives
  /// On s eta_1 (displacements only; empty if none): a vehicle probe relative to the structure's
  /// rigid motion, whose rigid field at the travelling point X + s e grows with s.
  Eigen::VectorXd r1_s;
};

/// The unit of a probe's column: m, m/s, m/s^2 (translations), rad, rad/s, rad/s^2.
std::string probeUnit(const Probe& p);

/// One ProbeRows per run.probes entry; appends each probe's column name (with its unit) to
/// `columns`. @throws std::invalid_argument naming output.probes[j] and the bad field.
std::vector<ProbeRows> probeRows(const ReducedModel& model, const RunSpec& run, std::vector<std::string>& columns);

/// The sections of the section-force probes among `probes`, in probe order; their names
/// ("output.probes[j]") appended to `names` when given.
std::vector<Section> probeSections(const ContactKinematics& ck, const FeModel& structure,
                                   const std::vector<Probe>& probes, std::vector<std::string>* names = nullptr);

/// eta at t_start for run.initial (Rest, Static, Mode); `ws` is scratch, `dir` the side of the
/// one-sided limits (the travel direction). @throws std::invalid_argument on an initial state
/// the model cannot have.
Eigen::VectorXd initialDisplacement(const ReducedModel& model, const RunSpec& run, Workspace& ws, Side dir);

/// Explicit Runge-Kutta is only conditionally stable: refuse a run that would need more than
/// run.explicit_step_limit steps at its stability limit. @throws std::invalid_argument naming
/// the limit, the mode and the advice.
void refuseSlowExplicit(const ReducedModel& model, const RunSpec& run, Workspace& ws, Side dir);

/// The history's columns of a run: "t [s]", "tau [-]", "s [m]", then each observer's
/// (RunObserver::addColumns), in order; then begin() on every observer with them. first[i] is
/// observer i's first column, first.back() the row size. Both walks (the stepper's and the
/// exact moving-force one) start this way.
void layOutColumns(const ReducedModel& model, const RunSpec& run, const std::vector<RunObserver*>& observers,
                   std::vector<std::string>& columns, std::vector<int>& first);

/// The output row at x.t: t, tau (the dimensionless time of RunSpec::tau_length, from the run's
/// start), s(t), then each observer's columns (RunObserver::fill) at the state x; `first` as
/// layOutColumns makes it. No allocation: `row` is sized by the caller.
void fillRow(const RunSpec& run, const MotionProfile& motion, const RunState& x,
             const std::vector<RunObserver*>& observers, const std::vector<int>& first, Eigen::VectorXd& row);

}  // namespace flextrack::detail
