#pragma once
// Consistent unit systems of FE models (docs/scene-format.md, "Units of an imported model"):
// the factors that take a model's lengths, masses and times to metres, kilograms and seconds,
// and the conversion of an FeModel read in one of them. Internal to the library.

#include <string>
#include <vector>

#include "flextrack/fe/fe_model.hpp"
#include "common/json_value.hpp"

namespace flextrack::detail {

/// A consistent unit system: one model length unit is `length` m, one mass unit `mass` kg,
/// one time unit `time` s (the force unit follows: mass length / time^2).
struct UnitSystem {
  std::string name;    ///< "SI", "mm-t-s", ...
  double length = 1;   ///< [m]
  double mass = 1;     ///< [kg]
  double time = 1;     ///< [s]
  std::string forces;  ///< e.g. "N, MPa"
};

/// The systems a scene may name: SI; mm-t-s (N, MPa); mm-kg-ms (kN, GPa); m-t-s (kN, kPa);
/// in-lbf-s (lbf, psi; mass in lbf s^2/in).
const std::vector<UnitSystem>& unitSystems();

/// structure.units: one of unitSystems() by name. @throws InputError listing them.
UnitSystem readUnitSystem(const JsonValue& v);

/// Convert `m`, read in `u`, to SI: node coordinates times u.length; with a = u.length,
/// b = u.mass, c = u.time and r_i = 1 for a rotational DOF, 0 for a translation, K_ij times
/// (b / c^2) a^(r_i + r_j), M_ij times b a^(r_i + r_j), D_ij times (b / c) a^(r_i + r_j) and
/// row i of rigid_load (a load per unit acceleration: a mass) times b a^(r_i).
void toSi(FeModel& m, const UnitSystem& u);

}  // namespace flextrack::detail
