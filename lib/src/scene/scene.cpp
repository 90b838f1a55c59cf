// Scene files (scene.hpp, docs/scene-format.md): JSON -> ModelSpec + RunSpec.
//
// Reading order (later sections need earlier ones): structure, rails, loads.gravity,
// nondimensional (omega_1 of the structure), vehicle, motion, time, integrator, initial,
// output, then the rigid approach/exit lengths (they depend on the motion and the time span).

#include "flextrack/scene/scene.hpp"

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "flextrack/io/matrix_market.hpp"
#include "flextrack/reduction/modal.hpp"
#include "scene/scene_checks.hpp"
#include "common/json_value.hpp"
#include "scene/scene_modal.hpp"
#include "scene/scene_readers.hpp"
#include "scene/structure_cache.hpp"

namespace flextrack {

namespace {

using detail::JsonValue;
using json = nlohmann::json;
using namespace detail;

}  // namespace

// ================================================================== parseScene

namespace {

/// Where the parser is: the open objects and arrays, the current key of each object and the
/// index of the last element begun in each array. Shared by the parser's copies of the
/// callback, so that a number the parser refuses (1e999 overflows a double) is reported at
/// its JSON path.
class ParsePosition {
 public:
  void open(bool object) {
    beginElement();
    frames_.push_back({object, "", -1, {}});
  }
  void close() { frames_.pop_back(); }
  /// @return false when the key is already in the current object.
  bool key(const std::string& k) {
    Frame& f = frames_.back();
    f.key = k;
    return f.keys.insert(k).second;
  }
  void beginElement() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }
  /// The path of the current key (`element_pending`: of the array element being read, which
  /// has not been counted yet).
  std::string path(bool element_pending) const {
    std::string p;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      const bool last = i + 1 == frames_.size();
      if (f.object) p += (p.empty() ? "" : ".") + f.key;
      else p += "[" + std::to_string(f.index + (last && element_pending ? 1 : 0)) + "]";
    }
    return p;
  }

 private:
  struct Frame {
    bool object;
    std::string key;
    int index;
    std::set<std::string> keys;
  };
  std::vector<Frame> frames_;
};

/// Parser callback that rejects duplicate keys (nlohmann keeps the last one silently), with
/// the JSON path of the duplicate.
class DuplicateKeyCheck {
 public:
  DuplicateKeyCheck(const std::string& file, ParsePosition& at) : file_(&file), at_(&at) {}
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        at_->open(event == json::parse_event_t::object_start);
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        at_->close();
        break;
      case json::parse_event_t::key:
        if (!at_->key(parsed.get<std::string>()))
          throw InputError(*file_, at_->path(false),
                           "duplicate key \"" + parsed.get<std::string>() + "\" (only one may be given)");
        break;
      case json::parse_event_t::value:
        at_->beginElement();
        break;
    }
    return true;
  }

 private:
  const std::string* file_;
  ParsePosition* at_;
};

}  // namespace

Scene parseScene(const std::string& text, const std::string& path) { return parseScene(text, path, nullptr); }

