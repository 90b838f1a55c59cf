#pragma once
// Shared by the harness tests of wheels (rolling_simbody_test, offset_simbody_test): a small
// flexible vehicle, a short beam, and one wheel case run both ways, through flextrack with every
// mode kept and through the Simbody full-order model, sampled at the same output times.

#include <boost/test/unit_test.hpp>

#include <Eigen/Core>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "flextrack/fe/fe_model.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "simbody/full_order.hpp"

namespace flextrack::validation::scenes {

/// Two wheels at x = 1.3 and 2.9 m and a 300 kg body at (2.0, 0.8) m joined by three bars (the
/// wheels to the body, 4e5 N/m, and to each other, 6e5 N/m); 20 kg at each wheel; lumped;
/// everything raised by `lift` (a wheel on a running line above the beam axis).
inline flextrack::FeModel triangleVehicle(double lift = 0) {
  using flextrack::FeModel;
  FeModel v;
  v.dim = 2;
  v.name = "triangle vehicle";
  v.nodes.resize(3, 3);
  v.nodes << 1.3, lift, 0, 2.9, lift, 0, 2.0, 0.8 + lift, 0;
  v.dof = Eigen::Matrix<int, Eigen::Dynamic, 6>::Constant(3, 6, -1);
  for (int n = 0; n < 3; ++n)
    for (int c = 0; c < 2; ++c) v.dof(n, c) = 2 * n + c;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(6, 6), M = Eigen::MatrixXd::Zero(6, 6);
  auto bar = [&](int a, int b, double k) {
    const Eigen::Vector2d d = (v.nodes.row(b) - v.nodes.row(a)).head<2>().transpose().normalized();
    const Eigen::Matrix2d ke = k * d * d.transpose();
    K.block<2, 2>(2 * a, 2 * a) += ke;
    K.block<2, 2>(2 * b, 2 * b) += ke;
    K.block<2, 2>(2 * a, 2 * b) -= ke;
    K.block<2, 2>(2 * b, 2 * a) -= ke;
  };
  bar(0, 2, 4e5);
  bar(1, 2, 4e5);
  bar(0, 1, 6e5);
  M.diagonal() << 20, 20, 20, 20, 300, 300;
  v.K = K.sparseView();
  v.M = M.sparseView();
  return v;
}

/// A pinned 6 m aluminium beam, 6 consistent-mass elements, planar or 3D (makeBeam's supports).
inline flextrack::FeModel beam(int dim = 2) {
  using namespace flextrack;
  BeamSection sec;
  sec.E = 70e9;
  sec.A = 0.01;
  sec.Iz = sec.Iy = 8.33e-6;
  sec.J = 2 * 8.33e-6;
  sec.G = 26e9;
  sec.rho = 2700;
  return makeBeam(dim, 6.0, 6, sec, MassKind::Consistent, BeamEnds::PinnedPinned);
}

/// A crossing of one rail along the 6 elements of `structure` at constant speed from rest.
struct WheelCase {
  flextrack::FeModel structure, vehicle;
  std::vector<double> wheel_x;  ///< vehicle node k is wheel k, at this rail coordinate at s = 0
  std::vector<std::array<bool, 3>> constrained;  ///< per wheel (empty: every translation held)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< running line from the beam axis [m]
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
  double speed = 5.0, t_end = 0.5;
  bool damped = true;  ///< 2 % modal damping of the structure
  std::vector<std::pair<int, std::string>> probes;  ///< (component at kMidNode, output label)
  static constexpr int kSamples = 50;
  static constexpr int kMidNode = 3;
  std::array<bool, 3> held(int k) const { return constrained.empty() ? std::array<bool, 3>{true, true, true} : constrained[k]; }
};

/// flextrack's model of the case with every mode of both bodies.
inline flextrack::ReducedModel reducedModel(const WheelCase& c) {
  using namespace flextrack;
  ModelSpec spec;
  spec.structure = c.structure;
  Rail rail;
  for (int e = 0; e < 6; ++e) rail.elements.push_back(e);
  rail.approach_length = rail.exit_length = 3;
  rail.offset = c.offset;
  spec.rails = {rail};
  spec.vehicle = c.vehicle;
  int held = 0;
  for (int k = 0; k < static_cast<int>(c.wheel_x.size()); ++k) {
    Wheel w{k, 0};
    w.constrained = c.held(k);
    for (int d = 0; d < c.structure.dim; ++d) held += w.constrained[d];
    spec.wheels.push_back(w);
  }
  spec.gravity = c.gravity;
  spec.structure_modes = spec.structure.numDofs();
  spec.vehicle_modes = spec.vehicle.numDofs() - held;  // a free wheel component is internal
  if (c.damped) spec.structure_damping.kind = DampingSpec::Kind::Modal;
  spec.structure_damping.ratio = 0.02;
  return ReducedModel(spec);
}

/// flextrack's crossing (generalized-alpha, rho_inf 0.9, step dt), kSamples + 1 output rows.
inline flextrack::RunResult runFlextrack(const flextrack::ReducedModel& model, const WheelCase& c, double dt) {
  using namespace flextrack;
  RunSpec run;
  run.motion = makeConstantSpeed(0.0, c.speed);
  run.integrator.kind = IntegratorKind::GeneralizedAlpha;
  run.integrator.rho_inf = 0.9;
  run.integrator.dt = dt;
  run.t_end = c.t_end;
  run.output_dt = c.t_end / WheelCase::kSamples;
  for (const auto& [comp, label] : c.probes) {
    Probe p;
    p.kind = Probe::Kind::StructureDof;
    p.node = WheelCase::kMidNode;
    p.component = comp;
    p.label = label;
    run.probes.push_back(p);
  }
  RunResult res = simulate(model, run);
  BOOST_REQUIRE_MESSAGE(res.ok, res.message);
  BOOST_REQUIRE(res.rows.size() == static_cast<size_t>(WheelCase::kSamples + 1));
  return res;
}

/// The Simbody full-order model's crossing (rkm at `accuracy`), at flextrack's output times.
inline flextrack::validation::FullOrderResult runSimbody(const WheelCase& c, double accuracy) {
  using namespace flextrack::validation;
  FullOrderScene f;
  f.structure = c.structure;
  f.vehicle = c.vehicle;
  for (int k = 0; k < static_cast<int>(c.wheel_x.size()); ++k) {
    f.wheel_nodes.push_back(k);
    f.wheel_constrained.push_back(c.held(k));
    FullOrderRail fr;
    for (int e = 0; e < 6; ++e) fr.elements.push_back(e);
    fr.offset = c.wheel_x[k];
    fr.contact_offset = c.offset;
    f.rails.push_back(fr);
  }
  const double v = c.speed;
  f.s = [v](double t) { return v * t; };
  f.s_dot = [v](double) { return v; };
  f.s_ddot = [](double) { return 0.0; };
  f.gravity = c.gravity;
  if (c.damped) f.structure_damping.kind = FullOrderDamping::Kind::Modal;
  f.structure_damping.zeta = 0.02;
  FullOrderOptions o;
  o.integrator = "rkm";
  o.accuracy = accuracy;
  for (int i = 0; i <= WheelCase::kSamples; ++i) o.output_times.push_back(i * c.t_end / WheelCase::kSamples);
  for (const auto& pr : c.probes) o.probes.push_back(c.structure.dof(WheelCase::kMidNode, pr.first));
  const FullOrderResult r = runFullOrder(f, o);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  BOOST_REQUIRE(r.times.size() == WheelCase::kSamples + 1);
  BOOST_TEST_MESSAGE("Simbody: " << r.steps << " steps, " << r.events.size() << " velocity jumps, "
                                 << r.num_constraints << " multipliers");
  return r;
}

}  // namespace flextrack::validation::scenes
