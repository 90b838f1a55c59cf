// The per-step path allocates nothing: evaluate() (Eq. 62 assembly), recover() (contact
// forces, energies), the integrator step and simulate()'s walk with its column observers
// and an envelope recorder. Checked by counting every heap allocation of the process in a
// window (this executable interposes malloc, calloc, realloc, the aligned allocators and every
// operator new): it links the library as built, Release included, and it sees std::vector
// and std::string growth as well as Eigen temporaries (Eigen's EIGEN_RUNTIME_NO_MALLOC, used
// before, needed a second copy of the library with assertions on and saw Eigen's only).
#define BOOST_TEST_MODULE nomalloc
#include <boost/test/unit_test.hpp>

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <new>

#include "common/fixtures.hpp"
#include "flextrack/integrators/integrator.hpp"
#include "flextrack/simulation/deck_envelope.hpp"
#include "flextrack/track/motion.hpp"
#include "flextrack/simulation/observers.hpp"
#include "flextrack/simulation/window_recorder.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/algorithm/evaluate.hpp"
#include "flextrack/algorithm/recover.hpp"

using namespace flextrack;

// ---- counting allocator ------------------------------------------------------------------
// glibc exports its allocator under __libc_* names; the aligned ones are found with
// dlsym(RTLD_NEXT) (dlsym may itself call malloc/calloc: they are interposed here and forward
// to __libc_*, so there is no recursion).
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
}

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

/// Called on every allocation inside a window: a breakpoint here (gdb -ex 'b allocationSeen')
/// shows where a failing check's allocations come from.
[[gnu::noinline]] void allocationSeen() { g_allocations.fetch_add(1, std::memory_order_relaxed); }

inline void counted() {
  if (g_counting.load(std::memory_order_relaxed)) allocationSeen();
}

template <class F>
F nextSymbol(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

/// Counts the heap allocations made between construction and count(); nothing is forbidden,
/// so a failing check reports how many there were.
class AllocationWindow {
 public:
  AllocationWindow() {
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationWindow() { g_counting = false; }
  long count() {
    g_counting = false;
    return g_allocations.load();
  }
};

// Allocations counted over evaluate() and recover() at the rail positions `at` (s' = 12, s'' = 0.8,
// t = 0.1), after the workspace, the recovered buffers and eta were made.
long evaluateRecoverAllocations(const ReducedModel& model, Workspace& ws, Recovered& rec,
                                std::initializer_list<double> at) {
  const Eigen::VectorXd eta = Eigen::VectorXd::Constant(model.size(), 1e-3);
  AllocationWindow window;
  for (double s : at) {
    evaluate(model, ws, s, 12.0, 0.8, 0.1, Side::kAhead);
    recover(model, ws, eta, eta, eta, 0.1, rec);
  }
  return window.count();
}

}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  counted();
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) {
  counted();
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) {
  counted();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
void* aligned_alloc(std::size_t a, std::size_t n) {
  static const auto next = nextSymbol<void* (*)(std::size_t, std::size_t)>("aligned_alloc");
  counted();
  return next(a, n);
}
void* memalign(std::size_t a, std::size_t n) {
  static const auto next = nextSymbol<void* (*)(std::size_t, std::size_t)>("memalign");
  counted();
  return next(a, n);
}
int posix_memalign(void** p, std::size_t a, std::size_t n) {
  static const auto next = nextSymbol<int (*)(void**, std::size_t, std::size_t)>("posix_memalign");
  counted();
  return next(p, a, n);
}
}