Scene parseScene(const std::string& text, const std::string& path, StructureCache* cache) {
  json doc;
  ParsePosition at;
  try {
    doc = json::parse(text, DuplicateKeyCheck(path, at));
  } catch (const json::parse_error& e) {
    int line = 0, col = 0;
    // parse_error::byte is the 1-based index of the last character read.
    lineColumn(text, e.byte > 0 ? e.byte - 1 : 0, line, col);
    std::string what = e.what();
    const std::size_t p = what.find("syntax error");
    if (p != std::string::npos) what = what.substr(p);
    throw InputError(path, "line " + std::to_string(line) + ", column " + std::to_string(col),
                     "malformed JSON: " + what);
  } catch (const json::out_of_range& e) {
    // A number literal too large for a double ("number overflow parsing '1e999'"): the parser
    // stops at the value of the current key (or array element), whose path `at` holds.
    const std::string what = e.what();
    const std::size_t a = what.find('\''), b = what.rfind('\'');
    const std::string token = a != std::string::npos && b > a ? what.substr(a + 1, b - a - 1) : "";
    std::string location = at.path(true);
    if (location.empty() && !token.empty()) {  // a bare number as the whole document
      int line = 0, col = 0;
      lineColumn(text, text.find(token), line, col);
      location = "line " + std::to_string(line) + ", column " + std::to_string(col);
    }
    throw InputError(path, location,
                     "found " + (token.empty() ? std::string("a number") : token) +
                         ", expected a finite number (it overflows a double)");
  }
  Scene scene;
  scene.path = path;
  const std::string& file = scene.path;
  const JsonValue root(doc, "", file);
  if (!doc.is_object()) root.fail("a JSON object at the top level");
  root.requireKeys({"description", "structure", "vehicle", "rails", "motion", "nondimensional",
                    "loads", "initial", "integrator", "time", "output", "contact", "track"});
  if (auto d = root.find("description")) d->string();

  ModelSpec& spec = scene.model;
  RunSpec& run = scene.run;
  SceneScales& sc = scene.scales;

  // ---- structure
  const JsonValue st = root.at("structure", "an object");
  StructureInfo sinfo;
  if (isModalStructure(st)) {
    readModalStructure(path, st, spec, sinfo);  // scene_modal.cpp: modes given, no K and M
  } else {
    spec.structure = StructureCacheAccess::readStructure(cache, path, st, sinfo);
    readStructureModes(st, spec);
    spec.structure_solved = sinfo.solved;  // the build's modes, when the check solved enough of them
  }
  scene.structure_type = sinfo.type;
  const int dim = spec.structure.dim;
  if (auto d = st.find("damping")) spec.structure_damping = readDamping(*d, spec.structure, spec.structure_modes, true, sinfo.type);

  // ---- rails
  std::vector<RailGeometry> geo;
  spec.rails = readRails(root.find("rails"), root, spec.structure, sinfo, geo);
  sc.length = geo[0].length;
  sc.structure_mass = sinfo.total_mass;
  sc.structure_mass_source = sinfo.mass_source;
  const Eigen::Vector3d e = geo[0].direction;

  // ---- loads (gravity first: the vehicle's weights and mast direction need it)
  std::optional<JsonValue> loads_v = root.find("loads");
  if (loads_v) loads_v->requireKeys({"gravity", "gravity_on_structure", "nodal"});
  if (loads_v && loads_v->has("gravity")) {
    const JsonValue g = loads_v->at("gravity");
    // [gx, gy] on a structure whose dim was left out: say that it defaulted to 3.
    if (dim == 3 && !st.has("dim") && g.json().is_array() && g.json().size() == 2)
      g.fail("[gx, gy, gz]: structure.dim is not given, and a \"" + sinfo.type +
             "\" structure defaults to dim 3; for a planar model give \"dim\": 2 in the structure object "
             "(structure.dim)");
    spec.gravity = g.vector3(dim == 2);
    if (dim == 2 && spec.gravity.z() != 0) g.fail("gz = 0 for a planar (dim 2) model");
  }
  if (loads_v) spec.structure_gravity = loads_v->boolean("gravity_on_structure", true);
  readRailOffsets(root, spec.structure, spec.gravity, spec.rails, geo);  // the track frame needs gravity

  // ---- nondimensional parameters
  std::optional<JsonValue> nd = root.find("nondimensional");
  std::optional<double> nd_alpha, nd_mu, nd_gamma, nd_load_mu;
  if (nd) {
    nd->requireKeys({"alpha", "mu", "gamma", "load_mu"});
    if (nd->has("alpha")) nd_alpha = nd->at("alpha").positive();
    if (nd->has("mu")) nd_mu = nd->at("mu").nonNegative();
    if (nd->has("gamma")) nd_gamma = nd->at("gamma").nonNegative();
    if (nd->has("load_mu")) {
      nd_load_mu = nd->at("load_mu").positive();
      if (!nd_mu || *nd_mu != 0)
        nd->at("load_mu").failMessage("load_mu (the weight of a moving force) is only used with mu = 0");
    }
    if (nd_mu && *nd_mu == 0 && !nd_load_mu)
      nd->at("load_mu", "the weight ratio m g / (rho l g) of the moving force: mu = 0 drops the "
                        "vehicle inertia but keeps its weight");
    sc.nondimensional = true;
    if (nd_alpha) sc.omega1 = spec.structure_given ? givenFirstOmega(*spec.structure_given, *nd)
                                                   : StructureCacheAccess::firstFlexibleOmega(
                                                         cache, path, st, root.find("rails"), spec.structure, *nd);
  }

  // ---- vehicle
  const JsonValue ve = root.at("vehicle", "an object");
  const std::string vtype =
      ve.at("type", "\"point_mass\", \"wheels\", \"frame\" or \"matrix_market\"")
          .choice({"point_mass", "wheels", "frame", "matrix_market"});
  scene.vehicle_type = vtype;
  std::vector<double> weight_mass;  // per wheel, rigid-wheel vehicles only
  std::map<std::string, int> vehicle_node_names;  // frame vehicle: "payload", "mast_base", ...
  auto railIndex = [&](const JsonValue& v) { return v.index(static_cast<int>(geo.size()), "a rail"); };
  auto onRail = [&](int rail, double offset) -> Eigen::Vector3d {
    return geo[rail].origin + geo[rail].offset + offset * geo[rail].direction;  // on the running line
  };
  auto ndConflict = [&](const char* si_key, const char* nd_key) {
    if (ve.has(si_key))
      ve.at(si_key).failMessage(std::string("given both vehicle.") + si_key + " and nondimensional." +
                                nd_key + ": give one");
  };
  if (vtype == "point_mass" || vtype == "wheels") {
    if (vtype == "point_mass")
      ve.requireKeys({"type", "mass", "rail", "offset", "inertia", "modes", "damping", "constrain"});
    else
      ve.requireKeys({"type", "masses", "axle_loads", "offsets", "rails", "count", "inertia", "modes", "damping",
                      "constrain"});
    bool inertia = ve.boolean("inertia", true);
    std::vector<double> masses, offsets;
    std::vector<int> wheel_rails;
    const double rho_l = sinfo.total_mass;
    if (nd_mu && !(rho_l > 0))
      nd->at("mu").failMessage("mu = m / (rho l) needs the structure's rho l, which is 0 (" + sinfo.mass_source +
                               "): give structure.rho_l [kg]");
    if (vtype == "point_mass") {
      if (nd_mu) {
        ndConflict("mass", "mu");
        masses = {(*nd_mu > 0 ? *nd_mu : *nd_load_mu) * rho_l};
        scene.wheel_loads_source = "nondimensional.mu times rho l under loads.gravity";
      } else {
        masses = {ve.at("mass", "mass > 0 [kg]").positive()};
        scene.wheel_loads_source = "vehicle.mass [kg] under loads.gravity";
      }
      offsets = {ve.number("offset", 0.0)};
      wheel_rails = {ve.has("rail") ? railIndex(ve.at("rail")) : 0};
      if (nd_gamma && *nd_gamma != 0)
        nd->at("gamma").failMessage("a point mass has one wheel: gamma must be 0 (or use vehicle.type \"wheels\")");
    } else {
      int count = -1;
      if (nd_gamma) {
        ndConflict("offsets", "gamma");
        count = ve.has("count") ? ve.at("count").integerAtLeast(1) : 2;
        // gamma = 0: all wheels at one point, which is the single moving mass: one wheel.
        if (*nd_gamma == 0) count = 1;
        const double b = *nd_gamma * sc.length;
        for (int k = 0; k < count; ++k) offsets.push_back(-k * b);
      } else {
        if (ve.has("count")) ve.at("count").failMessage("\"count\" is for nondimensional.gamma scenes");
        const JsonValue ov = ve.at("offsets", "wheel offsets along the rail at s = 0 [m]");
        for (const JsonValue& o : ov.array(1)) offsets.push_back(o.number());
        count = static_cast<int>(offsets.size());
      }
      if (nd_mu) {
        ndConflict("masses", "mu");
        const double total = (*nd_mu > 0 ? *nd_mu : *nd_load_mu) * rho_l;
        masses.assign(count, total / count);
        scene.wheel_loads_source = "nondimensional.mu times rho l under loads.gravity";
      } else if (ve.atMostOne({"masses", "axle_loads"}) == "axle_loads") {
        masses = readAxleLoadMasses(ve.at("axle_loads"), count, spec.gravity.norm());
        scene.wheel_loads_source = "vehicle.axle_loads in \"" + ve.at("axle_loads").json().begin().key() + "\"";
      } else {
        const JsonValue mv = ve.at("masses", "wheel masses > 0 [kg] (or axle_loads)");
        const std::vector<JsonValue> items = mv.array(1);
        if (static_cast<int>(items.size()) != count)
          mv.fail(std::to_string(count) + " masses (one per offset)");
        for (const JsonValue& m : items) masses.push_back(m.positive());
        scene.wheel_loads_source = "vehicle.masses [kg] under loads.gravity";
      }
      if (auto rv = ve.find("rails")) {
        const std::vector<JsonValue> items = rv->array(1);
        if (static_cast<int>(items.size()) != count) rv->fail(std::to_string(count) + " rail indices");
        for (const JsonValue& r : items) wheel_rails.push_back(railIndex(r));
      } else {
        wheel_rails.assign(count, 0);
      }
    }
    if (nd_mu && *nd_mu == 0) {
      if (ve.has("inertia") && ve.boolean("inertia", true))
        ve.at("inertia").failMessage("nondimensional.mu = 0 is a moving force: inertia must be false");
      inertia = false;
    }
    const int nw = static_cast<int>(masses.size());
    Eigen::VectorXd mv(nw);
    Eigen::MatrixX3d pos(nw, 3);
    for (int k = 0; k < nw; ++k) {
      mv(k) = inertia ? masses[k] : kMovingForceMassFraction * masses[k];
      pos.row(k) = onRail(wheel_rails[k], offsets[k]).transpose();
      spec.wheels.push_back({k, wheel_rails[k]});
    }
    spec.vehicle = wrap(ve, [&] { return makeWheelSet(dim, mv, pos); });
    if (auto cv = ve.find("constrain")) {  // wheels that roll: the rigid set's free components follow
      const auto cs = readWheelConstraints(*cv, nw, dim, e, spec.gravity);
      for (int k = 0; k < nw; ++k) spec.wheels[k].constrained = cs[k];
      linkFreeWheels(spec.vehicle, spec.wheels);
    }
    weight_mass = masses;
    if (!inertia) {
      if (spec.gravity.norm() == 0)
        ve.failMessage("a moving force (inertia false or mu = 0) needs loads.gravity: its weights are m g");
      scene.moving_force = true;
      for (int k = 0; k < nw; ++k)
        for (int c = 0; c < dim; ++c)
          if (spec.gravity(c) != 0)
            spec.loads.push_back({2, k, c, masses[k] * spec.gravity(c) * (1 - kMovingForceMassFraction), {}});
    }
    for (double m : masses) sc.vehicle_mass += m;
  } else if (vtype == "frame") {
    ve.requireKeys({"type", "rails", "front_offset", "wheelbase", "elements_per_member", "chassis",
                    "mast", "mast_height", "arm_length", "payload_mass", "payload_inertia",
                    "wheel_mass", "mass", "up", "modes", "damping", "constrain"});
    if (dim != 3) ve.at("type").failMessage("the frame vehicle is spatial: structure dim must be 3");
    if (nd_mu || nd_gamma)
      nd->failMessage("mu and gamma are not used with a frame vehicle (give its masses and wheelbase)");
    int rl = 0, rr = 1;
    if (auto rv = ve.find("rails")) {
      const std::vector<JsonValue> items = rv->array();
      if (items.size() != 2) rv->fail("[left rail, right rail]");
      rl = railIndex(items[0]);
      rr = railIndex(items[1]);
      if (rl == rr) rv->fail("two different rails");
    } else if (geo.size() < 2) {
      ve.at("rails", "[left rail, right rail] (the scene has fewer than 2 rails)");
    }
    FrameVehicleSpec fs;
    const double front = ve.number("front_offset", 0.0);
    fs.left_front = onRail(rl, front);
    fs.right_front = onRail(rr, front);
    fs.direction = e;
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
    if (ve.has("arm_length")) fs.arm_length = ve.at("arm_length").nonNegative();
    if (ve.has("payload_mass")) fs.payload_mass = ve.at("payload_mass").nonNegative();
    if (ve.has("payload_inertia")) fs.payload_inertia = ve.at("payload_inertia").nonNegative();
    if (ve.has("wheel_mass")) fs.wheel_mass = ve.at("wheel_mass").nonNegative();
    fs.mass = readMassKind(ve);
    FrameVehicle fv = wrap(ve, [&] { return makeFrameVehicle(fs); });
    spec.vehicle = std::move(fv.model);
    vehicle_node_names = {{"payload", fv.payload_node}, {"mast_base", fv.mast_base_node}};
    for (int k = 0; k < 4; ++k) vehicle_node_names["wheel" + std::to_string(k)] = fv.wheel_nodes[k];
    spec.wheels = {{fv.wheel_nodes[0], rl}, {fv.wheel_nodes[1], rr}, {fv.wheel_nodes[2], rl},
                   {fv.wheel_nodes[3], rr}};
    if (auto cv = ve.find("constrain")) {  // the chassis holds the wheels' free components
      const auto cs = readWheelConstraints(*cv, 4, dim, e, spec.gravity);
      for (int k = 0; k < 4; ++k) spec.wheels[k].constrained = cs[k];
    }
    sc.vehicle_mass = totalMass(spec.vehicle);
  } else {
    ve.requireKeys({"type", "mass", "stiffness", "mesh", "damping_matrix", "wheels", "modes", "damping"});
    if (nd_mu || nd_gamma)
      nd->failMessage("mu and gamma are not used with a matrix_market vehicle");
    spec.vehicle = readMatrixMarketBody(path, ve, false);
    if (spec.vehicle.dim != dim)
      ve.at("mesh").failMessage("vehicle dim " + std::to_string(spec.vehicle.dim) +
                                " differs from the structure dim " + std::to_string(dim));
    spec.wheels = readVehicleWheels(ve.at("wheels", "a list of {\"node\", \"rail\"}"), spec.vehicle.numNodes(),
                                    static_cast<int>(geo.size()), dim, e, spec.gravity);
    sc.vehicle_mass = totalMass(spec.vehicle);
  }
  spec.vehicle.name = "vehicle";
  // Wheel offsets (rail coordinate at s = 0) from the wheel node positions.
  std::vector<double> offsets;
  for (std::size_t k = 0; k < spec.wheels.size(); ++k) {
    const Wheel& w = spec.wheels[k];
    const RailGeometry& g = geo[w.rail];
    const Eigen::Vector3d d = spec.vehicle.nodes.row(w.node).transpose() - g.origin - g.offset;
    if ((d - d.dot(g.direction) * g.direction).norm() > 1e-9 * g.length)
      ve.failMessage("wheel " + std::to_string(k) + " (vehicle node " + std::to_string(w.node) +
                     ") is not on rail " + std::to_string(w.rail) +
                     (g.offset.isZero(0.0) ? "" : " (its running line: the beam axis moved by rails[" +
                                                      std::to_string(w.rail) + "].offset)"));
    offsets.push_back(d.dot(g.direction));
  }
  int n_c = 0;  // the constrained contact components; the free ones are internal DOFs
  for (const Wheel& w : spec.wheels)
    for (int c = 0; c < dim; ++c) n_c += w.constrained[c];
  if (vtype == "wheels") n_c = spec.vehicle.numDofs();  // a rigid set: no fixed-interface modes (its links are not physical)
  spec.vehicle_modes =
      readModes(ve, "modes", 0, std::max(0, spec.vehicle.numDofs() - n_c), "vehicle (internal DOFs)");
  if (auto d = ve.find("damping")) spec.vehicle_damping = readDamping(*d, spec.vehicle, spec.vehicle_modes, false, vtype);
  if (!weight_mass.empty()) {
    for (double m : weight_mass) scene.wheel_weights.push_back(m * spec.gravity.norm());
  }
  const auto [off_min, off_max] = std::minmax_element(offsets.begin(), offsets.end());
  sc.wheel_spacing = *off_max - *off_min;

  // A node of body 1 or 2: an index, or (frame vehicle) a name such as "payload".
  auto nodeIndex = [&](const JsonValue& v, int body) {
    const FeModel& m = body == 1 ? spec.structure : spec.vehicle;
    if (body == 2 && v.json().is_string()) {
      std::vector<std::string> names;
      for (const auto& [k, i] : vehicle_node_names) names.push_back(k);
      if (names.empty()) v.fail("a vehicle node index (named nodes exist only for the frame vehicle)");
      return vehicle_node_names.at(v.choice(names));
    }
    return body == 1 ? structureNode(v, m, sinfo) : v.index(m.numNodes(), "a vehicle node");
  };

  // ---- nodal loads
  if (loads_v && loads_v->has("nodal")) {
    for (const JsonValue& l : loads_v->at("nodal").array()) {
      l.requireKeys({"body", "node", "component", "value", "time"});
      NodalLoad nl;
      nl.body = l.at("body", "\"structure\" or \"vehicle\"").choice({"structure", "vehicle"}) == "structure" ? 1 : 2;
      const FeModel& body = nl.body == 1 ? spec.structure : spec.vehicle;
      nl.node = nodeIndex(l.at("node"), nl.body);
      nl.component = readComponent(l.at("component", "a component name"), dim);
      if (body.dof(nl.node, nl.component) < 0)
        l.at("component").failMessage(
            "node " + (nl.body == 1 ? structureNodeName(nl.node, sinfo) : std::to_string(nl.node)) + " has no free " +
            kComponentNames[nl.component] + " DOF (fixed by a support?)");
      nl.value = l.at("value", "force [N] or moment [N m]").number();
      if (auto t = l.find("time")) nl.shape = readTimeFunction(*t);
      spec.loads.push_back(std::move(nl));
    }
  }

  // ---- motion
  std::optional<JsonValue> mo = root.find("motion");
  double speed_for_tau = 0;
  // The field that sets the direction of travel, for messages about a backward motion.
  std::optional<JsonValue> travel_v;
  std::string travel_field = "motion";
  std::string speed_field = "nondimensional.alpha";  // the field(s) that set the speed
  if (nd_alpha) sc.speed = *nd_alpha * sc.omega1 * sc.length / kPi;  // Eq. (82)
  if (!mo) {
    if (!nd_alpha) root.at("motion", "an object (or nondimensional.alpha for a constant speed)");
    run.motion = makeConstantSpeed(0.0, sc.speed);
    speed_for_tau = sc.speed;
  } else {
    const std::string mt = mo->at("type", "a motion type")
                               .choice({"constant_speed", "constant_acceleration", "trapezoidal", "table"});
    if (nd_alpha && mt != "constant_speed")
      mo->at("type").failMessage("nondimensional.alpha sets a constant speed: motion.type must be \"constant_speed\"");
    if (mt == "constant_speed") {
      mo->requireKeys({"type", "speed", "s0"});
      double v;
      if (nd_alpha) {
        if (mo->has("speed"))
          mo->at("speed").failMessage("given both motion.speed and nondimensional.alpha: give one");
        v = sc.speed;
      } else {
        v = mo->at("speed", "speed [m/s]").number();
      }
      sc.speed = v;
      speed_for_tau = std::abs(v);
      if (!nd_alpha) speed_field = "motion.speed";
      if (mo->has("speed")) {
        travel_v = mo->at("speed");
        travel_field = "motion.speed = " + fmt(v) + " m/s";
      }
      run.motion = makeConstantSpeed(mo->number("s0", 0.0), v);
    } else if (mt == "constant_acceleration") {
      mo->requireKeys({"type", "s0", "v0", "accel"});
      const double v0 = mo->number("v0", 0.0);
      const double a = mo->at("accel", "acceleration [m/s^2]").number();
      run.motion = makeConstantAcceleration(mo->number("s0", 0.0), v0, a);
      speed_for_tau = std::abs(v0);
      speed_field = "motion.v0 and motion.accel";
      sc.speed = v0;  // the speed of tau, as for a constant speed (signed)
      travel_v = mo->has("v0") ? mo->at("v0") : mo->at("accel");
      travel_field = "motion.v0 = " + fmt(v0) + " m/s with motion.accel = " + fmt(a) + " m/s^2";
    } else if (mt == "trapezoidal") {
      mo->requireKeys({"type", "distance", "v_max", "accel", "decel", "t_start", "s0"});
      const double dist = mo->positive("distance"), vmax = mo->positive("v_max");
      const double acc = mo->positive("accel"), dec = mo->positive("decel");
      run.motion = wrap(*mo, [&] {
        return makeTrapezoidal(mo->number("s0", 0.0), dist, vmax, acc, dec, mo->number("t_start", 0.0));
      });
      sc.speed = vmax;
      speed_for_tau = vmax;
      speed_field = "motion.v_max";
    } else {
      mo->requireKeys({"type", "t", "s", "monotone"});
      const Eigen::VectorXd t = mo->at("t", "times [s]").numbers(3);
      const Eigen::VectorXd s = mo->at("s", "positions [m]").numbers(3);
      if (t.size() != s.size()) mo->at("s").fail(std::to_string(t.size()) + " values (as many as t)");
      for (int i = 1; i < t.size(); ++i)
        if (!(t(i) > t(i - 1))) mo->at("t").array()[i].fail("a time greater than the previous one");
      run.motion = wrap(*mo, [&] { return makeTabulated(t, s, mo->boolean("monotone", false)); });
      sc.speed = (s(s.size() - 1) - s(0)) / (t(t.size() - 1) - t(0));  // the mean speed (signed)
      speed_for_tau = std::abs(sc.speed);
      travel_v = mo->at("s");
      speed_field = "motion.s against motion.t";
      travel_field = "motion.s (from " + fmt(s(0)) + " to " + fmt(s(s.size() - 1)) + " m)";
    }
  }
  run.tau_length = sc.length;
  run.tau_speed = speed_for_tau;

  // ---- time span
  const JsonValue tv = root.at("time", "{\"start\", \"end\"}");
  tv.requireKeys({"start", "end", "after"});
  run.t_start = tv.number("start", 0.0);
  const JsonValue end_v = tv.at("end", "an end time [s] or \"exit\"");
  if (end_v.json().is_string()) {
    end_v.choice({"exit"});
    scene.end_at_exit = true;
    // The last wheel has left: past the end of its rail (backwards: past its start).
    const double t_exit = exitTime(*run.motion, run.t_start, spec.wheels, offsets, geo, end_v, travel_v);
    const double after = tv.has("after") ? tv.at("after").nonNegative() : 0.0;
    run.t_end = t_exit + after;
    if (!(run.t_end > run.t_start))
      end_v.failMessage("every wheel has already left the structure at time.start = " + fmt(run.t_start) +
                        " s (add time.after or start earlier)");
  } else {
    if (tv.has("after")) tv.at("after").failMessage("\"after\" is only used with \"end\": \"exit\"");
    run.t_end = end_v.number();
    if (!(run.t_end > run.t_start))
      end_v.fail("an end time > time.start = " + fmt(run.t_start) + " s");
  }
  const double span = run.t_end - run.t_start;

  // ---- integrator (scene_integrator.cpp)
  readIntegrator(root.at("integrator", "an object with at least \"dt\" or \"steps\""), span, run);

  // ---- contact behaviour
  if (auto cv = root.find("contact")) {
    cv->requireKeys({"on_lift_off"});
    if (cv->has("on_lift_off"))
      run.on_lift_off = cv->at("on_lift_off").choice({"warn", "stop"}) == "stop" ? LiftOffPolicy::Stop : LiftOffPolicy::Warn;
  }

  // ---- initial state
  if (auto in = root.find("initial")) {
    const std::string k = in->at("type", "\"rest\", \"static\" or \"mode\"").choice({"rest", "static", "mode"});
    if (k == "mode") {
      in->requireKeys({"type", "mode", "amplitude"});
      run.initial.kind = InitialState::Kind::Mode;
      run.initial.mode = in->has("mode") ? in->at("mode").integerAtLeast(1) : 1;
      if (run.initial.mode > spec.structure_modes)
        in->at("mode").fail("a flexible mode number <= structure.modes = " + std::to_string(spec.structure_modes));
      run.initial.amplitude = in->at("amplitude", "largest structure displacement [m]").number();
    } else {
      in->requireKeys({"type"});
      run.initial.kind = k == "rest" ? InitialState::Kind::Rest : InitialState::Kind::Static;
    }
  }

  // ---- output
  if (auto ou = root.find("output")) {
    ou->requireKeys({"dt", "samples", "probes", "wheel_forces", "energy", "momentum"});
    const std::string ok = ou->atMostOne({"dt", "samples"});
    if (ok == "dt") run.output_dt = ou->at("dt").positive();
    else if (ok == "samples") run.output_dt = span / ou->at("samples").integerAtLeast(1);
    run.wheel_forces = ou->boolean("wheel_forces", true);
    run.energy = ou->boolean("energy", true);
    run.momentum = ou->boolean("momentum", false);
    std::set<std::string> labels;
    // Default component of rail-point probes: the axis of gravity (vertical), else Uy.
    int vertical = Uy;
    if (spec.gravity.norm() > 0) spec.gravity.cwiseAbs().maxCoeff(&vertical);
    if (auto pv = ou->find("probes")) {
      for (const JsonValue& p : pv->array()) {
        Probe pr;
        const JsonValue lab = p.at("label", "a column name");
        pr.label = lab.string();
        if (pr.label.empty() || pr.label.find_first_of(",\"\n\r") != std::string::npos)
          lab.fail("a non-empty label without commas, quotes or line breaks");
        if (!labels.insert(pr.label).second) lab.fail("a label not used by another probe");
        if (p.has("body")) {
          p.requireKeys({"label", "body", "node", "component", "quantity"});
          const bool s1 = p.at("body").choice({"structure", "vehicle"}) == "structure";
          const FeModel& body = s1 ? spec.structure : spec.vehicle;
          pr.kind = s1 ? Probe::Kind::StructureDof : Probe::Kind::VehicleDof;
          pr.node = nodeIndex(p.at("node"), s1 ? 1 : 2);
          pr.component = readComponent(p.at("component", "a component name"), dim);
          if (body.dof(pr.node, pr.component) < 0)
            p.at("component").failMessage(
                "node " + (s1 ? structureNodeName(pr.node, sinfo) : std::to_string(pr.node)) + " has no free " +
                kComponentNames[pr.component] + " DOF (fixed by a support?)");
        } else {
          p.requireKeys({"label", "rail", "position", "fraction", "component", "quantity"});
          pr.kind = Probe::Kind::RailPoint;
          pr.rail = railIndex(p.at("rail", "a rail index (or give body, node, component)"));
          const double L = geo[pr.rail].length;
          if (p.exactlyOne({"position", "fraction"}) == "position")
            pr.position = p.at("position").inRange(0, L, false, false);
          else
            pr.position = p.at("fraction").inRange(0, 1, false, false) * L;
          pr.component = p.has("component") ? readComponent(p.at("component"), dim) : vertical;
          if (pr.component >= 3) p.at("component").fail("a translation (Ux, Uy, Uz) for a rail point");
        }
        if (p.has("quantity")) {
          const std::string q = p.at("quantity").choice({"displacement", "velocity", "acceleration"});
          pr.quantity = q == "velocity"       ? Probe::Quantity::Velocity
                        : q == "acceleration" ? Probe::Quantity::Acceleration
                                              : Probe::Quantity::Displacement;
        }
        run.probes.push_back(pr);
      }
    }
  }

  // ---- rigid approach and exit track: as given, else long enough for the whole motion.
  double s_lo = 0, s_hi = 0;
  motionRange(*run.motion, run.t_start, run.t_end, s_lo, s_hi);
  for (std::size_t r = 0; r < geo.size(); ++r) {
    double need_before = 0, need_after = 0;
    for (std::size_t k = 0; k < spec.wheels.size(); ++k) {
      if (spec.wheels[k].rail != static_cast<int>(r)) continue;
      need_before = std::max(need_before, -(s_lo + offsets[k]));
      need_after = std::max(need_after, s_hi + offsets[k] - geo[r].length);
    }
    const double margin = 0.01 * geo[r].length;  // sampling of s(t) and the last step's overshoot
    spec.rails[r].approach_length = geo[r].approach ? *geo[r].approach : std::max(0.0, need_before) + margin;
    spec.rails[r].exit_length = geo[r].exit ? *geo[r].exit : std::max(0.0, need_after) + margin;
    const std::string rp = "rails[" + std::to_string(r) + "]";
    if (need_before > spec.rails[r].approach_length)
      throw InputError(file, rp + ".approach",
                       "found " + fmt(spec.rails[r].approach_length) + ", expected at least " +
                           fmt(need_before) + " m (a wheel starts that far before the rail)");
    if (need_after > spec.rails[r].exit_length)
      throw InputError(file, rp + ".exit",
                       "found " + fmt(spec.rails[r].exit_length) + ", expected at least " +
                           fmt(need_after) + " m (a wheel runs that far past the rail)");
  }

  // ---- track irregularity: the rail coordinates each rail's wheels visit during the run.
  if (auto tr = root.find("track")) {
    std::vector<double> lo(geo.size(), 0.0), hi(geo.size(), 0.0);
    std::vector<bool> used(geo.size(), false);
    for (std::size_t k = 0; k < spec.wheels.size(); ++k) {
      const int r = spec.wheels[k].rail;
      const double a = s_lo + offsets[k], b = s_hi + offsets[k];
      lo[r] = used[r] ? std::min(lo[r], a) : a;
      hi[r] = used[r] ? std::max(hi[r], b) : b;
      used[r] = true;
    }
    spec.irregularity = readTrackIrregularity(path, *tr, dim, lo, hi);
  }

  // ---- scales
  if (sc.length > 0 && sc.structure_mass > 0) sc.mu = sc.vehicle_mass / sc.structure_mass;
  sc.gamma = sc.wheel_spacing / sc.length;
  if (sc.omega1 > 0) sc.alpha = kPi * sc.speed / (sc.omega1 * sc.length);
  if (nd_alpha) sc.alpha = *nd_alpha;
  if (nd_mu) sc.mu = *nd_mu;
  if (nd_gamma) sc.gamma = *nd_gamma;

  // ---- plausibility notes (the run is still made)
  SceneCheckInput check{offsets, {}, travel_field, speed_field};
  for (const RailGeometry& g : geo) check.rail_lengths.push_back(g.length);
  addSceneNotes(scene, check);
  return scene;
}

Scene loadScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the scene file");
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "cannot read the scene file");
  return parseScene(os.str(), path);
}

}  // namespace flextrack
