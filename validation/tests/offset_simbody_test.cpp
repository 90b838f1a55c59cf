// Contact offset (issue 12 item 3) against the Simbody full-order model: wheels on a running line
// above or beside the beam axis (FullOrderRail::contact_offset in Simbody, Rail::offset in
// flextrack), every mode of both bodies kept in flextrack, so the only differences left are the
// integrators' errors. The Simbody model writes the offset's kinematics again (the section
// rotation of the Hermite element and its s-derivatives, validation/simbody/full_order.cpp).
#define BOOST_TEST_MODULE offset_simbody
#include <boost/test/unit_test.hpp>

#include "simbody/full_order.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "flextrack/reduced_model.hpp"
#include "flextrack/simulation.hpp"
#include "flextrack_vs_reference.hpp"
#include "wheel_scenes.hpp"

using namespace flextrack;
using namespace flextrack::validation;
using flextrack_validation::compare::Quantity;
namespace sc = flextrack_validation::scenes;

namespace {

constexpr int kSamples = 50;
constexpr int kMidNode = 3;
constexpr double kSpeed = 5.0, kEnd = 0.5;

struct Case {
  FeModel structure, vehicle;
  Eigen::Vector3d offset;          // running line from the beam axis [m], global
  Eigen::Vector3d gravity;
  std::vector<double> wheel_x;     // the wheels' rail coordinates at s = 0
  std::vector<std::pair<int, std::string>> probes;  // (component at midspan, label)
};

ReducedModel reducedModel(const Case& c) {
  ModelSpec spec;
  spec.structure = c.structure;
  Rail rail;
  for (int e = 0; e < 6; ++e) rail.elements.push_back(e);
  rail.approach_length = rail.exit_length = 3;
  rail.offset = c.offset;
  spec.rails = {rail};
  spec.vehicle = c.vehicle;
  for (int k = 0; k < static_cast<int>(c.wheel_x.size()); ++k) spec.wheels.push_back(Wheel{k, 0});
  spec.gravity = c.gravity;
  spec.structure_modes = spec.structure.numDofs();  // all modes of both bodies
  spec.vehicle_modes = spec.vehicle.numDofs() - c.structure.dim * static_cast<int>(c.wheel_x.size());
  spec.structure_damping.kind = DampingSpec::Kind::Modal;
  spec.structure_damping.ratio = 0.02;
  return ReducedModel(spec);
}

RunResult runFlextrack(const ReducedModel& model, const Case& c, double dt) {
  RunSpec run;
  run.motion = makeConstantSpeed(0.0, kSpeed);
  run.integrator.kind = IntegratorKind::GeneralizedAlpha;
  run.integrator.rho_inf = 0.9;
  run.integrator.dt = dt;
  run.t_end = kEnd;
  run.output_dt = kEnd / kSamples;
  for (const auto& [comp, label] : c.probes) {
    Probe p;
    p.kind = Probe::Kind::StructureDof;
    p.node = kMidNode;
    p.component = comp;
    p.label = label;
    run.probes.push_back(p);
  }
  RunResult res = simulate(model, run);
  BOOST_REQUIRE_MESSAGE(res.ok, res.message);
  BOOST_REQUIRE(res.rows.size() == static_cast<size_t>(kSamples + 1));
  return res;
}

FullOrderResult runSimbody(const Case& c, double accuracy) {
  FullOrderScene f;
  f.structure = c.structure;
  f.vehicle = c.vehicle;
  for (int k = 0; k < static_cast<int>(c.wheel_x.size()); ++k) {
    f.wheel_nodes.push_back(k);
    FullOrderRail fr;
    for (int e = 0; e < 6; ++e) fr.elements.push_back(e);
    fr.offset = c.wheel_x[k];
    fr.contact_offset = c.offset;
    f.rails.push_back(fr);
  }
  f.s = [](double t) { return kSpeed * t; };
  f.s_dot = [](double) { return kSpeed; };
  f.s_ddot = [](double) { return 0.0; };
  f.gravity = c.gravity;
  f.structure_damping.kind = FullOrderDamping::Kind::Modal;
  f.structure_damping.zeta = 0.02;
  FullOrderOptions o;
  o.integrator = "rkm";
  o.accuracy = accuracy;
  for (int i = 0; i <= kSamples; ++i) o.output_times.push_back(i * kEnd / kSamples);
  for (const auto& [comp, label] : c.probes) o.probes.push_back(c.structure.dof(kMidNode, comp));
  const FullOrderResult r = runFullOrder(f, o);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  BOOST_REQUIRE(r.times.size() == kSamples + 1);
  BOOST_TEST_MESSAGE("Simbody: " << r.steps << " steps, " << r.events.size() << " velocity jumps, "
                                 << r.num_constraints << " multipliers");
  return r;
}

// Every probe and every wheel force component of the model's dimension.
std::vector<Quantity> quantities(const Case& c, const FullOrderResult& s) {
  std::vector<Quantity> qs;
  for (int p = 0; p < static_cast<int>(c.probes.size()); ++p)
    qs.push_back({c.probes[p].second + " [" + (c.probes[p].first >= 3 ? "rad" : "m") + "]",
                  [&s, p](int i) { return s.probes(i, p); }});
  const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < static_cast<int>(c.wheel_x.size()); ++k)
    for (int d = 0; d < c.structure.dim; ++d)
      qs.push_back({"F_w" + std::to_string(k) + "_" + axis[d] + " [N]",
                    [&s, k, d](int i) { return s.contact_forces[k](i, d); }});
  return qs;
}

