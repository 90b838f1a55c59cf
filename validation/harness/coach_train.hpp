#pragma once
/// @file
/// The validation report's rows on trains of coaches (header-only, used by
/// validate_figures): an articulated train of sprung coaches (vehicle type "rail_vehicle") over
/// the 15 m reference bridge (reference_models/studies/hslm_bridge_15m.json) at its first
/// resonance speed v = f1 D, against the same train as moving forces, as moving masses and as a
/// rigid coach, and the moving-mass limit of a stiffened suspension. docs/validation/README.md,
/// "Trains of coaches".

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "harness/report.hpp"

namespace flextrack::validation::harness {

namespace coach_train {

using json = nlohmann::ordered_json;

/// The articulated train: N car bodies on N + 1 bogies 18 m apart, 2.0 m axle spacing within a
/// bogie (the intermediate coaches of HSLM-A1, EN 1991-2 Table 6.3: D = 18 m, d = 2.0 m), the
/// bogie, wheelset and suspension of the test suite's coach (tests/common/coach_equations.hpp),
/// the car-body mass chosen for 170 kN per axle (HSLM-A1's P) at an inner bogie, which carries
/// a car body's weight (two halves), its own and its wheelsets': 2 P = (m_c + m_b + 2 m_w) g.
constexpr double kD = 18.0, kAxles = 2.0, kBogie = 3040, kBogieJ = 3930, kWheelset = 1780;
constexpr double kPrimary = 1.18e6, kPrimaryC = 3.92e4, kSecondary = 5.3e5, kSecondaryC = 9.0e4;

inline json trainVehicle(int count, double stiffening, int modes, double g) {
  const double m_c = 2 * 170e3 / g - kBogie - 2 * kWheelset;
  const double a = kD / 2, b = kAxles / 2;
  json v = {{"type", "rail_vehicle"},
            {"articulated", true},
            {"count", count},
            {"coach_length", kD},
            {"offset", -(a + b) - 0.5},  // the front wheel 0.5 m before the bridge at s = 0
            {"car_body", {{"mass", m_c}, {"pitch_inertia", m_c * kD * kD / 12}}},
            {"bogie", {{"mass", kBogie}, {"pitch_inertia", kBogieJ}}},
            {"wheelset", {{"mass", kWheelset}}},
            {"primary", {{"stiffness", stiffening * kPrimary}, {"damping", kPrimaryC}}},
            {"secondary", {{"stiffness", stiffening * kSecondary}, {"damping", kSecondaryC}}},
            {"bogie_distance", kD},
            {"axle_distance", kAxles}};
  if (modes >= 0) v["modes"] = modes;
  return v;
}

/// The bridge scene with `vehicle` at speed v [m/s], step dt [s]: only the EN 1990 deck
/// acceleration at midspan (modes up to 54 Hz) sampled every 1 ms, to the last axle's exit.
/// Gravity on the vehicle only: the deck starts flat, so that the masses do not meet the kink
/// of the self-weight sag at the entry support (a plastic impact of every wheelset, and of the
/// whole coach when its suspension is rigid: an artefact of laying the rail straight on a
/// sagged deck, not of the vehicle models compared here).
inline json bridgeScene(const std::string& root, const json& vehicle, double v, double dt = 1e-4) {
  std::ifstream in(root + "/reference_models/studies/hslm_bridge_15m.json");
  json j = json::parse(in);
  j["vehicle"] = vehicle;
  j["motion"]["speed"] = v;
  j["loads"]["gravity_on_structure"] = false;
  j["integrator"]["dt"] = dt;
  j["output"] = {{"dt", 1e-3},
                 {"probes", json::array({{{"label", "a"},
                                          {"rail", 0},
                                          {"fraction", 0.5},
                                          {"quantity", "acceleration"},
                                          {"acceleration_cutoff", "en1990"}},
                                         {{"label", "w"}, {"rail", 0}, {"fraction", 0.5}}})},
                 {"wheel_forces", false},
                 {"energy", false}};
  return j;
}

struct Run {
  Eigen::VectorXd t, a;
  double peak = 0;
  double w_peak = 0;    ///< peak |midspan deflection| [m]
  /// The integrator's error in the two peaks, from a run at twice the step.
  double estimate = 0, w_estimate = 0;
};

inline Run runOnce(const std::string& root, const json& scene) {
  const Scene sc = parseScene(scene.dump(), root + "/reference_models/studies/hslm_bridge_15m.json");
  const ReducedModel model(sc.model);
  const RunResult r = simulate(model, sc.run);
  if (!r.ok) throw std::runtime_error("coach train: run failed: " + r.message);
  int t = -1, a = -1, w = -1;
  for (std::size_t k = 0; k < r.columns.size(); ++k) {
    if (r.columns[k] == "t [s]") t = static_cast<int>(k);
    if (r.columns[k] == "a [m/s^2]") a = static_cast<int>(k);
    if (r.columns[k] == "w [m]") w = static_cast<int>(k);
  }
  if (t < 0 || a < 0 || w < 0) throw std::runtime_error("coach train: no 't [s]', 'a [m/s^2]' or 'w [m]' column");
  Run out;
  out.t.resize(r.rows.size());
  out.a.resize(r.rows.size());
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    out.t[i] = r.rows[i](t);
    out.a[i] = r.rows[i](a);
    out.peak = std::max(out.peak, std::abs(out.a[i]));
    out.w_peak = std::max(out.w_peak, std::abs(r.rows[i](w)));
  }
  return out;
}

/// The run at `scene`'s step dt and at 2 dt: its history at dt and the error estimate of
/// generalized-alpha (second order) by step doubling, |peak(2 dt) - peak(dt)| / 3.
inline Run run(const std::string& root, json scene) {
  const Run fine = runOnce(root, scene);
  scene["integrator"]["dt"] = 2 * scene["integrator"]["dt"].get<double>();
  const Run coarse = runOnce(root, scene);
  Run r = fine;
  r.estimate = std::abs(coarse.peak - fine.peak) / 3;
  r.w_estimate = std::abs(coarse.w_peak - fine.w_peak) / 3;
  return r;
}

/// The lowest and highest natural frequencies [rad/s] of a body's (K, M) on the DOFs not in
/// `fixed`.
inline std::pair<double, double> frequencyRange(const FeModel& body, const std::vector<bool>& fixed) {
  std::vector<int> keep;
  for (int i = 0; i < body.numDofs(); ++i)
    if (!fixed[i]) keep.push_back(i);
  const Eigen::MatrixXd K(body.K), M(body.M);
  const int n = static_cast<int>(keep.size());
  Eigen::MatrixXd k(n, n), m(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      k(r, c) = K(keep[r], keep[c]);
      m(r, c) = M(keep[r], keep[c]);
    }
  const Eigen::VectorXd w2 = Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(k, m).eigenvalues();
  return {std::sqrt(w2(0)), std::sqrt(w2(n - 1))};
}

/// The same axles as `vehicle_scene`'s rail vehicle, each its static load Q0 as a moving force
/// (inertia false) or as a moving mass Q0 / g (inertia true).
inline json axleVehicle(const Scene& coach, bool inertia) {
  json loads = json::array(), offsets = json::array();
  for (std::size_t k = 0; k < coach.model.wheels.size(); ++k) {
    loads.push_back(coach.wheel_weights.at(k));
    offsets.push_back(coach.model.vehicle.nodes(coach.model.wheels[k].node, 0));
  }
  return {{"type", "wheels"}, {"axle_loads", {{"N", loads}}}, {"offsets", offsets}, {"inertia", inertia}};
}

/// The table's cells of a run: the peaks with their error estimates, the ratio to `forces`.
inline std::vector<std::string> peakCells(const Run& r, const Run& forces) {
  return {num(r.peak, 4) + " (" + num(r.estimate, 2) + ")", num(r.peak / forces.peak, 4),
          num(1e3 * r.w_peak, 5) + " (" + num(1e3 * r.w_estimate, 2) + ")"};
}

/// What the stiffened rows are compared with.
struct Limit {
  std::string root, path;
  int count = 0;
  double omega1 = 0, v = 0;
  std::vector<bool> wheel;  ///< the coach's DOFs at its wheels (fixed for f_s)
  Run forces, rigid;
};

/// The row of the coach train with both suspensions multiplied by `stiffening`; `ok` is set
/// false when a row in the limit (f_s >= 10 f1) is outside its allowance.
inline std::vector<std::string> stiffenedRow(const Limit& l, double stiffening, bool& ok) {
  const double g = 9.81;
  const Scene stiff = parseScene(bridgeScene(l.root, trainVehicle(l.count, stiffening, -1, g), l.v).dump(), l.path);
  const auto [omega_s, omega_max] = frequencyRange(stiff.model.vehicle, l.wheel);
  // The step resolves the stiffest suspension mode, omega_max dt <= 0.3, at most 0.1 ms.
  const Run r = run(l.root, bridgeScene(l.root, trainVehicle(l.count, stiffening, -1, g), l.v, std::min(1e-4, 0.3 / omega_max)));
  const double ratio = l.omega1 / omega_s;
  // Allowance for the midspan deflection. Steadily shaken at the bridge's omega_1, a
  // suspension of frequency omega_s transmits the inertia of what it carries amplified by
  // 1 / (1 - (omega_1/omega_s)^2): second order. The wheels that enter over the vibrating
  // deck's support meet a kink (plastic impact, docs/theory.md "Velocity updates"): the rigid
  // coach takes the impulse J at once, the stiffened one rings at ~omega_s with a force
  // ~J omega_s, which moves the deck by ~J omega_s / (M omega_s^2) = J / (M omega_s) against
  // the impulse's own J / (M omega_1): first order, omega_1 / omega_s. So the vehicle's
  // inertia effect on the deck (rigid coaches against moving forces) may change by that
  // fraction, plus three times both runs' integrator error estimates. It holds only in the
  // limit: the rows with omega_s >= 10 omega_1 are checked. (The deck acceleration has no such
  // limit: a deck mode forced far above its frequency has the acceleration F / M, so the
  // ringing's ~J omega_s grows with the stiffness.)
  const double inertia = std::abs(l.rigid.w_peak - l.forces.w_peak);
  const double diff = std::abs(r.w_peak - l.rigid.w_peak), allow = ratio * inertia + 3 * (r.w_estimate + l.rigid.w_estimate);
  const bool checked = ratio <= 0.1;
  if (checked) ok = ok && diff <= allow;
  std::vector<std::string> cells = {"coaches, suspension x " + num(stiffening, 3)};
  for (const std::string& c : peakCells(r, l.forces)) cells.push_back(c);
  for (const std::string& c : {num(omega_s / (2 * std::numbers::pi), 4), num(ratio, 3), num(1e3 * diff, 3), num(1e3 * allow, 3),
                               std::string(!checked ? "(f_s < 10 f1: not checked)" : diff <= allow ? "yes" : "**no**")})
    cells.push_back(c);
  return cells;
}

/// The section's text above its table.
inline std::string description(int count, double f1, double v) {
  return "### Trains of coaches on the 15 m bridge at resonance\n\n"
         "An articulated train of " + std::to_string(count) + " car bodies on " + std::to_string(count + 1) +
         " bogies (vehicle type `rail_vehicle`): bogies D = 18 m apart, 2.0 m between the axles of a bogie (the "
         "intermediate coaches of HSLM-A1, EN 1991-2 Table 6.3), the bogie, wheelset and suspension of the test "
         "suite's coach (tests/common/coach_equations.hpp), the car-body mass for 170 kN per inner axle. Bridge: "
         "reference_models/studies/hslm_bridge_15m.json (4 bending modes, f1 = " + num(f1, 4) +
         " Hz, 1.35 % + EN 1991-2 additional damping), at its first resonance speed v = f1 D = " + num(v, 4) +
         " m/s; gravity on the train only (`gravity_on_structure` false: the deck starts flat). Peaks over the "
         "crossing of the midspan deck acceleration with the modes up to 54 Hz (EN 1990 A2.4.4.2.1) and of the "
         "midspan deflection. The same axles as moving forces (each wheel's static load Q0) and as moving masses "
         "(Q0 / g); the rigid coaches are the coaches with their suspension statically condensed (no coach mode "
         "kept: exactly the rigid-mass vehicle, coach_rigid_limit_test); the stiffened coaches keep every mode, "
         "both suspensions multiplied by the factor. Checked: the sprung train's peak deck acceleration is below "
         "the moving forces'. Moving-mass limit: the stiffened coaches' peak deflection "
         "must approach the rigid coaches' within (f1 / f_s) |w_rigid - w_forces| + 3 (both integrator error "
         "estimates), f_s the lowest natural frequency of the coach on fixed wheels, for f_s >= 10 f1 (the "
         "derivation, and why the deck acceleration has no such limit, is in validation/harness/coach_train.hpp). "
         "Generalized-alpha at dt = 0.1 ms, for the stiffened coaches 0.3 / omega_max (their stiffest mode); the "
         "error estimate is |peak(2 dt) - peak(dt)| / 3.\n\n";
}

}  // namespace coach_train

