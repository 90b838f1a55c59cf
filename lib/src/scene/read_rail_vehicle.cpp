// vehicle.type "rail_vehicle" (docs/scene-format.md): a coach or a train of coaches of rigid
// bodies on their suspension (makeRailVehicle, flextrack/railway/coach.hpp), its wheelsets on
// one rail; on a spatial structure (makeRailVehicle3d) with rolling bodies and a wheel on each
// of two rails; the contact rigid, a spring, or a linearised Hertz spring (hertz_contact.hpp).

#include <tuple>

#include "flextrack/railway/coach.hpp"
#include "flextrack/railway/hertz_contact.hpp"
#include "scene/scene_context.hpp"

namespace flextrack::detail {

namespace {

/// The keys of one coach (at the vehicle's top level, or an entry of vehicle.coaches).
const std::vector<std::string> kCoachKeys = {"car_body", "bogie", "wheelset", "primary", "secondary",
                                             "bogie_distance", "axle_distance"};

/// v.key.field > 0 (or >= 0 for a damping), into `out`; without `v.key` `out` keeps the value
/// of the coach it inherits from (`inherit`), else the key is required.
void readField(const JsonValue& v, const char* key, const char* field, bool inherit, bool zero_ok, double& out) {
  if (!v.has(key)) {
    if (!inherit) v.at(key, "an object with \"" + std::string(field) + "\"");
    return;
  }
  const JsonValue o = v.at(key);
  if (!o.has(field) && inherit) return;
  const JsonValue f = o.at(field, zero_ok ? "a number >= 0" : "a number > 0");
  out = zero_ok ? f.nonNegative() : f.positive();
}

/// One coach from `v`; `inherit`: the fields `v` leaves out are those of `c` as given.
void readCoach(const JsonValue& v, bool inherit, CoachSpec& c) {
  for (const char* k : {"car_body", "bogie"})
    if (v.has(k)) v.at(k).requireKeys({"mass", "pitch_inertia", "roll_inertia"});
  if (v.has("wheelset")) v.at("wheelset").requireKeys({"mass"});
  if (v.has("primary")) v.at("primary").requireKeys({"stiffness", "damping"});
  if (v.has("secondary")) v.at("secondary").requireKeys({"stiffness", "damping", "half_spacing"});
  // The spatial coach's keys (checked against the structure's dim by readRailVehicleSection).
  for (const auto& [k, out] : {std::pair{"car_body", &c.car_body_roll_inertia}, std::pair{"bogie", &c.bogie_roll_inertia}})
    if (v.has(k) && v.at(k).has("roll_inertia")) *out = v.at(k).at("roll_inertia").positive();
  if (v.has("secondary") && v.at("secondary").has("half_spacing"))
    c.secondary_half_spacing = v.at("secondary").at("half_spacing").positive();
  readField(v, "car_body", "mass", inherit, false, c.car_body_mass);
  readField(v, "car_body", "pitch_inertia", inherit, false, c.car_body_pitch_inertia);
  readField(v, "bogie", "mass", inherit, false, c.bogie_mass);
  readField(v, "bogie", "pitch_inertia", inherit, false, c.bogie_pitch_inertia);
  readField(v, "wheelset", "mass", inherit, false, c.wheelset_mass);
  readField(v, "primary", "stiffness", inherit, false, c.primary_stiffness);
  readField(v, "secondary", "stiffness", inherit, false, c.secondary_stiffness);
  // A missing damping is 0 (an undamped suspension), unless inherited.
  if (v.has("primary") && v.at("primary").has("damping")) c.primary_damping = v.at("primary").at("damping").nonNegative();
  if (v.has("secondary") && v.at("secondary").has("damping"))
    c.secondary_damping = v.at("secondary").at("damping").nonNegative();
  if (v.has("bogie_distance") || !inherit) c.bogie_distance = v.at("bogie_distance", "2a [m] > 0").positive();
  if (v.has("axle_distance") || !inherit) c.axle_distance = v.at("axle_distance", "2b [m] > 0").positive();
  if (c.axle_distance >= c.bogie_distance)
    v.at("axle_distance").failMessage("the axle distance 2b must be less than the bogie distance 2a (" +
                                      fmt(c.bogie_distance) + " m)");
}

/// The coaches: one (the top-level keys), `count` copies of it `coach_length` long, or the
/// list `coaches` whose entries change what they give of it.
TrainSpec readTrain(const JsonValue& ve) {
  TrainSpec t;
  CoachSpec base;
  const std::string form = ve.atMostOne({"coaches", "count"});
  readCoach(ve, false, base);
  if (form == "count") {
    const int n = ve.at("count").integerAtLeast(1);
    base.length = ve.at("coach_length", "the coach length over its ends [m] > 0").positive();
    t.coaches.assign(n, base);
  } else if (form == "coaches") {
    if (ve.has("coach_length")) ve.at("coach_length").failMessage("give each coach its \"length\" in vehicle.coaches");
    std::vector<std::string> keys = kCoachKeys;
    keys.push_back("length");
    for (const JsonValue& c : ve.at("coaches").array(1)) {
      c.requireKeys(keys);
      CoachSpec spec = base;
      readCoach(c, true, spec);
      if (c.has("length")) spec.length = c.at("length").positive();
      t.coaches.push_back(spec);
    }
  } else {
    if (ve.has("coach_length")) ve.at("coach_length").failMessage("\"coach_length\" is for a train (with \"count\")");
    t.coaches = {base};
  }
  t.articulated = ve.boolean("articulated", false);
  if (auto cp = ve.find("coupling")) {
    cp->requireKeys({"stiffness", "damping"});
    t.coupling_stiffness = cp->at("stiffness", "a number >= 0 [N/m]").nonNegative();
    if (cp->has("damping")) t.coupling_damping = cp->at("damping").nonNegative();
    if (t.coaches.size() < 2) cp->failMessage("a coupling joins coaches: give \"count\" or \"coaches\"");
  }
  // A conventional coupling sits at the car-body ends, beyond the outer axles.
  if ((t.coupling_stiffness > 0 || t.coupling_damping > 0) && !t.articulated)
    for (std::size_t k = 0; k < t.coaches.size(); ++k) {
      const CoachSpec& c = t.coaches[k];
      if (c.length >= c.bogie_distance + c.axle_distance) continue;
      const JsonValue where = form == "count" ? ve.at("coach_length")
                                              : ve.at("coaches").array()[k].at("length", "the coach length [m]");
      where.failMessage("the coupling sits at the car-body ends: the length must be at least bogie_distance + "
                        "axle_distance = " + fmt(c.bogie_distance + c.axle_distance) + " m, found " + fmt(c.length));
    }
  ve.atMostOne({"contact_stiffness", "contact"});
  if (auto k = ve.find("contact_stiffness")) t.contact_stiffness = k->positive();
  t.offset = ve.number("offset", 0.0);
  return t;
}

/// A spatial coach's rails: vehicle.rails [left, right] (default [0, 1]), two different ones.
std::pair<int, int> readSideRails(const SceneContext& cx, const JsonValue& ve) {
  if (auto rv = ve.find("rails")) {
    const std::vector<JsonValue> items = rv->array();
    if (items.size() != 2) rv->fail("[left rail, right rail]");
    const int rl = cx.railIndex(items[0]), rr = cx.railIndex(items[1]);
    if (rl == rr) rv->fail("two different rails");
    return {rl, rr};
  }
  if (cx.geo.size() < 2) ve.at("rails", "[left rail, right rail] (the scene has fewer than 2 rails)");
  return {0, 1};
}

/// The spatial keys on a planar structure, or missing roll inertias on a spatial one.
void checkDimKeys(const SceneContext& cx, const JsonValue& ve, const TrainSpec& train) {
  const auto refuse = [&](const JsonValue& v) {
    for (const char* k : {"car_body", "bogie"})
      if (v.has(k) && v.at(k).has("roll_inertia"))
        v.at(k).at("roll_inertia").failMessage("a planar coach does not roll (structure dim 2)");
    if (v.has("secondary") && v.at("secondary").has("half_spacing"))
      v.at("secondary").at("half_spacing").failMessage("a planar coach has no lateral spring positions");
  };
  if (cx.dim == 2) {
    refuse(ve);
    if (ve.has("coaches"))
      for (const JsonValue& c : ve.at("coaches").array()) refuse(c);
    if (ve.has("rails")) ve.at("rails").failMessage("a planar coach runs on one rail: give \"rail\"");
    return;
  }
  if (ve.has("rail")) ve.at("rail").failMessage("a spatial coach runs on two rails: give \"rails\": [left, right]");
  for (const CoachSpec& c : train.coaches)
    for (const char* k : {"car_body", "bogie"})
      if ((k[0] == 'c' ? c.car_body_roll_inertia : c.bogie_roll_inertia) <= 0)
        ve.at(k).at("roll_inertia", "the roll inertia [kg m^2] > 0 of a spatial coach (structure dim 3)");
}

}  // namespace

void readRailVehicleSection(SceneContext& cx, const JsonValue& ve) {
  ModelSpec& spec = cx.scene.model;
  std::vector<std::string> keys = kCoachKeys;
  for (const char* k : {"type", "rail", "rails", "offset", "coaches", "count", "coach_length", "articulated",
                        "coupling", "contact_stiffness", "contact", "modes"})
    keys.push_back(k);
  ve.requireKeys(keys);
  if (cx.dim != 2 && cx.dim != 3) ve.at("type").failMessage("a rail vehicle needs a structure of dim 2 or 3");
  if (cx.nd.mu || cx.nd.gamma) cx.nd.v->failMessage("mu and gamma are not used with a rail vehicle (give its masses)");
  if (spec.gravity.norm() == 0)
    ve.at("type").failMessage("a rail vehicle stands on its wheels under its weight: give loads.gravity");
  TrainSpec train = readTrain(ve);
  checkDimKeys(cx, ve, train);
  int rail = 0, right = 0;
  if (cx.dim == 2) rail = ve.has("rail") ? cx.railIndex(ve.at("rail")) : 0;
  else std::tie(rail, right) = readSideRails(cx, ve);
  // The vertical: -gravity made perpendicular to the rail (the track normal).
  const Eigen::Vector3d e = cx.geo[rail].direction;
  Eigen::Vector3d up = -spec.gravity + spec.gravity.dot(e) * e;
  if (!(up.norm() > 0)) ve.at("type").failMessage("gravity is along the rail: a rail vehicle needs a vertical");
  up.normalize();
  const auto build = [&](const TrainSpec& t) {
    return cx.dim == 2 ? makeRailVehicle(t, cx.dim, cx.onRail(rail, 0.0), e, up)
                       : makeRailVehicle3d(t, cx.onRail(rail, 0.0), cx.onRail(right, 0.0), e, up);
  };
  if (auto c = ve.find("contact")) {  // a linearised Hertz spring at every wheel
    c->requireKeys({"hertz_coefficient"});
    const double G = c->at("hertz_coefficient", "the Hertz coefficient G [m/N^(2/3)] > 0").positive();
    train = wrap(*c, [&] { return withHertzContact(train, G, spec.gravity, build); });
  }
  RailVehicle rv = wrap(ve, [&] { return build(train); });
  const std::vector<double> q0 = wrap(ve, [&] { return staticWheelLoads(rv, spec.gravity); });
  spec.vehicle = std::move(rv.model);
  spec.vehicle_damping.kind = DampingSpec::Kind::Matrix;  // the suspension's dampers
  for (const auto& [name, node] : rv.parts) cx.vehicle_node_names[name] = node;
  for (std::size_t k = 0; k < rv.contact_nodes.size(); ++k)
    spec.wheels.push_back({rv.contact_nodes[k], rv.contact_sides[k] == 0 ? rail : right});
  for (double q : q0) cx.weight_mass.push_back(q / spec.gravity.norm());
  cx.car_bodies = rv.car_bodies;
  cx.scene.scales.vehicle_mass = totalMass(spec.vehicle, nullptr);
}

}  // namespace flextrack::detail