// Both runs, and the same runs without the offset: the offset must change the response well
// beyond the tolerance, or the comparison would not test it.
void check(const Case& c) {
  const ReducedModel model = reducedModel(c);
  BOOST_REQUIRE(model.modelTerms().contact_offset);
  const RunResult a = runFlextrack(model, c, 1e-4), b = runFlextrack(model, c, 5e-5);
  // Simbody's allowance: rkm at accuracy 1e-8 relative per step, accumulating at most linearly
  // over its ~1e3 steps between jumps: 1e-5 of the peak (1e-9: 12.3 s for this program instead
  // of 9.5 s, and no difference printed moves by more than 1 %, e.g. 2.77e-7 vs 2.76e-7 rad
  // for the twist).
  const FullOrderResult s = runSimbody(c, 1e-8);
  flextrack_validation::compare::againstReference(a, b, quantities(c, s), 1e-5);
  Case plain = c;
  plain.offset.setZero();
  plain.vehicle.nodes.rowwise() -= c.offset.transpose();
  const RunResult p = runFlextrack(reducedModel(plain), plain, 5e-5);
  double change = 0, peak = 0;
  for (int i = 0; i <= kSamples; ++i) {
    change = std::max(change, (p.rows[i] - b.rows[i]).cwiseAbs().maxCoeff());
    peak = std::max(peak, b.rows[i].cwiseAbs().maxCoeff());
  }
  BOOST_TEST_MESSAGE("the offset changes the outputs by up to " << change << " (largest output " << peak << ")");
  BOOST_TEST(change > 1e-3 * peak);
}

}  // namespace

// Planar: the flexible triangle vehicle on a running line 0.3 m above the axis of a pinned beam.
// The beam's bending rotation moves the contact points along the track (u - h theta_z), which
// couples the vertical load to the axial motion and the wheels' axial forces.
BOOST_AUTO_TEST_CASE(vehicle_on_a_rail_above_the_axis_matches_the_full_order_model) {
  Case c;
  c.structure = sc::beam(2);
  c.offset = Eigen::Vector3d(0, 0.3, 0);
  c.vehicle = sc::triangleVehicle(0.3);
  c.gravity = Eigen::Vector3d(0, -9.81, 0);
  c.wheel_x = {1.3, 2.9};
  c.probes = {{Uy, "mid"}, {Ux, "mid axial"}};
  check(c);
}

// 3D: two wheel masses (600 kg, 400 kg) on a running line beside and above the axis of a pinned
// 3D beam: the eccentric weight twists the beam (torsion coupled to vertical bending).
BOOST_AUTO_TEST_CASE(wheels_beside_the_axis_twist_the_beam_as_in_the_full_order_model) {
  Case c;
  c.structure = sc::beam(3);
  c.offset = Eigen::Vector3d(0, -0.25, 0.15);
  Eigen::VectorXd masses(2);
  masses << 600, 400;
  Eigen::MatrixX3d at(2, 3);
  at << 1.3, -0.25, 0.15, 2.9, -0.25, 0.15;
  c.vehicle = makeWheelSet(3, masses, at);
  c.gravity = Eigen::Vector3d(0, 0, -9.81);
  c.wheel_x = {1.3, 2.9};
  c.probes = {{Uz, "mid"}, {Rx, "mid twist"}, {Uy, "mid lateral"}};
  check(c);
}
