#pragma once
/// @file
/// Validation cases of the harness and the three ways of running them on the same samples:
///  - the reduced model through the library (flextrack::simulate, m1 modes, any integrator);
///  - the Simbody full-order Lagrange-multiplier model (validation/simbody), which shares only
///    the FE input (FeModel, prescribed motion, loads) with the library;
///  - the GSL modal series (validation/series): pinned-pinned moving masses for example 1, the
///    equivalent free-free beam for example 2 (Fig. 5: an approximation of the truss, not a
///    reference for it).
/// Header-only (validation/harness has no CMake target of its own).
///
/// Example 1 cases are run with the VEHICLE loads only: gravity removed from the scene and the
/// wheel weights m_k g applied as constant nodal loads on the wheels. The series has no
/// distributed load, and a self-weight sag is not a harmless offset for a moving mass (its
/// curvature gives the wheel a centripetal force m v^2 w_sw'', about 1.2 alpha^2 of the weight
/// at midspan for this beam), so the three models must carry the same loads. The structure then
/// starts at rest, which is the static state with the front wheel on the left support.
/// Figure 3 (validate_figures) runs the reference scenes as given, with self-weight.

#include <flextrack/scene/scene.hpp>
#include <flextrack/simulation/simulation.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "series/series.hpp"
#include "harness/cpu_time.hpp"
#include "harness/metrics.hpp"
#include "simbody/full_order.hpp"

