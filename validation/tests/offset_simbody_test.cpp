// Contact offset against the Simbody full-order model: wheels on a running line
// above or beside the beam axis (FullOrderRail::contact_offset in Simbody, Rail::offset in
// flextrack), every mode of both bodies kept in flextrack, so the only differences left are the
// integrators' errors. The Simbody model writes the offset's kinematics again (the section
// rotation of the Hermite element and its s-derivatives, validation/simbody/full_order.cpp).
#define BOOST_TEST_MODULE offset_simbody
#include <boost/test/unit_test.hpp>

#include "simbody/full_order.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "flextrack_vs_reference.hpp"
#include "wheel_scenes.hpp"

using namespace flextrack;
using namespace flextrack::validation;
using flextrack::validation::compare::Quantity;
namespace sc = flextrack::validation::scenes;

namespace {

using sc::WheelCase;
using Case = WheelCase;
constexpr int kSamples = WheelCase::kSamples;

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
  const ReducedModel model = sc::reducedModel(c);
  BOOST_REQUIRE(model.modelTerms().contact_offset);
  const RunResult a = sc::runFlextrack(model, c, 1e-4), b = sc::runFlextrack(model, c, 5e-5);
  // Simbody's allowance: rkm at accuracy 1e-8 relative per step, accumulating at most linearly
  // over its ~1e3 steps between jumps: 1e-5 of the peak (1e-9: 12.3 s for this program instead
  // of 9.5 s, and no difference printed moves by more than 1 %, e.g. 2.77e-7 vs 2.76e-7 rad
  // for the twist).
  const FullOrderResult s = sc::runSimbody(c, 1e-8);
  flextrack::validation::compare::againstReference(a, b, quantities(c, s), 1e-5);
  Case plain = c;
  plain.offset.setZero();
  plain.vehicle.nodes.rowwise() -= c.offset.transpose();
  const RunResult p = sc::runFlextrack(sc::reducedModel(plain), plain, 5e-5);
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
