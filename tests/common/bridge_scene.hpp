#pragma once
/// @file
/// A 30 m railway bridge as a scene: a simply supported span (15 elements,
/// EI = 1.05e10 N m^2, 5 t/m, 8 modes, 2 % modal damping) crossed by a 4-axle locomotive
/// (4 x 20 t, axles at 0, -2.5, -10.5, -13 m behind the first) at 20 m/s from the static state,
/// to "exit", with a midspan probe. Tests edit the keys they vary.

#include <nlohmann/json.hpp>

namespace flextrack::testing {

inline nlohmann::json bridgeScene() {
  return nlohmann::json::parse(R"({
    "structure": {"type": "beam", "length": 30.0, "elements": 15, "E": 2.1e11, "A": 0.1,
                  "I": 0.05, "mass_per_length": 5000.0, "modes": 8, "damping": {"modal_ratio": 0.02}},
    "vehicle": {"type": "wheels", "masses": [20000, 20000, 20000, 20000], "offsets": [0, -2.5, -10.5, -13]},
    "motion": {"type": "constant_speed", "speed": 20.0},
    "loads": {"gravity": [0.0, -9.81]},
    "initial": {"type": "static"},
    "integrator": {"dt": 2e-3},
    "time": {"end": "exit"},
    "output": {"probes": [{"label": "mid", "rail": 0, "fraction": 0.5}]}
  })");
}

}  // namespace flextrack::testing