namespace flextrack::validation::harness {

/// One validation scene: a reference_models/*.json file and its nondimensional parameters.
struct Case {
  std::string name;   ///< short id used in file names ("ex1_a0.5_mu0.5_g0.1")
  std::string scene;  ///< path relative to the source tree
  int example = 1;
  double alpha = 0, mu = 0, gamma = 0;
  /// Example 1: > 0 replaces the beam's element count of the scene file (the same beam on a
  /// coarser or finer mesh). The full-order model's top frequency grows with the square of the
  /// element count and Simbody's explicit step with it, so the quick matrix uses a coarse mesh.
  int elements = 0;
};

/// Sampled outputs of one run, on the case's sample times.
struct History {
  bool ok = true;
  std::string message;
  Eigen::VectorXd t;        ///< n_t [s]
  Eigen::MatrixXd probes;   ///< n_t x n_p structure displacements [m]
  Eigen::MatrixXd loads;    ///< n_t x n_w wheel load = -(force of wheel on structure)_y [N]
  double seconds = 0;       ///< CPU time of this run, model construction included [s]
  long steps = 0;
  int bodies = 0, coordinates = 0, constraints = 0;  ///< full-order model size (Simbody runs)
};

/// A case made ready to run: the (modified) scene, probe DOFs and the data the series need.
struct Prepared {
  Case c;
  flextrack::Scene scene;
  std::vector<std::string> probe_names;
  std::vector<int> probe_nodes;       ///< structure nodes (component Uy)
  std::vector<int> probe_dofs;        ///< structure DOF indices
  std::vector<double> probe_x;        ///< node x coordinate [m] (series evaluation point)
  std::vector<double> wheel_mass, wheel_weight, wheel_offset;  ///< per wheel [kg], [N], [m]
  double length = 0, speed = 0, omega1 = 0, structure_mass = 0;
  double EI = 0, rho = 0, zeta = 0;   ///< example 1: the beam of the scene file
  Eigen::VectorXd times;              ///< sample times [s]
  int dofs = 0;                       ///< structure DOFs (the "all modes" m1)
};

inline int nodeAt(const flextrack::FeModel& m, double x, double y) {
  for (int i = 0; i < m.numNodes(); ++i)
    if (std::abs(m.nodes(i, 0) - x) < 1e-9 * (1 + std::abs(x)) && std::abs(m.nodes(i, 1) - y) < 1e-9 * (1 + std::abs(y)))
      return i;
  throw std::runtime_error("no structure node at x = " + std::to_string(x) + ", y = " + std::to_string(y));
}

/// Load and prepare a case. `root` is the source tree. Example 1: vehicle loads only (see the
/// file comment), probes at midspan and quarter span. Example 2: as the scene file gives it
/// (no gravity, first free-free mode, probes at the left and right tips of the top chord).
inline Prepared prepare(const Case& c, const std::string& root) {
  Prepared p;
  p.c = c;
  const std::string path = root + "/" + c.scene;
  nlohmann::json j;
  {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open");
    j = nlohmann::json::parse(in);
  }
  if (c.elements > 0) {
    if (c.example != 1) throw std::runtime_error(c.name + ": an element count override needs an example 1 beam");
    j.at("structure").at("elements") = c.elements;
  }
  p.scene = flextrack::parseScene(j.dump(), path);
  flextrack::ModelSpec& spec = p.scene.model;
  flextrack::RunSpec& run = p.scene.run;
  const flextrack::FeModel& st = spec.structure;
  const flextrack::FeModel& ve = spec.vehicle;
  p.length = p.scene.scales.length;
  p.speed = p.scene.scales.speed;
  p.omega1 = p.scene.scales.omega1;
  p.structure_mass = p.scene.scales.structure_mass;
  p.dofs = st.numDofs();
  for (const flextrack::Wheel& w : spec.wheels) {
    const int d = ve.dof(w.node, flextrack::Uy);
    p.wheel_mass.push_back(ve.M.coeff(d, d));
    p.wheel_offset.push_back(ve.nodes(w.node, 0) - st.nodes(st.elements[spec.rails[w.rail].elements.front()].a, 0));
  }
  if (c.example == 1) {
    const nlohmann::json& s = j.at("structure");
    p.EI = s.at("E").get<double>() * s.at("I").get<double>();
    p.rho = s.at("mass_per_length").get<double>();
    p.zeta = s.at("damping").at("modal_ratio").get<double>();
    const double g = spec.gravity.norm();
    p.wheel_weight = p.scene.wheel_weights;
    spec.gravity.setZero();
    spec.loads.clear();
    for (std::size_t k = 0; k < spec.wheels.size(); ++k)
      spec.loads.push_back({flextrack::NodalLoad::Body::Vehicle, spec.wheels[k].node, flextrack::Uy, -p.wheel_weight[k], {}});
    if (!(g > 0)) throw std::runtime_error(c.scene + ": example 1 needs gravity");
    run.initial.kind = flextrack::InitialState::Kind::Rest;
    p.probe_names = {"midspan", "quarter"};
    p.probe_nodes = {nodeAt(st, 0.5 * p.length, 0), nodeAt(st, 0.25 * p.length, 0)};
  } else {
    p.wheel_weight.assign(spec.wheels.size(), 0.0);
    p.probe_names = {"left_tip", "right_tip"};
    p.probe_nodes = {21, 41};
  }
  run.probes.clear();
  for (std::size_t i = 0; i < p.probe_nodes.size(); ++i) {
    flextrack::Probe pr;
    pr.kind = flextrack::Probe::Kind::StructureDof;
    pr.node = p.probe_nodes[i];
    pr.component = flextrack::Uy;
    pr.label = p.probe_names[i];
    run.probes.push_back(pr);
    p.probe_dofs.push_back(st.dof(pr.node, flextrack::Uy));
    p.probe_x.push_back(st.nodes(pr.node, 0));
  }
  run.wheel_forces = true;
  run.energy = false;
  // Sample times: the library's output grid t0 + k dt_out, k = 0..n, the last one t_end.
  const double span = run.t_end - run.t_start;
  const long n = std::max(1L, static_cast<long>(std::ceil(span / run.output_dt - 1e-9)));
  p.times.resize(n + 1);
  for (long k = 0; k <= n; ++k) p.times[k] = std::min(run.t_start + k * run.output_dt, run.t_end);
  return p;
}

/// Reduced model with m1 structure modes and the given integrator.
/// `explicit_step_limit` > 0 replaces the run's budget of explicit Runge-Kutta steps at the
/// stability limit (RunSpec::explicit_step_limit): a run over it is refused (ok = false, the
/// library's message) before integrating.
inline History runReduced(const Prepared& p, int m1, const flextrack::IntegratorOptions& io,
                          double explicit_step_limit = 0) {
  const double t0 = processCpuSeconds();
  flextrack::ModelSpec spec = p.scene.model;
  spec.structure_modes = m1;
  const flextrack::ReducedModel model(std::move(spec));
  flextrack::RunSpec run = p.scene.run;
  run.integrator = io;
  if (explicit_step_limit > 0) run.explicit_step_limit = explicit_step_limit;
  flextrack::RunResult r;
  try {
    r = flextrack::simulate(model, run);
  } catch (const std::invalid_argument& e) {  // refused up front (the explicit-step guard)
    History h;
    h.ok = false;
    h.message = e.what();
    return h;
  }
  History h;
  h.seconds = processCpuSeconds() - t0;  // harness/cpu_time.hpp: CPU, not wall, time
  h.ok = r.ok;
  h.message = r.message;
  h.steps = r.stats.steps;
  const int nt = static_cast<int>(r.rows.size()), np = static_cast<int>(p.probe_dofs.size());
  const int nw = static_cast<int>(p.wheel_mass.size());
  if (nt != p.times.size()) {
    h.ok = false;
    h.message += " (" + std::to_string(nt) + " samples, expected " + std::to_string(p.times.size()) + ")";
    return h;
  }
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < r.columns.size(); ++i)
      if (r.columns[i] == name) return static_cast<int>(i);
    throw std::runtime_error("reduced run has no column '" + name + "'");
  };
  std::vector<int> pc, fc;
  for (int j = 0; j < np; ++j) pc.push_back(col(p.probe_names[j] + " [m]"));
  for (int k = 0; k < nw; ++k) fc.push_back(col("F_w" + std::to_string(k) + "_y [N]"));
  h.t.resize(nt);
  h.probes.resize(nt, np);
  h.loads.resize(nt, nw);
  for (int i = 0; i < nt; ++i) {
    h.t[i] = r.rows[i][0];
    for (int j = 0; j < np; ++j) h.probes(i, j) = r.rows[i][pc[j]];
    for (int k = 0; k < nw; ++k) h.loads(i, k) = -r.rows[i][fc[k]];
  }
  return h;
}

