// A rail vehicle on a flexible beam against the full-order constrained model: with every mode
// of both bodies the reduced model's accelerations and contact forces equal those of the
// Lagrange-multiplier model eliminated by Tbar (tests/common/full_model.hpp), in random
// states, for a coach with rigid contact, a coach with contact springs and an articulated
// train, with wheels on the beam and on the rigid approach track.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>
#include <random>

#include "common/full_model.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"

using namespace flextrack;

namespace {

nlohmann::json beamWithCoach() {
  return nlohmann::json::parse(R"({
    "structure": {"type": "beam", "length": 30.0, "elements": 10, "E": 2.1e11, "A": 0.1,
                  "I": 0.05, "mass_per_length": 5000.0, "modes": 8,
                  "damping": {"rayleigh": [0.05, 2e-4]}},
    "vehicle": {"type": "rail_vehicle", "offset": 0.0,
                "car_body": {"mass": 41750, "pitch_inertia": 2.08e6},
                "bogie": {"mass": 3040, "pitch_inertia": 3930},
                "wheelset": {"mass": 1780},
                "primary": {"stiffness": 1.18e6, "damping": 3.92e4},
                "secondary": {"stiffness": 5.3e5, "damping": 9.0e4},
                "bogie_distance": 17.5, "axle_distance": 2.5},
    "motion": {"type": "constant_speed", "speed": 30.0},
    "loads": {"gravity": [0.0, -9.81]},
    "integrator": {"dt": 1e-3},
    "time": {"end": 1.0}
  })");
}

}  // namespace

// Tolerance: both sides solve the same physics with dense LDLT/LU of matrices whose entries
// span the beam's EI / l^3 ~ 1e10 N/m to the inertia 2e6 kg m^2 (cond(M0) ~ 1e4 with the
// structure's consistent mass); 1e-8 of the largest acceleration (force) is ~1e4 x 1e4 eps,
// as reduced_model_test derives for its vehicles.
BOOST_AUTO_TEST_CASE(all_modes_reduced_rail_vehicle_equals_full_model) {
  std::mt19937 rng(26);
  for (int variant = 0; variant < 3; ++variant) {
    nlohmann::json j = beamWithCoach();
    if (variant == 1) j["vehicle"]["contact_stiffness"] = 1.5e9;
    if (variant == 2) {
      j["vehicle"]["count"] = 2;
      j["vehicle"]["coach_length"] = 20.0;
      j["vehicle"]["articulated"] = true;
      j["vehicle"]["coupling"] = {{"stiffness", 2e6}, {"damping", 1e5}};
    }
    const Scene scene = parseScene(j.dump(), "coach.json");
    ModelSpec spec = scene.model;
    spec.structure_modes = spec.structure.numDofs();
    BOOST_TEST(spec.vehicle_modes == spec.vehicle.numDofs() - 2 * static_cast<int>(spec.wheels.size()));
    const ReducedModel model(spec);
    Workspace ws(model);
    // s = 10: the rear bogie on the approach track; 15: every wheel of the coach on the beam.
    for (double s : {10.0, 15.0, 28.0}) {
      const auto c = testing::compareWithFull(spec, model, ws, s, 30.0, -1.5, rng);
      BOOST_TEST_MESSAGE("variant " << variant << ", s = " << s << ": accelerations " << c.acc << ", forces "
                                    << c.force);
      BOOST_TEST(c.acc < 1e-8, "variant " << variant << " s = " << s);
      BOOST_TEST(c.force < 1e-8, "variant " << variant << " s = " << s);
    }
  }
}
