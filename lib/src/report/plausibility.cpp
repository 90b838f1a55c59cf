// Plausibility checks (flextrack/report/plausibility.hpp, scene_checks.hpp): notes on runs that
// complete but may mean little. Each note names its cause and the values behind it.

#include "flextrack/report/plausibility.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "scene/scene_checks.hpp"
#include "scene/scene_readers.hpp"
#include "common/text_detail.hpp"

namespace flextrack {

namespace {

using detail::num;

std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i], 6);
  return s + "]";
}

/// The motion runs backwards (rail coordinate decreasing) at the start of the run.
bool backward(const MotionProfile& m, double t0, double t1) {
  const double v = m.sDot(t0);
  return v < 0 || (v == 0 && m.s(t1) < m.s(t0));
}

void noExcitation(Scene& scene) {
  const ModelSpec& spec = scene.model;
  const InitialState& in = scene.run.initial;
  const bool at_rest = in.kind != InitialState::Kind::Mode || in.amplitude == 0;
  // A track irregularity excites the vehicle (and through it the structure) by itself.
  if (spec.gravity.norm() > 0 || !spec.loads.empty() || !at_rest || spec.irregularity) return;
  const char* start = in.kind == InitialState::Kind::Rest     ? "\"rest\""
                      : in.kind == InitialState::Kind::Static ? "\"static\""
                                                              : "\"mode\" with amplitude 0";
  std::string n = std::string("nothing loads the structure: no loads.gravity, no loads.nodal, and initial.type ") +
                  start + " (it starts undeformed and at rest): the response is identically zero";
  if (!scene.run.motion->constantSpeed())
    n += " but for the along-rail inertia forces of the accelerating vehicle";
  scene.notes.push_back(n + " (add \"loads\": {\"gravity\": [0, -9.81]} for the vehicle's weight)");
}

void wheelsStartOn(Scene& scene, const detail::SceneCheckInput& in) {
  const ModelSpec& spec = scene.model;
  const double t0 = scene.run.t_start, s0 = scene.run.motion->s(t0);
  std::ostringstream on;
  std::vector<int> which;
  for (std::size_t k = 0; k < spec.wheels.size(); ++k) {
    const int r = spec.wheels[k].rail;
    const double L = in.rail_lengths[r], sigma = s0 + in.offsets[k];
    if (sigma > 1e-9 * L && sigma < L * (1 - 1e-9)) {
      on << (which.empty() ? "" : ", ") << "wheel " << k << " at rail coordinate " << num(sigma, 6) << " m";
      if (in.rail_lengths.size() > 1) on << " of rail " << r;
      which.push_back(static_cast<int>(k));
    }
  }
  // A vehicle wholly on the structure is parked there on purpose (a start from rest on the
  // span); one that straddles the entrance, some wheels on and some not, is the signature of
  // offsets of the wrong sign (the leading wheel at the entrance, the others ahead of it).
  if (which.empty() || which.size() == spec.wheels.size()) return;
  std::ostringstream n;
  n << (which.size() == 1 ? "a wheel starts" : std::to_string(which.size()) + " wheels start")
    << " on the structure at time.start = " << num(t0, 6) << " s (s = " << num(s0, 6) << " m): " << on.str()
    << " (rail 0 runs from 0 to " << num(in.rail_lengths[0], 6) << " m; a wheel is at rail coordinate s + its offset)";
  bool positive = false;
  for (double o : in.offsets) positive = positive || o > 0;
  if (positive && !backward(*scene.run.motion, t0, scene.run.t_end) && scene.vehicle_type == "wheels") {
    std::vector<double> flipped;
    for (double o : in.offsets) flipped.push_back(o > 0 ? -o : o);
    n << "; the wheel offsets " << list(in.offsets) << " are positive, ahead of the reference point: a vehicle "
      << "that drives on from the approach has offsets <= 0 (vehicle.offsets " << list(flipped) << ")";
  }
  if (scene.run.initial.kind == InitialState::Kind::Rest && spec.gravity.norm() > 0)
    n << "; initial.type \"rest\" applies their weight at once (a step load; \"static\" starts from the deflected state)";
  scene.notes.push_back(n.str());
}