/// The section of the report; writes DIR/coach_train.csv, coach_train_history.csv and its plot.
/// `ok` is set false when the sprung train's peak deck acceleration is not below the moving
/// forces', or a stiffened coach train is outside its moving-mass-limit allowance.
inline std::string coachTrainSection(const std::string& root, const std::string& out, bool& ok) {
  using namespace coach_train;
  const double g = 9.81, pi = std::numbers::pi;
  Limit l;
  l.root = root;
  l.path = root + "/reference_models/studies/hslm_bridge_15m.json";
  l.count = 10;
  // The bridge's f1 and the resonance speed v = f1 D (the car bodies pass once per period).
  const Scene coach = parseScene(bridgeScene(root, trainVehicle(l.count, 1, -1, g), 1.0).dump(), l.path);
  l.omega1 = frequencyRange(coach.model.structure, std::vector<bool>(coach.model.structure.numDofs(), false)).first;
  l.v = l.omega1 / (2 * pi) * kD;
  l.wheel.assign(coach.model.vehicle.numDofs(), false);
  for (const Wheel& w : coach.model.wheels)
    for (int c = 0; c < 6; ++c)
      if (coach.model.vehicle.dof(w.node, c) >= 0) l.wheel[coach.model.vehicle.dof(w.node, c)] = true;

  l.forces = run(root, bridgeScene(root, axleVehicle(coach, false), l.v));
  const Run masses = run(root, bridgeScene(root, axleVehicle(coach, true), l.v));
  l.rigid = run(root, bridgeScene(root, trainVehicle(l.count, 1, 0, g), l.v));
  const Run sprung = run(root, bridgeScene(root, trainVehicle(l.count, 1, -1, g), l.v));
  Table t{{"vehicle model", "peak deck acceleration [m/s^2] (error estimate)", "/ moving forces",
           "peak midspan deflection [mm] (error estimate)", "lowest suspension frequency f_s [Hz]", "f1 / f_s",
           "deflection: abs(w - w_rigid) [mm]", "allowance [mm]", "within"}};
  auto row = [&](const std::string& name, const Run& r) {
    std::vector<std::string> cells = {name};
    for (const std::string& c : peakCells(r, l.forces)) cells.push_back(c);
    for (int k = 0; k < 5; ++k) cells.push_back("");
    t.add(cells);
  };
  row("moving forces (Q0)", l.forces);
  row("moving masses (Q0 / g)", masses);
  row("rigid coaches (suspension condensed, modes 0)", l.rigid);
  row("sprung coaches", sprung);
  // The known reduction: the suspension keeps most of the car bodies' inertia off the deck and
  // its dampers dissipate; the sprung train's peak deck acceleration is below the moving
  // forces' (checked).
  ok = ok && sprung.peak < l.forces.peak;
  for (double s : {1e2, 1e4, 1e6}) t.add(stiffenedRow(l, s, ok));
  writeText(out + "/coach_train.csv", t.csv());
  writeColumns(out + "/coach_train_history.csv", {"t [s]", "moving forces", "moving masses", "rigid coaches", "sprung coaches"},
               {l.forces.t, l.forces.a, masses.a, l.rigid.a, sprung.a});
  gnuplot(out, "coach_train_history",
          "set xlabel 't [s]'\nset ylabel 'midspan deck acceleration, modes to 54 Hz [m/s^2]'\nset grid\n"
          "plot 'coach_train_history.csv' u 1:2 w l t 'moving forces', '' u 1:3 w l t 'moving masses', "
          "'' u 1:4 w l t 'rigid coaches', '' u 1:5 w l lw 2 t 'sprung coaches'\n");
  return description(l.count, l.omega1 / (2 * pi), l.v) + t.markdown() +
         "\n![deck acceleration, coach train](coach_train_history.png)\n\n";
}

}  // namespace flextrack::validation::harness
