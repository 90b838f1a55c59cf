// The energies recover() reports for a vehicle at rest on an undeformed structure
// (flextrack/algorithm/recover.hpp; docs/theory.md, "Energy balance"): the vehicle's elastic
// energy is that of its deformation relative to the rigid travel, so a vehicle carried rigidly
// to s strains nothing, at any s and any stiffness. The independent value is exact: at
// eta = 0 every wheel is at s p_s, a rigid translation, and the elastic energy is 0.
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "common/core_fixtures.hpp"
#include "common/fixtures.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/algorithm/evaluate.hpp"
#include "flextrack/algorithm/recover.hpp"

using namespace flextrack;

namespace {

// A three-wheel spring vehicle (inclined legs: its constraint modes reproduce the rigid
// translation only to round-off, Kcc p_s ~ 1e-16 k) on a 100 m pinned beam.
ReducedModel model(double k) {
  ModelSpec spec;
  spec.structure = makeBeam(2, 100.0, 50, testBeamSection(), MassKind::Consistent, BeamEnds::PinnedPinned);
  spec.structure_modes = 6;
  Eigen::MatrixX3d wheels(3, 3);
  wheels << 0.0, 0, 0, 1.3, 0, 0, 3.1, 0, 0;
  spec.vehicle = testing::springVehicle(2, wheels, Eigen::Vector3d(1.7, 0.9, 0.0), k, 20.0, 300.0);
  spec.vehicle_modes = 2;
  spec.wheels = {Wheel{0, 0}, Wheel{1, 0}, Wheel{2, 0}};
  spec.rails = {wholeBeamRail(spec.structure, 0, 0)};
  return ReducedModel(spec);
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_vehicle_carried_rigidly_strains_nothing_at_any_s) {
  for (double k : {2e5, 2e11}) {
    const ReducedModel m = model(k);
    Workspace ws(m);
    Recovered out(m);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.size());
    for (double s : {10.0, 40.0, 80.0}) {
      evaluate(m, ws, s, 0.0, 0.0, 0.0, Side::kAhead);
      recover(m, ws, zero, zero, zero, 0.0, out);
      BOOST_TEST_MESSAGE("k = " << k << " N/m, s = " << s << " m: vibration energy " << out.vibration
                                << " J, potential " << out.potential << " J");
      // Exactly zero: nothing is deformed and nothing moves (no gravity in this model).
      BOOST_TEST(out.vibration == 0.0);
      BOOST_TEST(out.potential == 0.0);
    }
  }
}