void neverOn(Scene& scene, const detail::SceneCheckInput& in) {
  const ModelSpec& spec = scene.model;
  const RunSpec& run = scene.run;
  double s_lo = 0, s_hi = 0;
  detail::motionRange(*run.motion, run.t_start, run.t_end, s_lo, s_hi);
  for (std::size_t k = 0; k < spec.wheels.size(); ++k) {
    const double L = in.rail_lengths[spec.wheels[k].rail];
    if (s_hi + in.offsets[k] > 0 && s_lo + in.offsets[k] < L) return;  // on the rail at some time
  }
  std::ostringstream n;
  n << "no wheel is on the structure during the run (t = " << num(run.t_start, 6) << " .. " << num(run.t_end, 6)
    << " s, s from " << num(run.motion->s(run.t_start), 6) << " to " << num(run.motion->s(run.t_end), 6)
    << " m; rail 0 runs from 0 to " << num(in.rail_lengths[0], 6) << " m): ";
  if (backward(*run.motion, run.t_start, run.t_end))
    n << in.travel_field << " runs the vehicle backwards, away from the structure (give a positive speed, "
      << "or start the vehicle past the far end to run it backwards across)";
  else
    n << "the vehicle does not reach it before time.end = " << num(run.t_end, 6) << " s";
  scene.notes.push_back(n.str());
}

void massUndefined(Scene& scene) {
  if (scene.scales.structure_mass > 0) return;
  scene.notes.push_back("rho l = 0 (" + scene.scales.structure_mass_source +
                        "): the structure's mass for mu = m / (rho l) is zero along every translation axis, so "
                        "mu is undefined; give it as structure.rho_l [kg]");
}

}  // namespace

namespace detail {

void addSceneNotes(Scene& scene, const SceneCheckInput& in) {
  noExcitation(scene);
  wheelsStartOn(scene, in);
  neverOn(scene, in);
  massUndefined(scene);
  speedNote(scene, in);
  unitsNote(scene);
}

}  // namespace detail

std::vector<double> staticWheelLoads(const Scene& scene) {
  const ModelSpec& spec = scene.model;
  if (spec.gravity.norm() == 0) return {};
  if (!scene.wheel_weights.empty()) return scene.wheel_weights;
  // A flexible vehicle on rigid rails: K u = f + R with the wheel translations c held (u_c = 0),
  // so u_i = K_ii^-1 f_i and the force of the vehicle on the rails is -R_c = f_c - K_ci u_i.
  const FeModel& v = spec.vehicle;
  const int n = v.numDofs(), dim = v.dim;
  std::vector<int> part(n, -1);  // index among the internal DOFs, or -1 for a wheel DOF
  for (const Wheel& w : spec.wheels)
    for (int c = 0; c < dim; ++c)
      if (w.constrained[c] && v.dof(w.node, c) >= 0) part[v.dof(w.node, c)] = -2;  // held; a free component is internal
  int ni = 0;
  for (int i = 0; i < n; ++i)
    if (part[i] == -1) part[i] = ni++;
  const Eigen::VectorXd f = gravityLoad(v, spec.gravity);
  Eigen::VectorXd fi(ni);
  std::vector<Eigen::Triplet<double>> kii;
  for (int i = 0; i < n; ++i)
    if (part[i] >= 0) fi(part[i]) = f(i);
  for (int col = 0; col < v.K.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(v.K, col); it; ++it)
      if (part[it.row()] >= 0 && part[it.col()] >= 0) kii.emplace_back(part[it.row()], part[it.col()], it.value());
  Eigen::VectorXd ui = Eigen::VectorXd::Zero(ni);
  if (ni > 0) {
    Eigen::SparseMatrix<double> Kii(ni, ni);
    Kii.setFromTriplets(kii.begin(), kii.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(Kii);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) return {};
    ui = ldlt.solve(fi);
  }
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i)
    if (part[i] >= 0) u(i) = ui(part[i]);
  const Eigen::VectorXd load = f - v.K * u;  // on the wheel DOFs: the force on the rails
  const Eigen::Vector3d gdir = spec.gravity.normalized();
  std::vector<double> out;
  for (const Wheel& w : spec.wheels) {
    double N = 0;
    for (int c = 0; c < dim; ++c)
      if (w.constrained[c] && v.dof(w.node, c) >= 0) N += load(v.dof(w.node, c)) * gdir(c);
    out.push_back(N);
  }
  return out;
}

