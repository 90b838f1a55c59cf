#pragma once
// The walk of a run (simulate() in simulation.cpp): the output grid, the inner steps of a
// fixed-step method, the contact switch points with their velocity updates and the motion's
// breakpoints, in time order. At each point it hands the state to the observers
// (flextrack/simulation/observers.hpp), which make the output rows and keep what they need of them.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "flextrack/integrators/integrator.hpp"
#include "flextrack/track/motion.hpp"
#include "flextrack/simulation/observers.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/algorithm/evaluate.hpp"
#include "flextrack/algorithm/low_rank.hpp"
#include "flextrack/algorithm/recover.hpp"
#include "simulation/switch_points.hpp"
#include "algorithm/arrow_solve.hpp"

#include <memory>

namespace flextrack::detail {

/// Eq. (62) with s(t) prescribed, as a SecondOrderSystem. evaluate() never throws (it may be
/// called from GSL's C code): a wheel beyond all track sets `error` and returns NaN, which the
/// integrators report as a failed step.
class ReducedSystem final : public SecondOrderSystem {
 public:
  ReducedSystem(const ReducedModel& model, const MotionProfile& motion, const TermSet& terms);
  int size() const override { return model_.size(); }
  void evaluate(double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C, Eigen::Ref<Eigen::MatrixXd> K,
                Eigen::Ref<Eigen::VectorXd> F) override;
  /// Versions: 0 and 1 as Workspace::matrix_version (the same matrices for the whole run), a new
  /// number >= 2 for every call whose matrices are those of its s only.
  long evaluateVersioned(double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C,
                         Eigen::Ref<Eigen::MatrixXd> K, Eigen::Ref<Eigen::VectorXd> F, long held) override;
  /// n_c + m2 when the model has the low-rank form (hasLowRankForm), else -1.
  int lowRank() const override { return low_rank_; }
  void evaluateLowRank(double t, LowRankForm& form) override;
  /// The arrow-structured solve of Eq. (62) (arrow_solve.hpp) where it covers the model and
  /// these terms and pays (reduced_system_structured.cpp, ReducedSystem::Structured), else null.
  StructuredSolve* structuredSolve() override { return structured_.get(); }
  /// The workspace of the last evaluateVersioned() when that call was at time t on `side`
  /// with s'' not a left limit, else null: Stepper::sample() at the same (t, side) would
  /// compute the same buffers (evaluateReusing with the same arguments), so it reads these.
  const Workspace* evaluatedAt(double t, Side on_side) const {
    return held_ && held_t_ == t && held_side_ == on_side ? &ws_ : nullptr;
  }
  Side side = Side::kAhead;  ///< the one-sided limits at a rail station (track/side.hpp)
  /// At a motion breakpoint reached from the left, s'' takes its left limit (the step that
  /// ends there belongs to the phase before it).
  double left_limit_at = std::numeric_limits<double>::quiet_NaN();
  std::string error;

 private:
  const ReducedModel& model_;
  const MotionProfile& motion_;
  Workspace ws_;
  int low_rank_ = -1;
  long next_version_ = 2;  ///< the next version of matrices that hold at one s only
  // ws_ holds evaluateReusing at (held_t_, held_side_) with s'' of motion_.sDdot (evaluatedAt).
  bool held_ = false;
  double held_t_ = 0;
  Side held_side_ = Side::kAhead;
  /// false (error set) when a wheel is beyond all track at s.
  bool onTrack(double t, double s);
  // Every wheel is on some track for s in [on_lo_, on_hi_] (a margin inside the bounds of
  // ContactKinematics::zone), so onTrack asks zone() only outside it.
  double on_lo_ = 0, on_hi_ = -1;
  /// s'' at t (its left limit at left_limit_at).
  double sDdot(double t) const;
  class Structured;
  std::unique_ptr<StructuredSolve> structured_;
  static std::unique_ptr<StructuredSolve> makeStructured(ReducedSystem& sys, const TermSet& terms);
};

/// One run's walk. The constructor makes the columns (the observers' addColumns and begin)
/// and the initial state; run() integrates to run.t_end or to the first failure or stop, and
/// sets res.ok, res.message, the velocity-update counters and the switch-point notes.
/// Every step the integrator takes reaches the observers' advance(): the stepper cuts the
/// output intervals into the steps of generalized-alpha and Newmark itself, and listens to the
/// steps that collocation and the adaptive methods take inside one advance (StepListener).
class Stepper final : private StepListener {
 public:
  /// @throws std::invalid_argument on an initial state the model cannot have (a wheel beyond
  ///   all track, see initialDisplacement, refuseSlowExplicit).
  Stepper(const ReducedModel& model, const RunSpec& run, const TermSet& terms, Integrator& integ,
          std::vector<RunObserver*> observers, RunResult& res);
  void run();

 private:
  /// A step inside an advance: the state there to the observers (false: one stopped the run).
  bool stepTaken(const Integrator& integ) override;
  struct Event {
    double t;
    bool contact;  // a contact switch point, else a breakpoint of the motion
    double s_e;
  };
  /// The interior stages of the integrator's last step to the observers that want them
  /// (RunObserver::stage), once per step; false when one stopped the run.
  bool stages();
  bool stepTo(double tb);
  bool reach(const Event& ev, Side side_before);
  void breakpoint(double te);
  void switchPoint(double te, double s_e, Side side_before);
  bool output(double t);
  void sample(double t, Side side);
  bool advanceObservers(const RunState& x);
  /// The workspace sample() evaluated last (ws_, or the integrator's system's when it holds
  /// the same evaluation).
  const Workspace& sampled() const { return *sampled_; }
  RunState state(double t, const Workspace& ws, const Eigen::VectorXd& eta_ddot) const {
    return RunState{t, ws, rec_, integ_.d(), integ_.v(), eta_ddot, integ_.stats().steps};
  }
  void fail(const std::string& why);

  const ReducedModel& model_;
  const RunSpec& run_;
  const MotionProfile& motion_;
  Integrator& integ_;
  std::vector<RunObserver*> obs_;
  std::vector<int> first_;  // first column of each observer, then the row size
  RunResult& res_;
  Workspace ws_, ws_b_;     // at the current state; behind a switch point
  const Workspace* sampled_ = &ws_;  // see sampled()
  Recovered rec_;
  ReducedSystem sys_;
  Eigen::VectorXd row_;     // the output row, filled in place
  std::vector<Event> events_;
  SwitchPointTable switch_table_;
  std::vector<double> points_;  // the switch points of one step (stepTo)
  std::string stop_message_;
  VelocityUpdateLog jump_log_;  // the velocity updates that mattered, for one note and the summary's list
  Side dir_ = Side::kAhead;  // the side the travel enters at the start
  std::vector<RunObserver*> stage_obs_;    // the observers that want the stages
  Eigen::VectorXd stage_d_, stage_v_, stage_a_;  // a stage's state
  long stages_seen_ = -1;   // the step count at the last stages() (each step's stages once)
  /// With the integrator on the structured solve (sys_.structuredSolve()): the switch points'
  /// and samples' evaluations take the wheels' rows and F only (evaluateRows), and the velocity
  /// update solves with this solver's M0 (ArrowSolver::velocityJump); null on the dense path.
  std::unique_ptr<ArrowSolver> jump_solver_;
  /// Evaluate `ws` at t on `side` for the observers: evaluateRows on the structured path, else
  /// evaluateReusing (s'' = sdd).
  void evaluateAt(Workspace& ws, double t, double sdd, Side side);
};

}  // namespace flextrack::detail
