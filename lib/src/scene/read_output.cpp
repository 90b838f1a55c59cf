// The scene's "output" section (docs/scene-format.md): the sampling of history.csv, its
// optional columns and the probes.

#include <array>
#include <set>

#include "scene/scene_context.hpp"

namespace flextrack::detail {

namespace {

/// A support reaction: node, component (a DOF a support fixes).
void readReactionProbe(const SceneContext& cx, const JsonValue& p, Probe& pr) {
  const FeModel& fe = cx.scene.model.structure;
  p.requireKeys({"label", "node", "component", "quantity"});
  pr.kind = Probe::Kind::StructureDof;
  pr.node = cx.nodeIndex(p.at("node", "a supported structure node"), 1);
  pr.component = readComponent(p.at("component", "the fixed component (Ux .. Rz)"), cx.dim);
  for (const std::array<int, 2>& d : fe.support_dofs)
    if (d[0] == pr.node && d[1] == pr.component) return;
  p.at("component").failMessage("node " + structureNodeName(pr.node, cx.sinfo) + " has no support fixing " +
                                kComponentNames[pr.component] +
                                " (a reaction is of a DOF fixed by structure.supports or the beam's ends)");
}

/// A probe of a structure or vehicle DOF: body, node, component. A section force at a
/// structure node: component (default `vertical`) is the direction of the shear force and of
/// the bending plane, and the node's DOF may be fixed.
void readDofProbe(const SceneContext& cx, const JsonValue& p, int vertical, bool section, Probe& pr) {
  const ModelSpec& spec = cx.scene.model;
  p.requireKeys({"label", "body", "node", "part", "x", "component", "quantity", "acceleration_cutoff", "relative_to"});
  const bool s1 = p.at("body").choice({"structure", "vehicle"}) == "structure";
  if (section && !s1) p.at("body").fail("\"structure\" (section forces are of the structure)");
  const FeModel& body = s1 ? spec.structure : spec.vehicle;
  pr.kind = s1 ? Probe::Kind::StructureDof : Probe::Kind::VehicleDof;
  if (p.atMostOne({"node", "part"}) == "part") {
    if (s1 || cx.car_bodies.empty())
      p.at("part").failMessage("parts are those of a vehicle of type \"rail_vehicle\" (give \"node\")");
    pr.node = cx.nodeIndex(p.at("part"), 2);
  } else {
    pr.node = cx.nodeIndex(p.at("node", "a node index (or, for a rail vehicle, \"part\")"), s1 ? 1 : 2);
  }
  if (section) {
    pr.component = p.has("component") ? readComponent(p.at("component"), cx.dim) : vertical;
    if (pr.component >= 3) p.at("component").fail("a translation (Ux, Uy, Uz): the direction of the shear force");
    return;
  }
  pr.component = readComponent(p.at("component", "a component name"), cx.dim);
  if (auto x = p.find("x")) {  // a point of the part's rigid body, x ahead of its centre
    if (!p.has("part")) x->failMessage("\"x\" is the position along a rail vehicle's part: give \"part\"");
    if (pr.component > 2) x->failMessage("\"x\" moves the point of a translation: the component must be Ux or Uy");
    bool rotates = false;
    for (int c = 3; c < 6; ++c) rotates = rotates || body.dof(pr.node, c) >= 0;
    if (!rotates) x->failMessage("this part has no pitch (a wheelset): \"x\" must be left out");
    pr.arm = x->number() * cx.e;
  }
  if (body.dof(pr.node, pr.component) < 0)
    p.at("component").failMessage(
        "node " + (s1 ? structureNodeName(pr.node, cx.sinfo) : std::to_string(pr.node)) + " has no free " +
        kComponentNames[pr.component] + " DOF (fixed by a support?)");
}

/// A probe of a point of a rail: rail, position or fraction, component (default `vertical`).
void readRailProbe(const SceneContext& cx, const JsonValue& p, int vertical, Probe& pr) {
  p.requireKeys({"label", "rail", "position", "fraction", "component", "quantity", "acceleration_cutoff", "relative_to"});
  pr.kind = Probe::Kind::RailPoint;
  pr.rail = cx.railIndex(p.at("rail", "a rail index (or give body, node, component)"));
  const double L = cx.geo[pr.rail].length;
  if (p.exactlyOne({"position", "fraction"}) == "position")
    pr.position = p.at("position").inRange(0, L, false, false);
  else
    pr.position = p.at("fraction").inRange(0, 1, false, false) * L;
  pr.component = p.has("component") ? readComponent(p.at("component"), cx.dim) : vertical;
  if (pr.component >= 3) p.at("component").fail("a translation (Ux, Uy, Uz) for a rail point");
}

/// acceleration_cutoff: {"Hz": f} or "en1990" (acceleration_cutoff.hpp).
AccelerationCutoff readCutoff(const JsonValue& v) {
  AccelerationCutoff c;
  if (v.json().is_string()) {
    v.choice({"en1990"});
    c.kind = AccelerationCutoff::Kind::En1990;
    return c;
  }
  if (!v.json().is_object()) v.fail("\"en1990\" or {\"Hz\": f}");
  v.requireKeys({"Hz"});
  c.kind = AccelerationCutoff::Kind::Hz;
  c.hz = v.positive("Hz");
  return c;
}

/// output.envelope: every, component, acceleration_cutoff, deck (deck_envelope.hpp).
DeckEnvelopeSpec readEnvelope(const SceneContext& cx, const JsonValue& e, int vertical) {
  e.requireKeys({"every", "component", "acceleration_cutoff", "deck"});
  DeckEnvelopeSpec spec;
  if (e.has("every")) spec.every = e.at("every").integerAtLeast(1);
  spec.component = e.has("component") ? readComponent(e.at("component"), cx.dim) : vertical;
  if (spec.component >= 3) e.at("component").fail("a translation (Ux, Uy, Uz) for the rail points");
  if (e.has("acceleration_cutoff")) spec.acceleration_cutoff = readCutoff(e.at("acceleration_cutoff"));
  if (e.has("deck"))
    spec.deck = e.at("deck").choice({"ballasted", "direct_fastening"}) == "ballasted"
                    ? DeckEnvelopeSpec::Deck::Ballasted
                    : DeckEnvelopeSpec::Deck::DirectFastening;
  return spec;
}

Probe readProbe(const SceneContext& cx, const JsonValue& p, int vertical, std::set<std::string>& labels) {
  Probe pr;
  const JsonValue lab = p.at("label", "a column name");
  pr.label = lab.string();
  if (pr.label.empty() || pr.label.find_first_of(",\"\n\r") != std::string::npos)
    lab.fail("a non-empty label without commas, quotes or line breaks");
  if (!labels.insert(pr.label).second) lab.fail("a label not used by another probe");
  if (p.has("quantity")) {
    const std::string q = p.at("quantity").choice(
        {"displacement", "velocity", "acceleration", "bending_moment", "shear_force", "reaction"});
    pr.quantity = q == "velocity"         ? Probe::Quantity::Velocity
                  : q == "acceleration"   ? Probe::Quantity::Acceleration
                  : q == "bending_moment" ? Probe::Quantity::BendingMoment
                  : q == "shear_force"    ? Probe::Quantity::ShearForce
                  : q == "reaction"       ? Probe::Quantity::Reaction
                                          : Probe::Quantity::Displacement;
  }
  if (pr.quantity == Probe::Quantity::Reaction) readReactionProbe(cx, p, pr);
  else if (p.has("body")) readDofProbe(cx, p, vertical, pr.sectionForce(), pr);
  else readRailProbe(cx, p, vertical, pr);
  if (p.has("acceleration_cutoff")) {
    const JsonValue c = p.at("acceleration_cutoff");
    if (pr.quantity != Probe::Quantity::Acceleration || pr.kind == Probe::Kind::VehicleDof)
      c.failMessage("applies to a structure acceleration only (\"quantity\": \"acceleration\" of a rail point or a "
                    "structure node)");
    pr.acceleration_cutoff = readCutoff(c);
  }
  if (auto rel = p.find("relative_to")) {
    rel->choice({"rigid"});
    if (pr.sectionForce()) rel->failMessage("applies to displacements and their rates, not to section forces");
    if (pr.kind == Probe::Kind::VehicleDof && pr.quantity != Probe::Quantity::Displacement)
      rel->failMessage("a vehicle probe is relative to the structure's rigid motion as a displacement only");
    pr.relative_to_rigid = true;
  }
  return pr;
}

/// output.window {"from": "stop" | t [s], "after": N [s]}: the start of the summary's window,
/// from + after, before time.end. "stop": where the vehicle comes to rest for good (s' = 0
/// from there to time.end): the last motion breakpoint with the vehicle moving before it.
double readWindow(const SceneContext& cx, const JsonValue& w) {
  w.requireKeys({"from", "after"});
  const RunSpec& run = cx.scene.run;
  const JsonValue f = w.at("from", "\"stop\" or a time [s]");
  double from = 0;
  if (f.json().is_string()) {
    f.choice({"stop"});
    const MotionProfile& m = *run.motion;
    if (m.sDot(run.t_end) != 0)
      f.failMessage("the vehicle does not stop by time.end = " + fmt(run.t_end) + " s (s' = " + fmt(m.sDot(run.t_end)) +
                    " m/s there)");
    from = run.t_start;
    double prev = run.t_start;
    for (double t : m.breakpoints(run.t_start, run.t_end)) {
      if (t > prev && m.sDot(0.5 * (prev + t)) != 0) from = t;  // moving on (prev, t)
      prev = t;
    }
  } else {
    from = f.number();
  }
  const double after = w.has("after") ? w.at("after").nonNegative() : 0.0;
  if (!(from + after < run.t_end))
    w.failMessage("the window starts at " + fmt(from + after) + " s, not before time.end = " + fmt(run.t_end) + " s");
  return from + after;
}

/// The labels of the comfort probes start with this.
constexpr const char* kComfortProbePrefix = "comfort_";

/// A rail vehicle's passenger-comfort probes: the vertical acceleration of every car body at
/// its two bogie pivots (x = +-a). The acceleration is linear along the rigid body, so its
/// largest magnitude between the pivots is at one of them (docs/theory.md, "Rail vehicles").
void addComfortProbes(SceneContext& cx) {
  const Eigen::Vector3d up = -cx.scene.model.gravity.normalized();
  int vertical = Uy;
  up.cwiseAbs().maxCoeff(&vertical);
  for (std::size_t k = 0; k < cx.car_bodies.size(); ++k) {
    const CarBody& cb = cx.car_bodies[k];
    for (const auto& [end, x] : {std::pair{"front", cb.front_pivot}, std::pair{"rear", cb.rear_pivot}}) {
      Probe pr;
      pr.kind = Probe::Kind::VehicleDof;
      pr.node = cb.node;
      pr.component = vertical;
      pr.quantity = Probe::Quantity::Acceleration;
      pr.arm = x * cx.e;
      pr.label = std::string(kComfortProbePrefix) + "car_body_" + std::to_string(k + 1) + "_" + end;
      cx.scene.comfort_probes.push_back(pr.label);
      cx.scene.run.probes.push_back(pr);
    }
  }
}

}  // namespace

void readOutputSection(SceneContext& cx) {
  auto ou = cx.root.find("output");
  if (!ou) {
    addComfortProbes(cx);
    return;
  }
  RunSpec& run = cx.scene.run;
  const Eigen::Vector3d& gravity = cx.scene.model.gravity;
  ou->requireKeys({"dt", "samples", "probes", "wheel_forces", "energy", "momentum", "rigid_body", "modal_amplitudes",
                   "window", "determinant_length", "envelope"});
  if (ou->has("determinant_length")) cx.scene.determinant_length = ou->at("determinant_length").inRange(0.04, 1e6, true, false);
  const std::string ok = ou->atMostOne({"dt", "samples"});
  if (ok == "dt") run.output_dt = ou->at("dt").positive();
  else if (ok == "samples") run.output_dt = cx.span / ou->at("samples").integerAtLeast(1);
  run.wheel_forces = ou->boolean("wheel_forces", true);
  run.energy = ou->boolean("energy", true);
  run.momentum = ou->boolean("momentum", false);
  run.rigid_body = ou->boolean("rigid_body", false);
  run.modal_amplitudes = ou->boolean("modal_amplitudes", false);
  std::set<std::string> labels;
  // Default component of rail-point probes: the axis of gravity (vertical), else Uy.
  int vertical = Uy;
  if (gravity.norm() > 0) gravity.cwiseAbs().maxCoeff(&vertical);
  if (auto pv = ou->find("probes"))
    for (const JsonValue& p : pv->array()) run.probes.push_back(readProbe(cx, p, vertical, labels));
  if (auto ev = ou->find("envelope")) cx.scene.envelope = readEnvelope(cx, *ev, vertical);
  if (auto wv = ou->find("window")) cx.scene.window_from = readWindow(cx, *wv);
  for (const std::string& l : labels)
    if (l.rfind(kComfortProbePrefix, 0) == 0)
      ou->at("probes").failMessage("the label \"" + l + "\" starts with \"" + kComfortProbePrefix +
                                   "\", which names the rail vehicle's comfort probes: choose another");
  addComfortProbes(cx);
}

}  // namespace flextrack::detail