std::vector<std::string> wheelForceNotes(const Scene& scene, const RunResult& result, double fraction) {
  return wheelForceNotes(scene, envelopeOf(result, scene.model.gravity, scene.model.structure.dim), fraction);
}

std::vector<std::string> wheelForceNotes(const Scene& scene, const CaseEnvelope& env, double fraction) {
  std::vector<std::string> notes;
  const std::vector<double> W = staticWheelLoads(scene);
  if (W.empty() || env.rows == 0) return notes;
  for (std::size_t k = 0; k < W.size() && k < env.wheels.size(); ++k) {
    if (!(W[k] > 0)) continue;
    const double lowest = env.wheels[k].min_normal, t_low = env.wheels[k].t, s_low = env.wheels[k].s;
    if (lowest >= fraction * W[k]) continue;
    notes.push_back("wheel " + std::to_string(k) + ": the normal contact force falls to " + num(lowest, 6) + " N, " +
                    num(100 * lowest / W[k], 3) + " % of its static value " + num(W[k], 6) + " N, at t = " +
                    num(t_low, 6) + " s (s = " + num(s_low, 6) + " m), below " + num(100 * fraction, 3) +
                    " %: the contact is " + (lowest < 0 ? "lost, the rail pulls the wheel down" : "nearly lost") +
                    " (the model keeps every wheel on its rail, no lift-off, so near that time the results are " +
                    "not those of a real vehicle)");
  }
  return notes;
}

std::vector<std::string> modeRoundoffNotes(const Modes& modes, double tolerance) {
  const Eigen::Index m = modes.lambda.size();
  if (modes.lambda_roundoff.size() != m) return {};
  const bool spread_known = modes.lambda_spread.size() == m;
  std::vector<int> bad;
  double floor = 0, spread = 0;
  for (int j = modes.firstFlexible(); j < m; ++j) {
    if (!(modes.lambda(j) > 0)) continue;
    const double share = modes.lambda_roundoff(j) / modes.lambda(j);
    if (share <= tolerance) continue;
    bad.push_back(j);
    floor = std::max(floor, share);
    if (spread_known) spread = std::max(spread, modes.lambda_spread(j) / modes.lambda(j));
  }
  if (bad.empty()) return {};
  const Eigen::VectorXd omega = modes.omega();
  const bool one = bad.size() == 1;
  std::ostringstream os;
  os << "structure mode" << (one ? " " : "s ");
  for (std::size_t i = 0; i < bad.size() && i < 5; ++i) os << (i ? ", " : "") << bad[i] + 1;
  if (bad.size() > 5) os << ", ... (" << bad.size() << " in all)";
  os << " of the " << m << " kept (omega " << num(omega(bad.front()), 4);
  if (!one) os << " .. " << num(omega(bad.back()), 4);
  os << " rad/s): the round-off floor of K phi in double precision is " << num(100 * floor, 2) << " % of "
     << (one ? "its" : "their") << " omega^2";
  if (spread_known)
    os << " (the eigen-solver's two estimates, the Lanczos Ritz value and phi^T K phi, differ by up to "
       << num(100 * spread, 2) << " %)";
  os << "; past 1 % the actual error can be of the floor's size or far larger. K cancels to about eps times the top"
        " of its spectrum, and the lowest modes of a model with many short elements along a long or deep span come"
        " near that. The tool cannot vouch for results that depend on "
     << (one ? "this mode" : "these modes") << "; check them on a model with fewer, longer elements along the span";
  return {os.str()};
}

}  // namespace flextrack
