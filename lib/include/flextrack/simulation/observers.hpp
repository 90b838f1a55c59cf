#pragma once
/// @file
/// Observers of a run. simulate() (simulation.hpp) is a stepper: it walks the output grid, the
/// contact switch points (with their velocity updates) and the motion's breakpoints, and hands
/// the state to a list of observers at fixed points of the walk. The observers do the rest:
/// the columns of an output row (probes and wheel forces, momentum, energy balance), and what
/// is kept of the rows (the whole history, or only the envelope of each column).
///
/// Calls, in order, for one run:
///   addColumns, begin                       once, before the first step (may allocate)
///   start(x0); fill(x0); record(x0, row)    the initial state
///   then, along the walk (no allocation in any of them):
///   advance(x)        the end of each interval (t_prev, t] of the power grid: every step the
///                     integrator takes (whatever the output grid), and the events below (a
///                     breakpoint with the left limit of s'')
///   restart(x)        after a breakpoint of the motion (s'' jumped): the state after it
///   beforeSwitch(x)   at a contact switch point, the state behind it
///   afterSwitch(x, e) the state ahead of it (after the velocity update when one is applied)
///   fill(x, own)      at each output time: this observer's columns of the row
///   record(x, row)    at each output time: the whole row (every observer's columns)
///   finish(result)    after the run, whether or not it completed
/// x is valid during the call only (references into the stepper's buffers).

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/algorithm/recover.hpp"

namespace flextrack {

struct RunSpec;
struct RunResult;

/// The state of a run at one instant, as the stepper hands it to observers.
struct RunState {
  double t = 0;                      ///< [s]
  const Workspace& ws;               ///< Eq. (62) evaluated at t (ws.s, ws.s_dot, ws.s_ddot)
  const Recovered& rec;              ///< contact forces, energies and powers at the state
  const Eigen::VectorXd& eta;        ///< m1 + m2
  const Eigen::VectorXd& eta_dot;
  const Eigen::VectorXd& eta_ddot;   ///< from the equation of motion at t
  long steps = 0;                    ///< integrator steps so far
};

/// A contact switch point, as afterSwitch() sees it.
struct SwitchEvent {
  double t = 0;                  ///< [s]
  double s = 0;                  ///< the switch point [m]
  bool enters_or_leaves = false; ///< some wheel enters or leaves the structure there
  bool velocity_update = false;  ///< a velocity update was applied (RunSpec::velocity_jumps)
  double kinetic_before = 0;     ///< kinetic energy before / after the update [J]
  double kinetic_after = 0;
  double dissipated = 0;         ///< the plastic loss of the update [J] (>= 0)
};

/// An observer of a run. Every hook has an empty default; override the ones needed.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// Append the names (with units) of the columns this observer writes into each row.
  virtual void addColumns(const ReducedModel& model, const RunSpec& run, std::vector<std::string>& columns) {
    (void)model, (void)run, (void)columns;
  }
  /// The whole column list of the run, once before the first step.
  virtual void begin(const ReducedModel& model, const RunSpec& run, const std::vector<std::string>& columns) {
    (void)model, (void)run, (void)columns;
  }
  virtual void start(const RunState& x) { (void)x; }
  /// End of an interval of the power grid. Return false to stop the run (stopMessage()).
  virtual bool advance(const RunState& x) { return (void)x, true; }
  virtual void restart(const RunState& x) { (void)x; }
  /// true: this observer sees the interior stages of the integrator's steps (stage()).
  virtual bool wantsStages() const { return false; }
  /// An interior stage of a step (Integrator::interiorStage: collocation), in time order and
  /// before that step's advance(). x.rec holds the wheels' kinematics and contact forces only
  /// (recoverContact), not the energies. Return false to stop the run (stopMessage()).
  virtual bool stage(const RunState& x) { return (void)x, true; }
  virtual void beforeSwitch(const RunState& x) { (void)x; }
  virtual void afterSwitch(const RunState& x, const SwitchEvent& e) { (void)x, (void)e; }
  /// This observer's columns of the row at an output time (the size it added in addColumns).
  virtual void fill(const RunState& x, Eigen::Ref<Eigen::VectorXd> own) { (void)x, (void)own; }
  /// A complete, finite output row. Return false to stop the run: the row is then not handed
  /// to the observers after this one, and the run ends with stopMessage() (empty: the stepper
  /// reports a non-finite state).
  virtual bool record(const RunState& x, const Eigen::VectorXd& row) { return (void)x, (void)row, true; }
  virtual std::string stopMessage() const { return {}; }
  /// Whether fill() and record() read more of x than t, eta, eta_dot, eta_ddot,
  /// x.rec.contact_force and the energies x.rec.kinetic, potential, vibration: the wheels'
  /// kinematics (x.rec.q2b...), the powers, the evaluation x.ws. The event-driven moving-force walk (docs/theory.md, "The exact moving-force
  /// integrator") evaluates Eq. (62) and recovers the wheels at its output rows only when some
  /// observer does; the default (true) is the safe answer.
  virtual bool readsWheelState() const { return true; }
  /// After the run: add to the result (counters, notes, the history).
  virtual void finish(RunResult& result) { (void)result; }
};

