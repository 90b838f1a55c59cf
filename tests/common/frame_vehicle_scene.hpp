#pragma once
/// @file
/// Scene fragments of the spatial frame-vehicle tests (zero_g_normal_test,
/// momentum_warning_test): a beam section's JSON and a small frame transporter with its mast
/// along +z, on rails 0 and 1 (docs/scene-format.md, "frame" vehicles).

#include <nlohmann/json.hpp>

namespace flextrack::testing {

/// A section with equal bending stiffness about both axes, J = 2 I, G = E / 2.6.
inline nlohmann::json section(double E, double A, double I, double rho) {
  return {{"E", E}, {"A", A}, {"Iz", I}, {"Iy", I}, {"J", 2 * I}, {"G", E / 2.6}, {"rho", rho}};
}

/// A frame transporter (3 m wheelbase, 2 m mast, 500 kg payload, up = +z, 4 vehicle modes) of
/// chassis modulus E_chassis, and its trapezoidal 5 m move from s = 4 m, starting at rest.
inline void addFrameTransporter(nlohmann::json& j, double E_chassis = 2.1e11) {
  j["vehicle"] = {{"type", "frame"},
                  {"rails", {0, 1}},
                  {"wheelbase", 3.0},
                  {"chassis", section(E_chassis, 3e-3, 5e-6, 7850)},
                  {"mast", section(2.1e11, 2e-3, 2e-6, 7850)},
                  {"mast_height", 2.0},
                  {"payload_mass", 500.0},
                  {"up", {0, 0, 1}},
                  {"modes", 4}};
  j["motion"] = {{"type", "trapezoidal"}, {"s0", 4.0}, {"distance", 5.0}, {"v_max", 0.5},
                 {"accel", 0.25}, {"decel", 0.25}};
  j["initial"] = {{"type", "rest"}};
}

}  // namespace flextrack::testing