/// Lowest flexible mode of (K, M) of the structure (dense, Eigen; independent of the library's
/// modal code), scaled so that its largest translation is `amplitude`, with the sign that gives
/// `tip_sign` * value >= 0 at DOF `tip_dof`.
inline Eigen::VectorXd firstFlexibleMode(const flextrack::FeModel& st, double amplitude, int tip_dof, double tip_sign) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(st.K), Eigen::MatrixXd(st.M));
  if (es.info() != Eigen::Success) throw std::runtime_error("structure eigenproblem failed");
  const Eigen::VectorXd& lam = es.eigenvalues();
  int j = 0;
  while (j < lam.size() && std::abs(lam[j]) <= 1e-10 * lam.cwiseAbs().maxCoeff()) ++j;
  Eigen::VectorXd phi = es.eigenvectors().col(j);
  double peak = 0;
  for (int node = 0; node < st.numNodes(); ++node)
    for (int c = 0; c < 3; ++c)
      if (st.dof(node, c) >= 0) peak = std::max(peak, std::abs(phi[st.dof(node, c)]));
  phi *= amplitude / peak;
  if (tip_sign * phi[tip_dof] < 0) phi = -phi;
  return phi;
}

/// Simbody full-order model of the prepared case. `q0` is the initial structure displacement
/// (empty = rest).
inline History runSimbody(const Prepared& p, const flextrack::validation::FullOrderOptions& base,
                          const Eigen::VectorXd& q0 = Eigen::VectorXd()) {
  namespace fv = flextrack::validation;
  const double t0 = processCpuSeconds();
  const flextrack::ModelSpec& spec = p.scene.model;
  fv::FullOrderScene sc;
  sc.structure = spec.structure;
  sc.vehicle = spec.vehicle;
  for (std::size_t k = 0; k < spec.wheels.size(); ++k) {
    sc.wheel_nodes.push_back(spec.wheels[k].node);
    fv::FullOrderRail r;
    r.elements = spec.rails[spec.wheels[k].rail].elements;
    r.offset = p.wheel_offset[k];
    sc.rails.push_back(r);
  }
  const std::shared_ptr<const flextrack::MotionProfile> mo = p.scene.run.motion;
  sc.s = [mo](double t) { return mo->s(t); };
  sc.s_dot = [mo](double t) { return mo->sDot(t); };
  sc.s_ddot = [mo](double t) { return mo->sDdot(t); };
  sc.motion_breakpoints = mo->breakpoints(p.scene.run.t_start, p.scene.run.t_end);
  sc.gravity = spec.gravity;
  sc.vehicle_load = Eigen::VectorXd::Zero(spec.vehicle.numDofs());
  sc.structure_load = Eigen::VectorXd::Zero(spec.structure.numDofs());
  for (const flextrack::NodalLoad& l : spec.loads) {
    if (l.shape) throw std::runtime_error("runSimbody: time-varying loads are not supported");
    if (l.body == flextrack::NodalLoad::Body::Vehicle) sc.vehicle_load[spec.vehicle.dof(l.node, l.component)] += l.value;
    else sc.structure_load[spec.structure.dof(l.node, l.component)] += l.value;
  }
  using DK = flextrack::DampingSpec::Kind;
  if (spec.structure_damping.kind == DK::Modal) {
    if (spec.structure_damping.ratios.size() != 0) throw std::runtime_error("runSimbody: per-mode ratios");
    sc.structure_damping.kind = fv::FullOrderDamping::Kind::Modal;
    sc.structure_damping.zeta = spec.structure_damping.ratio;
  } else if (spec.structure_damping.kind != DK::None) {
    throw std::runtime_error("runSimbody: only modal or no structure damping");
  }
  sc.structure_q0 = q0;
  fv::FullOrderOptions o = base;
  o.t0 = p.scene.run.t_start;
  o.output_times.assign(p.times.data(), p.times.data() + p.times.size());
  o.probes = p.probe_dofs;
  const fv::FullOrderResult r = fv::runFullOrder(sc, o);
  History h;
  h.seconds = processCpuSeconds() - t0;  // harness/cpu_time.hpp: CPU, not wall, time
  h.ok = r.ok;
  h.message = r.message;
  h.steps = r.steps;
  h.bodies = r.num_bodies;
  h.coordinates = r.num_coordinates;
  h.constraints = r.num_constraints;
  h.t = r.times;
  h.probes = r.probes;
  const int nw = static_cast<int>(r.contact_forces.size());
  h.loads.resize(r.times.size(), nw);
  for (int k = 0; k < nw; ++k) h.loads.col(k) = -r.contact_forces[k].col(1);
  if (h.t.size() != p.times.size()) {
    h.ok = false;
    h.message += " (" + std::to_string(h.t.size()) + " samples, expected " + std::to_string(p.times.size()) + ")";
  }
  return h;
}