/// Unit normal of the contact, along which a wheel's normal force N = F_c . n is counted
/// (F_c the force of the vehicle on the rail, so N > 0 in compression, N < 0 tensile): the
/// direction of gravity projected on the rail's normal plane (the plane normal to the travel
/// direction `travel`), n = (g - (g.e) e) / |g - (g.e) e|, so that forces along the rail do not
/// count. Zero when there is no gravity or it is along the rail (no normal: nothing presses
/// the wheels on the rails, and no lift-off is defined).
Eigen::Vector3d contactNormal(const Eigen::Vector3d& gravity, const Eigen::Vector3d& travel);
/// contactNormal(gravity, travel) of the model's gravity and travel direction.
Eigen::Vector3d contactNormal(const ReducedModel& model);
/// The history column of wheel k's normal force F_c . contactNormal() [N], > 0 in compression:
/// "N_wK (compression > 0) [N]" (with output.wheel_forces and a contact normal).
std::string normalForceColumn(int wheel);

/// Keeps every output row: RunResult::rows, moved there by finish().
class HistoryRecorder final : public RunObserver {
 public:
  bool record(const RunState& x, const Eigen::VectorXd& row) override;
  bool readsWheelState() const override { return false; }
  void finish(RunResult& result) override;
  const std::vector<Eigen::VectorXd>& rows() const { return rows_; }

 private:
  std::vector<Eigen::VectorXd> rows_;
};

/// Extremes of one output column over the output rows (first occurrence on ties).
struct ColumnEnvelope {
  std::string column;
  double max = 0, t_max = 0, s_max = 0;  ///< largest value, its time [s] and vehicle position s [m]
  double min = 0, t_min = 0, s_min = 0;  ///< smallest value, its time and s
  double abs_max = 0, t_abs = 0;         ///< largest |value| and its time [s]
  /// Take the value v of row (t, s) into account; `first`: the run's first row.
  void add(double v, double t, double s, bool first) {
    const double a = std::abs(v);
    if (first || a > abs_max) abs_max = a, t_abs = t;
    if (first || v > max) max = v, t_max = t, s_max = s;
    if (first || v < min) min = v, t_min = t, s_min = s;
  }
};

/// Smallest normal force of one wheel over the output rows (contactNormal()).
struct WheelEnvelope {
  double min_normal = 0;  ///< [N], < 0: tensile (the wheel would lift off)
  double t = 0, s = 0;    ///< where [s], [m]
};

/// Keeps only the extremes of each column and the smallest normal force of each wheel, at the
/// output rows; no history in memory (O(columns + wheels) storage, no allocation per row).
class EnvelopeRecorder final : public RunObserver {
 public:
  void begin(const ReducedModel& model, const RunSpec& run, const std::vector<std::string>& columns) override;
  bool record(const RunState& x, const Eigen::VectorXd& row) override;
  bool readsWheelState() const override { return false; }  ///< the row and rec.contact_force
  /// One per column except "t [s]" (columns()[1..]), in column order.
  const std::vector<ColumnEnvelope>& columns() const { return columns_; }
  /// One per wheel; empty when the scene has no gravity (contactNormal() is zero).
  const std::vector<WheelEnvelope>& wheels() const { return wheels_; }
  long rows() const { return rows_; }
  double tFirst() const { return t_first_; }  ///< time of the first row [s] (0 before any)
  double tLast() const { return t_last_; }    ///< time of the last row [s]

 private:
  std::vector<ColumnEnvelope> columns_;
  std::vector<WheelEnvelope> wheels_;
  Eigen::Vector3d normal_ = Eigen::Vector3d::Zero();
  int dim_ = 2;
  // The contact forces cannot change during the run (moving forces, detail::
  // constantContactForce): the smallest normal force is the first row's.
  bool constant_forces_ = false;
  long rows_ = 0;
  double t_first_ = 0, t_last_ = 0;
};

}  // namespace flextrack
