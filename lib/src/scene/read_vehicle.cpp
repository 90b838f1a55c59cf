// The scene's "vehicle" section (docs/scene-format.md): body 2 as rigid wheel masses
// ("point_mass", "wheels"), the flexible "frame" vehicle or a "matrix_market" model, its
// wheels on the rails, modes and damping.

#include <algorithm>

#include "scene/scene_context.hpp"

namespace flextrack::detail {

/// vehicle.type "frame": arm_length or arm, payload_inertia, arm_joint (read_frame_payload.cpp).
void readFramePayload(const JsonValue& ve, FrameVehicleSpec& fs);

namespace {

void ndConflict(const JsonValue& ve, const char* si_key, const char* nd_key) {
  if (ve.has(si_key))
    ve.at(si_key).failMessage(std::string("given both vehicle.") + si_key + " and nondimensional." + nd_key +
                              ": give one");
}

/// The wheels of a rigid-wheel vehicle: weight mass [kg], offset at s = 0 [m] and rail of each.
struct RigidWheels {
  std::vector<double> masses, offsets;
  std::vector<int> rails;
};

/// vehicle.type "point_mass": one wheel. rho_l: the structure's rho l (for nondimensional.mu).
void readPointMass(SceneContext& cx, const JsonValue& ve, double rho_l, RigidWheels& w) {
  const NondimensionalInput& nd = cx.nd;
  if (nd.mu) {
    ndConflict(ve, "mass", "mu");
    w.masses = {(*nd.mu > 0 ? *nd.mu : *nd.load_mu) * rho_l};
    cx.scene.wheel_loads_source = "nondimensional.mu times rho l under loads.gravity";
  } else {
    w.masses = {ve.at("mass", "mass > 0 [kg]").positive()};
    cx.scene.wheel_loads_source = "vehicle.mass [kg] under loads.gravity";
  }
  w.offsets = {ve.number("offset", 0.0)};
  w.rails = {ve.has("rail") ? cx.railIndex(ve.at("rail")) : 0};
  if (nd.gamma && *nd.gamma != 0)
    nd.v->at("gamma").failMessage("a point mass has one wheel: gamma must be 0 (or use vehicle.type \"wheels\")");
}

/// vehicle.type "wheels": the offsets (given, or nondimensional.gamma with count), then the
/// masses (nondimensional.mu, axle_loads or masses) and rails of each wheel.
void readWheelSet(SceneContext& cx, const JsonValue& ve, double rho_l, RigidWheels& w) {
  const NondimensionalInput& nd = cx.nd;
  int count = -1;
  if (nd.gamma) {
    ndConflict(ve, "offsets", "gamma");
    count = ve.has("count") ? ve.at("count").integerAtLeast(1) : 2;
    // gamma = 0: all wheels at one point, which is the single moving mass: one wheel.
    if (*nd.gamma == 0) count = 1;
    const double b = *nd.gamma * cx.scene.scales.length;
    for (int k = 0; k < count; ++k) w.offsets.push_back(-k * b);
  } else {
    if (ve.has("count")) ve.at("count").failMessage("\"count\" is for nondimensional.gamma scenes");
    const JsonValue ov = ve.at("offsets", "wheel offsets along the rail at s = 0 [m]");
    for (const JsonValue& o : ov.array(1)) w.offsets.push_back(o.number());
    count = static_cast<int>(w.offsets.size());
  }
  if (nd.mu) {
    ndConflict(ve, "masses", "mu");
    const double total = (*nd.mu > 0 ? *nd.mu : *nd.load_mu) * rho_l;
    w.masses.assign(count, total / count);
    cx.scene.wheel_loads_source = "nondimensional.mu times rho l under loads.gravity";
  } else if (ve.atMostOne({"masses", "axle_loads"}) == "axle_loads") {
    w.masses = readAxleLoadMasses(ve.at("axle_loads"), count, cx.scene.model.gravity.norm());
    cx.scene.wheel_loads_source = "vehicle.axle_loads in \"" + ve.at("axle_loads").json().begin().key() + "\"";
  } else {
    const JsonValue mv = ve.at("masses", "wheel masses > 0 [kg] (or axle_loads)");
    const std::vector<JsonValue> items = mv.array(1);
    if (static_cast<int>(items.size()) != count) mv.fail(std::to_string(count) + " masses (one per offset)");
    for (const JsonValue& m : items) w.masses.push_back(m.positive());
    cx.scene.wheel_loads_source = "vehicle.masses [kg] under loads.gravity";
  }
  if (auto rv = ve.find("rails")) {
    const std::vector<JsonValue> items = rv->array(1);
    if (static_cast<int>(items.size()) != count) rv->fail(std::to_string(count) + " rail indices");
    for (const JsonValue& r : items) w.rails.push_back(cx.railIndex(r));
  } else {
    w.rails.assign(count, 0);
  }
}

/// vehicle.type "point_mass", "wheels" or "train": a rigid wheel set (makeWheelSet); without
/// inertia a moving force, its weights nodal loads on the wheels.
void readRigidVehicle(SceneContext& cx, const JsonValue& ve, const std::string& vtype) {
  ModelSpec& spec = cx.scene.model;
  const NondimensionalInput& nd = cx.nd;
  const int dim = cx.dim;
  if (vtype == "point_mass")
    ve.requireKeys({"type", "mass", "rail", "offset", "inertia", "modes", "damping", "constrain"});
  else if (vtype == "train")
    ve.requireKeys({"type", "name", "file", "N", "d", "model", "offset", "rail", "modes", "damping", "constrain"});
  else
    ve.requireKeys({"type", "masses", "axle_loads", "offsets", "rails", "count", "inertia", "modes", "damping",
                    "constrain"});
  bool inertia = ve.boolean("inertia", true);
  RigidWheels w;
  const double rho_l = cx.sinfo.total_mass;
  if (nd.mu && !(rho_l > 0))
    nd.v->at("mu").failMessage("mu = m / (rho l) needs the structure's rho l, which is 0 (" + cx.sinfo.mass_source +
                               "): give structure.rho_l [kg]");
  if (vtype == "point_mass") readPointMass(cx, ve, rho_l, w);
  else if (vtype == "train") readTrainWheels(cx, ve, w.masses, w.offsets, w.rails, inertia);
  else readWheelSet(cx, ve, rho_l, w);
  if (nd.mu && *nd.mu == 0) {
    if (ve.has("inertia") && ve.boolean("inertia", true))
      ve.at("inertia").failMessage("nondimensional.mu = 0 is a moving force: inertia must be false");
    inertia = false;
  }
  const std::vector<double>& masses = w.masses;
  const int nw = static_cast<int>(masses.size());
  Eigen::VectorXd mv(nw);
  Eigen::MatrixX3d pos(nw, 3);
  for (int k = 0; k < nw; ++k) {
    mv(k) = inertia ? masses[k] : kMovingForceMassFraction * masses[k];
    pos.row(k) = cx.onRail(w.rails[k], w.offsets[k]).transpose();
    spec.wheels.push_back({k, w.rails[k]});
  }
  spec.vehicle = wrap(ve, [&] { return makeWheelSet(dim, mv, pos); });
  if (auto cv = ve.find("constrain")) {  // wheels that roll: the rigid set's free components follow
    const auto cs = readWheelConstraints(*cv, nw, dim, cx.e, spec.gravity, spec.track_up);
    for (int k = 0; k < nw; ++k) spec.wheels[k].constrained = cs[k];
    linkFreeWheels(spec.vehicle, spec.wheels);
  }
  cx.weight_mass = masses;
  if (!inertia) {
    if (spec.gravity.norm() == 0)
      ve.failMessage("a moving force (inertia false or mu = 0) needs loads.gravity: its weights are m g");
    cx.scene.moving_force = true;
    spec.moving_force = true;
    for (int k = 0; k < nw; ++k)
      for (int c = 0; c < dim; ++c)
        if (spec.gravity(c) != 0)
          spec.loads.push_back({NodalLoad::Body::Vehicle, k, static_cast<Component>(c), masses[k] * spec.gravity(c) * (1 - kMovingForceMassFraction), {}});
  }
  for (double m : masses) cx.scene.scales.vehicle_mass += m;
}

/// vehicle.rails of the frame vehicle: [left, right], two different rails (default 0 and 1).
void readFrameRails(const SceneContext& cx, const JsonValue& ve, int& rl, int& rr) {
  rl = 0;
  rr = 1;
  if (auto rv = ve.find("rails")) {
    const std::vector<JsonValue> items = rv->array();
    if (items.size() != 2) rv->fail("[left rail, right rail]");
    rl = cx.railIndex(items[0]);
    rr = cx.railIndex(items[1]);
    if (rl == rr) rv->fail("two different rails");
  } else if (cx.geo.size() < 2) {
    ve.at("rails", "[left rail, right rail] (the scene has fewer than 2 rails)");
  }
}

/// vehicle.type "frame" (makeFrameVehicle): its four corner wheels on two rails; its nodes
/// "payload", "mast_base", "wheel0".."wheel3" by name.
void readFrameVehicleSection(SceneContext& cx, const JsonValue& ve) {
  ModelSpec& spec = cx.scene.model;
  ve.requireKeys({"type", "rails", "front_offset", "wheelbase", "elements_per_member", "chassis", "mast",
                  "mast_height", "arm_length", "arm", "arm_joint", "payload_mass", "payload_inertia", "wheel_mass",
                  "mass", "up", "modes", "damping", "constrain"});
  if (cx.dim != 3) ve.at("type").failMessage("the frame vehicle is spatial: structure dim must be 3");
  if (cx.nd.mu || cx.nd.gamma)
    cx.nd.v->failMessage("mu and gamma are not used with a frame vehicle (give its masses and wheelbase)");
  int rl = 0, rr = 1;
  readFrameRails(cx, ve, rl, rr);
  FrameVehicleSpec fs;
  const double front = ve.number("front_offset", 0.0);
  fs.left_front = cx.onRail(rl, front);
  fs.right_front = cx.onRail(rr, front);
  fs.direction = cx.e;
  if (auto up = ve.find("up")) {
    fs.up = up->vector3();
    if (!(fs.up.norm() > 0)) up->fail("a non-zero vector");
    fs.up.normalize();
  } else {
    if (spec.gravity.norm() == 0) ve.at("up", "the mast direction (no gravity to take it from)");
    fs.up = -spec.gravity.normalized();
  }
  fs.wheelbase = ve.at("wheelbase", "front-to-rear wheel distance > 0 [m]").positive();
  if (ve.has("elements_per_member")) fs.elements_per_member = ve.at("elements_per_member").integerAtLeast(2);
  fs.chassis = readSection(ve.at("chassis", "a section object"), 3, false);
  fs.mast = readSection(ve.at("mast", "a section object"), 3, false);
  fs.mast_height = ve.at("mast_height", "mast height > 0 [m]").positive();
  readFramePayload(ve, fs);
  if (ve.has("payload_mass")) fs.payload_mass = ve.at("payload_mass").nonNegative();
  if (ve.has("wheel_mass")) fs.wheel_mass = ve.at("wheel_mass").nonNegative();
  fs.mass = readMassKind(ve);
  FrameVehicle fv = wrap(ve, [&] { return makeFrameVehicle(fs); });
  spec.vehicle = std::move(fv.model);
  cx.vehicle_node_names = {{"payload", fv.payload_node}, {"mast_base", fv.mast_base_node},
                           {"mast_top", fv.mast_top_node}, {"arm_root", fv.arm_root_node}};
  for (int k = 0; k < 4; ++k) cx.vehicle_node_names["wheel" + std::to_string(k)] = fv.wheel_nodes[k];
  spec.wheels = {{fv.wheel_nodes[0], rl}, {fv.wheel_nodes[1], rr}, {fv.wheel_nodes[2], rl}, {fv.wheel_nodes[3], rr}};
  if (auto cv = ve.find("constrain")) {  // the chassis holds the wheels' free components
    const auto cs = readWheelConstraints(*cv, 4, cx.dim, cx.e, spec.gravity, spec.track_up);
    for (int k = 0; k < 4; ++k) spec.wheels[k].constrained = cs[k];
  }
  cx.scene.scales.vehicle_mass = totalMass(spec.vehicle);
}

/// vehicle.type "matrix_market": K and M from files, the wheels at given nodes.
void readMatrixMarketVehicle(SceneContext& cx, const JsonValue& ve) {
  ModelSpec& spec = cx.scene.model;
  ve.requireKeys({"type", "mass", "stiffness", "mesh", "damping_matrix", "wheels", "modes", "damping"});
  if (cx.nd.mu || cx.nd.gamma) cx.nd.v->failMessage("mu and gamma are not used with a matrix_market vehicle");
  spec.vehicle = readMatrixMarketBody(cx.path, ve, false);
  if (spec.vehicle.dim != cx.dim)
    ve.at("mesh").failMessage("vehicle dim " + std::to_string(spec.vehicle.dim) + " differs from the structure dim " +
                              std::to_string(cx.dim));
  spec.wheels = readVehicleWheels(ve.at("wheels", "a list of {\"node\", \"rail\"}"), spec.vehicle.numNodes(),
                                  static_cast<int>(cx.geo.size()), cx.dim, cx.e, spec.gravity, spec.track_up);
  cx.scene.scales.vehicle_mass = totalMass(spec.vehicle);
}

/// Wheel offsets (rail coordinate at s = 0) from the wheel node positions, each on its rail's
/// running line.
void readWheelOffsets(SceneContext& cx, const JsonValue& ve) {
  const ModelSpec& spec = cx.scene.model;
  for (std::size_t k = 0; k < spec.wheels.size(); ++k) {
    const Wheel& w = spec.wheels[k];
    const RailGeometry& g = cx.geo[w.rail];
    const Eigen::Vector3d d = spec.vehicle.nodes.row(w.node).transpose() - g.origin - g.offset;
    if ((d - d.dot(g.direction) * g.direction).norm() > 1e-9 * g.length)
      ve.failMessage("wheel " + std::to_string(k) + " (vehicle node " + std::to_string(w.node) +
                     ") is not on rail " + std::to_string(w.rail) +
                     (g.offset.isZero(0.0) ? "" : " (its running line: the beam axis moved by rails[" +
                                                      std::to_string(w.rail) + "].offset)"));
    cx.offsets.push_back(d.dot(g.direction));
  }
}

}  // namespace

void readVehicleSection(SceneContext& cx) {
  ModelSpec& spec = cx.scene.model;
  const JsonValue ve = cx.root.at("vehicle", "an object");
  const std::string vtype =
      ve.at("type", "\"point_mass\", \"wheels\", \"train\", \"frame\", \"matrix_market\" or \"rail_vehicle\"")
          .choice({"point_mass", "wheels", "train", "frame", "matrix_market", "rail_vehicle"});
  cx.scene.vehicle_type = vtype;
  if (vtype == "point_mass" || vtype == "wheels" || vtype == "train") readRigidVehicle(cx, ve, vtype);
  else if (vtype == "frame") readFrameVehicleSection(cx, ve);
  else if (vtype == "rail_vehicle") readRailVehicleSection(cx, ve);
  else readMatrixMarketVehicle(cx, ve);
  spec.vehicle.name = "vehicle";
  readWheelOffsets(cx, ve);
  int n_c = 0;  // the constrained contact components; the free ones are internal DOFs
  for (const Wheel& w : spec.wheels)
    for (int c = 0; c < cx.dim; ++c) n_c += w.constrained[c];
  if (vtype == "wheels" || vtype == "train") n_c = spec.vehicle.numDofs();  // a rigid set: no fixed-interface modes (its links are not physical)
  // A rail vehicle's internal DOFs are its rigid bodies' bounce and pitch: all kept by default
  // (the reduction is then exact), the fewest modes the others need (0) otherwise.
  const int internal = std::max(0, spec.vehicle.numDofs() - n_c);
  spec.vehicle_modes = readModes(ve, "modes", vtype == "rail_vehicle" ? internal : 0, internal, "vehicle (internal DOFs)");
  if (auto d = ve.find("damping")) spec.vehicle_damping = readDamping(*d, spec.vehicle, spec.vehicle_modes, false, vtype);
  for (double m : cx.weight_mass) cx.scene.wheel_weights.push_back(m * spec.gravity.norm());
  const auto [off_min, off_max] = std::minmax_element(cx.offsets.begin(), cx.offsets.end());
  cx.scene.scales.wheel_spacing = *off_max - *off_min;
}

int SceneContext::nodeIndex(const JsonValue& v, int body) const {
  const ModelSpec& spec = scene.model;
  const FeModel& m = body == 1 ? spec.structure : spec.vehicle;
  if (body == 2 && v.json().is_string()) {
    std::vector<std::string> names;
    for (const auto& [k, i] : vehicle_node_names) names.push_back(k);
    if (names.empty()) v.fail("a vehicle node index (named nodes exist only for the frame and rail vehicles)");
    return vehicle_node_names.at(v.choice(names));
  }
  return body == 1 ? structureNode(v, m, sinfo) : v.index(m.numNodes(), "a vehicle node");
}

}  // namespace flextrack::detail
