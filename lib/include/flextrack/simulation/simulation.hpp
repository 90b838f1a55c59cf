#pragma once
/// @file
/// A run: a reduced model, a prescribed motion, an integrator, initial state and outputs.
/// simulate() integrates Eq. (62) between the contact switch points, applies the velocity
/// jump at each, and samples probes, wheel forces and the energy balance; what is kept of the
/// samples is up to its observers (observers.hpp): the whole history, or only the envelopes.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flextrack/integrators/integrator.hpp"
#include "flextrack/algorithm/probe.hpp"
#include "flextrack/track/motion.hpp"
#include "flextrack/simulation/observers.hpp"
#include "flextrack/model/reduced_model.hpp"

namespace flextrack {

class StaticStiffness;

/// Initial state of eta.
struct InitialState {
  enum class Kind { Rest, Static, Mode };
  Kind kind = Kind::Rest;
  int mode = 1;          ///< Mode: index among the FLEXIBLE structure modes, 1 = first flexible
  double amplitude = 0;  ///< Mode: largest translational displacement of body 1 [m]
};

/// What a run does when a wheel's normal contact force turns tensile (lift-off: the bilateral
/// contact is pulling the wheel onto the rail, docs/theory.md "Lift-off").
enum class LiftOffPolicy {
  Warn,  ///< carry on; the summary and a note give the first lift-off
  Stop   ///< end the run there (RunResult::ok = false, outputs marked incomplete)
};

/// The first time a wheel's normal contact force N = F_c . n turned tensile (contactNormal(),
/// observers.hpp), over the power grid (every inner step of a fixed-step method), the time
/// interpolated linearly between the last compressive and the first tensile sample.
struct LiftOff {
  bool checked = false;   ///< false: no normal defined (no gravity), nothing was checked
  bool detected = false;
  int wheel = -1;
  double t = 0;           ///< [s]
  double s = 0;           ///< vehicle position s(t) [m]
  bool on_structure = false;  ///< the wheel was on the structure (else on the rigid track)
  double min_normal = 0;  ///< smallest normal force over the run, all wheels [N] (< 0: tensile)
};

/// How to run.
struct RunSpec {
  std::shared_ptr<const MotionProfile> motion;
  IntegratorOptions integrator;
  InitialState initial;
  double t_start = 0;     ///< [s]
  double t_end = 1;       ///< [s]
  double output_dt = 0;   ///< sampling interval [s]; 0 = integrator.dt (the step of a fixed-step method, the first trial step of an adaptive one)
  std::vector<Probe> probes;
  bool wheel_forces = true;    ///< one column per wheel and component
  bool energy = true;          ///< energy, drive work, balance residual columns
  bool momentum = false;       ///< total linear momentum of both bodies, one column per axis
  /// A free structure's centre of mass and attitude (its rigid fit) and the centre of mass of
  /// both bodies (rigid_motion.hpp), columns after the momentum ones.
  bool rigid_body = false;
  bool modal_amplitudes = false;  ///< eta_1 and eta_2, one column per kept mode
  bool velocity_jumps = true;  ///< apply velocityJump at switch points
  LiftOffPolicy on_lift_off = LiftOffPolicy::Warn;
  double explicit_step_limit = 5e6;  ///< most steps an explicit Runge-Kutta run (rk45, rk8pd) may need at its stability limit (else refused)
  double tau_length = 0;       ///< l for tau = v t / l (0: tau column = NaN-free 0)
  double tau_speed = 0;        ///< v for tau
  /// The terms of Eq. (62) to integrate with, instead of termsForRun's choice: to measure what
  /// a term contributes (a run without s'^2 K_gamma, say). A term the model cannot have stays
  /// off. The outputs (wheel forces, energies) are always the physical ones, so a dropped term
  /// that matters shows in the energy balance.
  std::optional<TermSet> terms;
  /// The structure's factorised stiffness for the section-force probes (shared by the cases of
  /// a sweep on one model, ModelCache::statics); null: the run factorises its own when it has
  /// such probes. It must be of the model the run is made on.
  std::shared_ptr<const StaticStiffness> stiffness;
};

/// One velocity update that mattered (RunResult::velocity_jumps): a switch point where G_s
/// jumps and the plastic impulse along the constraint changes the velocities (docs/theory.md,
/// "Velocity updates").
struct VelocityJumpEvent {
  double t = 0;                ///< [s]
  int wheel = -1;              ///< a wheel entering or leaving there; -1: an element boundary or profile kink
  bool entering = false;       ///< that wheel enters the structure (else it leaves)
  double jump = 0;             ///< |delta eta'| (2-norm; a rigid wheel's own velocity is not in eta)
  double energy_change = 0;    ///< kinetic energy after minus before [J]: < 0 a fall, > 0 a rise
  double dissipated = 0;       ///< plastic loss [J] (>= 0); energy_change + dissipated is the travel's impulsive work
};

/// What a run produced. On failure `ok` is false, `message` says when and why, and the
/// history holds the rows up to the last good step.
struct RunResult {
  bool ok = true;
  std::string message;
  std::vector<std::string> columns;   ///< "t [s]", "tau [-]", "s [m]", probes..., forces..., energy
  std::vector<Eigen::VectorXd> rows;  ///< one per output time
  TermSet terms;                      ///< terms used
  IntegratorStats stats;
  std::string integrator;             ///< describe()
  double wall_seconds = 0;            ///< integration loop only
  double build_seconds = 0;           ///< model precompute
  /// Peak resident memory of the process when the model was built [bytes] (ReducedModel::buildPeakRss):
  /// a measurement of the process, like the timings (summary.json "build_peak_rss_mb").
  double build_peak_rss = 0;
  /// Switch points where the velocity update mattered: its energy effect above round-off
  /// (simulation.cpp, kJumpEnergyShare); the ones reported and noted.
  long velocity_jumps = 0;
  long velocity_updates = 0;          ///< switch points where a velocity update was applied (all)
  double max_velocity_jump = 0;       ///< largest |delta eta'| (2-norm) among velocity_jumps
  /// The velocity_jumps in time order, the first kMaxListedJumps of them (summary.json
  /// velocity_jumps.events).
  std::vector<VelocityJumpEvent> velocity_jump_events;
  static constexpr std::size_t kMaxListedJumps = 10000;
  /// max_t |E - E0 - W_drive - W_loads + W_damp - W_jumps| / energy_scale: the energy balance
  /// residual relative to the energy that takes part in the vibration (not to the kinetic
  /// energy of the rigid travel, which would hide a missing term).
  double energy_balance_max = 0;
  /// max over the run of the vibration energy (kinetic energy relative to the rigid travel plus
  /// the elastic energy of both bodies) and of the works exchanged, |W_damp|, |W_loads|,
  /// |W_jumps| and |W_drive - the change of the travel's kinetic energy 1/2 m s'^2| [J].
  double energy_scale = 0;
  double vibration_energy_max = 0;    ///< max over the run of the vibration energy alone [J]
  /// With RunSpec::momentum: max over the steps and axes of |L_residual| (L - L0 - integral of
  /// dL/dt - jumps) [N m s], and its scale, the largest over the axes of the gross angular
  /// impulse: the integral of the sum of the torque terms' magnitudes, the jumps' magnitudes
  /// and max |L - L0| (docs/theory.md, "Momentum"). 0 without RunSpec::momentum.
  double momentum_residual_max = 0;
  double momentum_scale = 0;
  double momentum_roundoff = 0;       ///< 1e3 eps max |L| over the run: below it a residual is round-off [N m s]
  /// W_jumps [J]: the change of kinetic energy at the switch points where G_s jumps (the
  /// velocity updates), summed over the run: a plastic impulse along the eliminated
  /// constraint, with the prescribed travel doing impulsive work (docs/theory.md).
  double work_jumps = 0;
  /// Of that, the energy the plastic impulses dissipated [J] (>= 0); the rest, W_jumps +
  /// jump_dissipation, is the impulsive work of the prescribed travel.
  double jump_dissipation = 0;
  std::vector<std::string> notes;     ///< events worth stating (entering over a sloped support...)
  LiftOff lift_off;                   ///< the first tensile normal force, if any
  /// The extremes of probe columns over the whole run, between the output rows too (the
  /// event-driven modal_exact path finds them from the closed form, moving_force_peaks.hpp);
  /// envelopeOf() (case_envelope.hpp) takes them in place of the rows' extremes of the same
  /// column where they are larger. Empty on every other path.
  std::vector<ColumnEnvelope> peaks;
};

/// Terms a run needs given the model and the motion (constant speed: no s'' terms, ...).
TermSet termsForRun(const ReducedModel& model, const MotionProfile& motion, double t0, double t1);

/// Integrate, keeping the whole history in RunResult::rows (a HistoryRecorder). Never throws
/// for numerical trouble (returns ok = false with the message); throws std::invalid_argument
/// for inconsistent specs (t_end <= t_start, probe out of range).
RunResult simulate(const ReducedModel& model, const RunSpec& run);

/// Integrate, handing every output row to `observers` (in order, after the run's own column
/// observers) instead of keeping it: RunResult::rows stays empty unless one of them is a
/// HistoryRecorder; RunResult::columns names the row's entries. The observers must outlive the
/// call; a sweep case passes an EnvelopeRecorder only. Same errors as simulate(model, run).
RunResult simulate(const ReducedModel& model, const RunSpec& run, const std::vector<RunObserver*>& observers);

/// Body-1 DOFs whose rows of phi_1 the run reads besides the rail DOFs (the structure-DOF
/// probes): ModelSpec::phi1_rows of a model built for this run with ModelSpec::prune_phi1.
/// Probes naming a node or component the structure lacks are skipped here (simulate()
/// reports them).
std::vector<int> phi1RowsForRun(const FeModel& structure, const RunSpec& run);

/// The same, and the DOFs the section-force probes read phi_1 at (where their stiffness
/// functional g is not zero: next to the cut and the supports, section_forces.hpp).
/// @throws std::invalid_argument as SectionWeights for a section the structure cannot give.
std::vector<int> phi1RowsForRun(const ModelSpec& spec, const RunSpec& run);

}  // namespace flextrack