/// Series reference: example 1 the pinned-pinned moving-mass Galerkin series of the scene's
/// beam with n modes; example 2 the equivalent free-free beam (length, mass, first frequency
/// of the truss) with n flexible modes, starting in its first mode with the left tip at
/// `tip0`. Probes: the deflection at probe_x; example 2 returns TOTAL deflection (rigid-body
/// motion included) in `probes` and the elastic part in `elastic` if given.
inline History runSeries(const Prepared& p, int n, double tip0 = 0, Eigen::MatrixXd* elastic = nullptr) {
  namespace fs = flextrack::validation::series;
  const double t0 = processCpuSeconds();
  std::vector<fs::Wheel> wheels;
  for (std::size_t k = 0; k < p.wheel_mass.size(); ++k)
    wheels.push_back(fs::Wheel{p.wheel_mass[k], p.wheel_weight[k], p.wheel_offset[k]});
  fs::MovingMassOptions o;
  o.n_modes = n;
  o.speed = p.speed;
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(p.probe_x.data(), p.probe_x.size());
  fs::MovingMassResult r;
  if (p.c.example == 1) {
    fs::PinnedBeam b;
    b.length = p.length;
    b.EI = p.EI;
    b.rho = p.rho;
    b.zeta = p.zeta;
    r = fs::simulatePinnedMovingMasses(b, wheels, o, p.times, x);
  } else {
    fs::FreeBeam b;
    b.length = p.length;
    b.rho = p.structure_mass / p.length;
    const double beta1 = fs::freeFreeBetaL(1) / p.length;
    b.EI = b.rho * std::pow(p.omega1 / (beta1 * beta1), 2);  // omega_1 = beta_1^2 sqrt(EI / rho)
    o.q0 = fs::freeFreeFirstModeState(tip0, n);
    r = fs::simulateFreeFreeMovingMasses(b, wheels, o, p.times, x);
    if (elastic) *elastic = r.elastic_deflection;
  }
  History h;
  h.seconds = processCpuSeconds() - t0;  // harness/cpu_time.hpp: CPU, not wall, time
  h.t = r.time;
  h.probes = r.deflection;
  h.loads = r.contact_force;
  return h;
}

/// mask[k][i]: wheel k is on the structure at sample i and at least `margin` * L from both of
/// its ends (example 1: the series' contact force does not converge near the exit support).
inline std::vector<std::vector<bool>> wheelOnSpan(const Prepared& p, double margin) {
  std::vector<std::vector<bool>> mask(p.wheel_offset.size(), std::vector<bool>(p.times.size(), false));
  for (std::size_t k = 0; k < p.wheel_offset.size(); ++k)
    for (Eigen::Index i = 0; i < p.times.size(); ++i) {
      const double x = p.scene.run.motion->s(p.times[i]) + p.wheel_offset[k];
      mask[k][i] = x >= margin * p.length && x <= (1 - margin) * p.length;
    }
  return mask;
}

// Run `f` `n` times (or until a run fails); the last history with the median CPU time of the
// runs (cpu_time.hpp). For the timing rows of validate and tight_error.
template <class F>
History timed(int n, F&& f) {
  std::vector<double> t;
  History last;
  for (int i = 0; i < n; ++i) {
    last = f();
    t.push_back(last.seconds);
    if (!last.ok) break;
  }
  last.seconds = median(t);
  return last;
}

}  // namespace flextrack::validation::harness