// libstdc++'s operator new calls malloc (interposed above); replacing it as well keeps the count
// right if the runtime's operator new is ever linked to another allocator.
void* operator new(std::size_t n) {
  if (void* p = malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  void* p = nullptr;
  if (posix_memalign(&p, std::max<std::size_t>(static_cast<std::size_t>(a), sizeof(void*)), n ? n : 1) != 0)
    throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { free(p); }
void operator delete[](void* p) noexcept { free(p); }
void operator delete(void* p, std::size_t) noexcept { free(p); }
void operator delete[](void* p, std::size_t) noexcept { free(p); }
void operator delete(void* p, std::align_val_t) noexcept { free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { free(p); }

namespace {

ModelSpec scene() {
  ModelSpec spec;
  spec.structure = testBeam2d(30);
  spec.structure_modes = 10;
  spec.structure_damping.kind = DampingSpec::Kind::Modal;
  spec.structure_damping.ratio = 0.01;
  Eigen::MatrixX3d w(2, 3);
  w << 1.0, 0, 0, 2.0, 0, 0;
  spec.vehicle = makeWheelSet(2, Eigen::Vector2d(100, 120), w);
  spec.wheels = {Wheel{0, 0}, Wheel{1, 0}};
  Rail r;
  for (int e = 0; e < 30; ++e) r.elements.push_back(e);
  r.exit_length = 5;
  spec.rails = {r};
  spec.gravity = Eigen::Vector3d(0, -9.81, 0);
  return spec;
}

class System final : public SecondOrderSystem {
 public:
  System(const ReducedModel& m, const MotionProfile& p) : model(m), motion(p), ws(m) {}
  int size() const override { return model.size(); }
  void evaluate(double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C, Eigen::Ref<Eigen::MatrixXd> K,
                Eigen::Ref<Eigen::VectorXd> F) override {
    flextrack::evaluate(model, ws, motion.s(t), motion.sDot(t), motion.sDdot(t), t, Side::kAhead);
    M = ws.M0;
    C = ws.C;
    K = ws.K;
    F = ws.F;
  }
  const ReducedModel& model;
  const MotionProfile& motion;
  Workspace ws;
};

}  // namespace

// The counter is what the checks below rest on: it must see an Eigen temporary, a vector's
// growth and a string's (none of them visible to EIGEN_RUNTIME_NO_MALLOC but the first).
BOOST_AUTO_TEST_CASE(the_counter_sees_allocations) {
  AllocationWindow window;
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(100, 0, 1);
  std::vector<double> x;
  x.push_back(v.sum());
  std::string text(100, 'x');
  const long n = window.count();
  BOOST_TEST(n >= 3);
  BOOST_TEST(x.size() + text.size() == 101u);
}

BOOST_AUTO_TEST_CASE(evaluate_and_recover_do_not_allocate) {
  const ReducedModel model(scene());
  Workspace ws(model);
  Recovered rec(model);
  BOOST_TEST(evaluateRecoverAllocations(model, ws, rec, {0.3, 2.5, 7.7}) == 0);
  BOOST_TEST(ws.M0.allFinite());
  BOOST_TEST(rec.contact_force.norm() > 0);
}

BOOST_AUTO_TEST_CASE(generalized_alpha_and_newmark_steps_do_not_allocate) {
  const ReducedModel model(scene());
  const auto motion = makeConstantAcceleration(0.0, 5.0, 1.0);
  // The collocation methods too (Gauss s = 3: a real and a complex LU; Radau s = 2: a complex
  // one), whose first steps factorize and whose step size changes at the last step.
  for (IntegratorKind kind : {IntegratorKind::GeneralizedAlpha, IntegratorKind::Newmark, IntegratorKind::Gauss,
                              IntegratorKind::Radau}) {
    System sys(model, *motion);
    IntegratorOptions opt;
    opt.kind = kind;
    opt.stages = kind == IntegratorKind::Radau ? 2 : 3;
    opt.dt = 1e-3;
    auto integ = makeIntegrator(opt);
    integ->initialize(sys, 0.0, Eigen::VectorXd::Zero(model.size()), Eigen::VectorXd::Zero(model.size()));
    AllocationWindow window;
    const StepStatus st = integ->advanceTo(0.05);  // 50 steps
    const StepStatus st2 = integ->advanceTo(0.0523);  // 3 shorter steps (collocation: new factors)
    BOOST_TEST(window.count() == 0);
    BOOST_TEST(st.ok);
    BOOST_TEST(st2.ok);
    BOOST_TEST(integ->stats().steps >= 50);
  }
}

// At the all-modes size of the 40-element beam (n = 121), where Eigen's LU is blocked (above
// 16) and its products go through GEMM/GEMV: a collocation step must not allocate there either.
// Constant matrices with a time-varying F; the second advance changes the step size (new
// factors).
BOOST_AUTO_TEST_CASE(collocation_steps_do_not_allocate_at_121_dofs) {
  class Big final : public SecondOrderSystem {
   public:
    explicit Big(int n) : M_(Eigen::MatrixXd::Identity(n, n)), K_(Eigen::MatrixXd::Zero(n, n)) {
      for (int i = 0; i < n; ++i) {
        K_(i, i) = 1e4 * (i + 1) * (i + 1);
        if (i > 0) M_(i, i - 1) = M_(i - 1, i) = 0.1;
      }
    }
    int size() const override { return static_cast<int>(M_.rows()); }
    void evaluate(double t, Eigen::Ref<Eigen::MatrixXd> M, Eigen::Ref<Eigen::MatrixXd> C, Eigen::Ref<Eigen::MatrixXd> K,
                  Eigen::Ref<Eigen::VectorXd> F) override {
      M = M_;
      C = 0.01 * K_;
      K = K_;
      F.setConstant(std::sin(30 * t));
    }
    Eigen::MatrixXd M_, K_;
  };
  for (IntegratorKind kind : {IntegratorKind::Gauss, IntegratorKind::Radau}) {
    Big sys(121);
    IntegratorOptions opt;
    opt.kind = kind;
    opt.stages = 3;
    opt.dt = 1e-3;
    auto integ = makeIntegrator(opt);
    integ->initialize(sys, 0.0, Eigen::VectorXd::Zero(121), Eigen::VectorXd::Zero(121));
    AllocationWindow window;
    const StepStatus st = integ->advanceTo(0.01);
    const StepStatus st2 = integ->advanceTo(0.0123);
    BOOST_TEST(window.count() == 0);
    BOOST_TEST(st.ok);
    BOOST_TEST(st2.ok);
    BOOST_TEST(integ->stats().steps == 13);
  }
}

namespace {

// Counts the allocations from the run's start (after every set-up) to its last output row
// (t = t_end): the walk in between, every inner step and output row, must not allocate. The
// finish() phase after it runs once per run (a lift-off note, the result's tables) and may.
class CountDuringRun final : public RunObserver {
 public:
  explicit CountDuringRun(double t_end) : t_end_(t_end) {}
  void start(const RunState&) override { g_allocations = 0, g_counting = true; }
  bool record(const RunState& x, const Eigen::VectorXd&) override {
    if (x.t >= t_end_ * (1 - 1e-12)) during = g_allocations.load(), g_counting = false;
    return true;
  }
  void finish(RunResult&) override { g_counting = false; }
  long during = -1;

 private:
  double t_end_;
};

// The walk tests' run: 1 s at 0.1 m/s from s = 0.05 m, dt 1e-3, a row every 5 ms.
RunSpec walkRun(IntegratorKind kind) {
  RunSpec run;
  run.motion = makeConstantSpeed(0.05, 0.1);
  run.integrator.kind = kind;
  run.integrator.stages = 3;
  run.integrator.dt = 1e-3;
  run.output_dt = 5e-3;
  run.t_end = 1.0;
  return run;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_run_walk_with_envelope_and_balances_does_not_allocate) {
  // No switch point in the run (a velocity update factorises M0 and may allocate): the wheels
  // at 1.05 and 2.05 m move 0.1 m, between the stations 1 and 1.333, 2 and 2.333 m.
  const ReducedModel model(scene());
  RunSpec run = walkRun(IntegratorKind::GeneralizedAlpha);
  run.momentum = true;
  Probe mid;
  mid.kind = Probe::Kind::RailPoint;
  mid.position = 5.0;
  Probe mid_acc = mid;  // an acceleration with the EN 1990 cutoff
  mid_acc.quantity = Probe::Quantity::Acceleration;
  mid_acc.acceleration_cutoff.kind = AccelerationCutoff::Kind::En1990;
  run.probes = {mid, mid_acc};
  EnvelopeRecorder env;
  DeckEnvelopeSpec deck_spec;  // the envelope along the deck, every node
  deck_spec.acceleration_cutoff.kind = AccelerationCutoff::Kind::En1990;
  DeckEnvelope deck(model, deck_spec);
  // The envelope holds the section forces too (the beam has supports): their per-row evaluation
  // is in the walk checked here.
  BOOST_TEST_REQUIRE(deck.sectionForcesLeftOut().empty(), deck.sectionForcesLeftOut());
  BOOST_TEST_REQUIRE(deck.numQuantities() == 4u);
  WindowRecorder window(0.5);  // output.window from mid-run: the window metrics as the rows pass
  CountDuringRun guard(run.t_end);
  const RunResult r = simulate(model, run, {&env, &deck, &window, &guard});
  BOOST_TEST(guard.during == 0);
  BOOST_TEST(r.ok);
  BOOST_TEST(r.velocity_updates == 0);
  BOOST_TEST(window.rows() == 101);  // t = 0.5, 0.505, ..., 1.0
  BOOST_TEST(window.metrics().size() == r.columns.size() - 1);
  BOOST_TEST(env.rows() == 201);
  BOOST_TEST(deck.rows() == 201);
  BOOST_TEST(r.stats.steps >= 1000);
  // Control: the same run with the history recorder, which keeps every row (a vector of rows
  // that grows), must be seen allocating in the same window.
  HistoryRecorder history;
  CountDuringRun control(run.t_end);
  BOOST_TEST(simulate(model, run, {&history, &control}).ok);
  BOOST_TEST(control.during >= 201);
}

namespace {

// The walk of `run` on `model` with an envelope recorder allocates nothing between its first
// and last step, and takes the solve a case means to exercise: `path` is part of the
// integrator's description.
void checkWalkAllocatesNothing(const ReducedModel& model, const RunSpec& run, const std::string& path) {
  EnvelopeRecorder env;
  CountDuringRun guard(run.t_end);
  const RunResult r = simulate(model, run, {&env, &guard});
  BOOST_TEST(r.ok);
  BOOST_TEST(r.integrator.find(path) != std::string::npos, r.integrator);
  BOOST_TEST(guard.during == 0);
  BOOST_TEST(r.stats.steps >= 1000);
}

}  // namespace

// The collocation integrators on the reduced model take its low-rank form (evaluateLowRank,
// Woodbury iteration matrices): that walk does not allocate either. Same run as above, with
// 20 modes (the path needs n >= 3 r, r = n_c = 4).
BOOST_AUTO_TEST_CASE(the_low_rank_collocation_walk_does_not_allocate) {
  ModelSpec spec = scene();
  spec.structure_modes = 20;
  const ReducedModel model(spec);
  for (IntegratorKind kind : {IntegratorKind::Gauss, IntegratorKind::Radau})
    checkWalkAllocatesNothing(model, walkRun(kind), "low-rank");
}

// Generalized-alpha's arrow-structured solve (ReducedSystem's StructuredSolve, taken when
// n_c + m2 > m1: here 3 modes for the wheels' rows): the walk's steps, its evaluations of the
// wheels' rows and F and its samples do not allocate either.
BOOST_AUTO_TEST_CASE(the_structured_alpha_walk_does_not_allocate) {
  ModelSpec spec = scene();
  spec.structure_modes = 3;
  const ReducedModel model(spec);
  BOOST_TEST_REQUIRE(model.nc() + model.m2() > model.m1());
  checkWalkAllocatesNothing(model, walkRun(IntegratorKind::GeneralizedAlpha), "arrow-structured");
}

// With a track irregularity (a 2001-point table on the rail, Rayleigh vehicle damping so that
// s' K~_alpha r_s is on too): the profile lookups at the wheels, the profile's forces in
// evaluate() and its terms in recover() and the run walk do not allocate either.
BOOST_AUTO_TEST_CASE(the_track_irregularity_does_not_allocate_per_step) {
  ModelSpec spec = scene();
  spec.vehicle_damping.kind = DampingSpec::Kind::Rayleigh;
  spec.vehicle_damping.alpha = 0.5;
  std::vector<double> x, y;
  for (int i = 0; i <= 2000; ++i) {
    x.push_back(-2.0 + 0.01 * i);
    y.push_back(1e-3 * std::sin(2.0 * x.back()));
  }
  auto ti = std::make_shared<TrackIrregularity>();
  ti->rails = {RailIrregularity{std::make_shared<RailProfile>(RailProfile::table(x, y)), nullptr}};
  spec.irregularity = ti;
  const ReducedModel model(spec);
  {
    Workspace ws(model);
    Recovered rec(model);
    ws.terms.k_gamma_tilde = ws.terms.k_beta_tilde = ws.terms.k_alpha_tilde = true;
    BOOST_TEST(evaluateRecoverAllocations(model, ws, rec, {0.3, 2.5, 7.7, 0.31}) == 0);
    BOOST_TEST(ws.r.norm() > 0);
  }
  const RunSpec run = walkRun(IntegratorKind::GeneralizedAlpha);
  EnvelopeRecorder env;
  CountDuringRun guard(run.t_end);
  const RunResult r = simulate(model, run, {&env, &guard});
  BOOST_TEST(r.ok);
  BOOST_TEST(r.terms.irregularity);
  BOOST_TEST(r.terms.k_alpha_tilde);
  BOOST_TEST(guard.during == 0);
}

// The contact offset (rails[r].offset) adds fixed-size 3 x 3 work to each wheel stencil: no
// allocation in evaluate and recover.
BOOST_AUTO_TEST_CASE(the_contact_offset_does_not_allocate_per_step) {
  ModelSpec spec = scene();
  spec.rails[0].offset = Eigen::Vector3d(0, 0.2, 0);
  for (const Wheel& w : spec.wheels) spec.vehicle.nodes.row(w.node) += spec.rails[0].offset.transpose();
  const ReducedModel model(spec);
  BOOST_TEST(model.modelTerms().contact_offset);
  Workspace ws(model);
  Recovered rec(model);
  BOOST_TEST(evaluateRecoverAllocations(model, ws, rec, {0.3, 2.5, 7.7, 0.31}) == 0);
  BOOST_TEST(ws.B_s.norm() > 0);
}
