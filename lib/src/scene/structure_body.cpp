// The scene's structure body (scene_readers.hpp): a beam, a planar or box truss or a Matrix
// Market body, its nodal masses and supports, and the check that its rigid-body modes match the
// supports (docs/scene-format.md, "structure").

#include "scene/scene_readers.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "flextrack/io/matrix_market.hpp"
#include "flextrack/reduction/modal.hpp"
#include "flextrack/fe/rigid_body.hpp"

namespace flextrack::detail {

using json = nlohmann::json;

/// The number of rigid-body modes must match the supports: `rigid_body_modes` when given, else
/// 0 for a structure with `supports` or a beam with supported ends. The count is that of the
/// rigid motions the supports leave strain free (rigidBodyModes: the geometry, not the
/// eigenvalues); a mismatch is a missing support or one where none was meant. Then no mode
/// beyond them may have zero energy (a node or DOF that nothing holds, a truss that racks):
/// the lowest few modes are computed and one at the round-off floor of its Rayleigh quotient
/// (and, for a generated beam or truss, under which every element moves rigidly) is a
/// mechanism. Free structures without the key are not checked.
std::shared_ptr<const SolvedModes> checkRigidBodyModes(const FeModel& m, const JsonValue& o, const std::string& type) {
  int expected = -1;
  std::string why;
  if (auto r = o.find("rigid_body_modes")) {
    expected = r->integerAtLeast(0);
    why = "structure.rigid_body_modes";
  } else if (o.has("supports")) {
    expected = 0;
    why = "a structure with supports (set \"rigid_body_modes\" if some are meant to stay free)";
  } else if (type == "beam" && (!o.has("ends") || o.at("ends").json() != "free-free")) {
    expected = 0;
    why = "a beam with supported ends (pinned-pinned unless \"ends\" says otherwise)";
  }
  if (expected < 0) return nullptr;
  const JsonValue& at = o.has("rigid_body_modes") ? o.at("rigid_body_modes") : o;
  const RigidBodyModes rb = rigidBodyModes(m);
  const int r = rb.count();
  if (r != expected) {
    std::ostringstream os;
    os << "the structure has " << r << " rigid-body (zero-frequency) mode" << (r == 1 ? "" : "s") << ", expected "
       << expected << " for " << why
       << (r > expected ? ": a mechanism (supports that leave it free to move as a rigid body)" : ": more supports than meant")
       << "; " << rb.summary();
    at.failMessage(os.str());
  }
  const int n = m.numDofs();
  // The lowest 6 modes beyond the rigid ones, or as many as the scene keeps ("modes": N) if
  // more: the build then takes them instead of solving again (SolvedModes).
  int keep = 0;
  if (auto v = o.find("modes"); v && v->json().is_number_integer()) keep = v->json().get<int>();
  const int k = std::min(n, std::max(r + 6, keep));
  if (k <= r) return nullptr;
  auto solved = std::make_shared<SolvedModes>();
  Modes& modes = solved->modes;
  try {
    modes = lowestModes(m.K, m.M, k, rb.basis, &m);
  } catch (const std::exception& e) {
    o.failMessage(std::string("cannot compute the structure's lowest modes: ") + e.what());
  }
  modes.rigid_source = "from the geometry: " + rb.summary();  // as lowestModes(FeModel, m) says
  if (modes.zero_energy > 0) {
    std::ostringstream os;
    os << "the structure has " << (modes.firstFlexible() == k && k < n ? "at least " : "") << modes.zero_energy
       << " zero-energy mode" << (modes.zero_energy == 1 ? "" : "s") << " besides its " << r
       << " rigid-body mode" << (r == 1 ? "" : "s")
       << " (strain energy phi^T K phi, evaluated exactly, within the round-off of K's entries";
    if (m.element_stiffness)
      os << ", and every element moves rigidly under it), expected none: a mechanism (a DOF or node that nothing "
         << "restrains, or a truss that can rack)";
    else
      os << "), expected none: a mechanism (a DOF or node that nothing restrains, or a truss that can rack), or a "
         << "mesh so fine that K in double precision no longer resolves its lowest modes (that round-off grows as "
         << "elements^3.5 on a beam: coarsen the mesh); matrices read from files carry no element stiffnesses, "
         << "whose deformation would tell the two apart";
    at.failMessage(os.str());
  }
  solved->fingerprint = matrixFingerprint(m.K, m.M);
  return solved;
}

namespace {

/// structure.type "beam" (makeBeam); its rho l is the member's mass per length times length.
FeModel readBeamStructure(const JsonValue& o, StructureInfo& info) {
  int dim = 2;
  if (auto d = o.find("dim")) {
    dim = d->integer();
    if (dim != 2 && dim != 3) d->fail("2 or 3");
  }
  const double length = o.at("length", "beam length > 0 [m]").positive();
  const int elements = o.at("elements", "number of beam elements >= 1").integerAtLeast(1);
  // The section keys sit on the structure object itself: read them through a filtered copy.
  json sec = json::object();
  for (const char* k : {"E", "A", "I", "Iz", "Iy", "J", "G", "rho", "mass_per_length",
                        "added_mass_per_length"})
    if (o.has(k)) sec[k] = o.json()[k];
  const JsonValue sec_v(sec, o.path(), o.file());
  const BeamSection section = readSection(sec_v, dim, false);
  BeamEnds ends = BeamEnds::PinnedPinned;
  if (auto e = o.find("ends")) {
    const std::string s =
        e->choice({"pinned-pinned", "clamped-clamped", "clamped-free", "free-free"});
    ends = s == "pinned-pinned"     ? BeamEnds::PinnedPinned
           : s == "clamped-clamped" ? BeamEnds::ClampedClamped
           : s == "clamped-free"    ? BeamEnds::ClampedFree
                                    : BeamEnds::FreeFree;
  }
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), dir = Eigen::Vector3d::UnitX();
  if (auto v = o.find("start")) start = v->vector3(dim == 2);
  if (auto v = o.find("direction")) dir = v->vector3(dim == 2);
  FeModel m = wrap(o, [&] { return makeBeam(dim, length, elements, section, readMassKind(o), ends, start, dir); });
  info.total_mass = section.massPerLength() * length;
  info.mass_source = "mass per length x length of the beam";
  return m;
}

/// structure.type "planar_truss" (makePlanarTruss).
FeModel readPlanarTruss(const JsonValue& o, StructureInfo& info) {
  info.bays = o.at("bays", "number of bays >= 1").integerAtLeast(1);
  const double bay = o.at("bay_length", "bay length > 0 [m]").positive();
  const double depth = o.at("depth", "truss depth > 0 [m]").positive();
  const bool web_beams = o.boolean("web_as_beams", false);
  const BeamSection chord = readSection(o.at("chord", "a section object"), 2, false);
  const BeamSection web = readSection(o.at("web", "a section object"), 2, !web_beams);
  return wrap(o, [&] { return makePlanarTruss(info.bays, bay, depth, chord, web, readMassKind(o), web_beams); });
}

/// structure.type "box_truss" (makeBoxTruss).
FeModel readBoxTruss(const JsonValue& o, StructureInfo& info) {
  info.bays = o.at("bays", "number of bays >= 1").integerAtLeast(1);
  const double bay = o.at("bay_length", "bay length > 0 [m]").positive();
  const double width = o.at("width", "cross-section side > 0 [m]").positive();
  const BeamSection lon = readSection(o.at("longeron", "a section object"), 3, false);
  const JsonValue web_v = o.at("web", "a section object");
  // The battens and diagonals are bars (makeBoxTruss): axial only, no bending or torsion.
  for (const char* k : {"I", "Iz", "Iy", "J", "G"})
    if (web_v.has(k))
      web_v.at(k).failMessage(std::string("the web of a box truss is made of bars (axial only): \"") + k +
                              "\" is not used; give \"E\", \"A\", \"rho\" or \"mass_per_length\" and "
                              "optionally \"added_mass_per_length\"");
  const BeamSection web = readSection(web_v, 3, true);
  return wrap(o, [&] { return makeBoxTruss(info.bays, bay, width, lon, web, readMassKind(o)); });
}

/// The FE model of structure.type (every type but "modal"), its own keys checked.
FeModel readStructureModel(const std::string& scene_path, const JsonValue& o, StructureInfo& info) {
  const std::vector<std::string> common{"type", "supports", "modes", "damping", "nodal_masses", "rigid_body_modes",
                                        "rho_l"};
  auto keys = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    o.requireKeys(extra);
  };
  if (info.type == "beam") {
    keys({"dim", "length", "elements", "E", "A", "I", "Iz", "Iy", "J", "G", "rho",
          "mass_per_length", "added_mass_per_length", "mass", "ends", "start", "direction"});
    return readBeamStructure(o, info);
  }
  if (info.type == "planar_truss") {
    keys({"bays", "bay_length", "depth", "chord", "web", "web_as_beams", "mass"});
    return readPlanarTruss(o, info);
  }
  if (info.type == "box_truss") {
    keys({"bays", "bay_length", "width", "longeron", "web", "mass"});
    return readBoxTruss(o, info);
  }
  if (isImportedType(info.type)) {
    keys(importedKeys(info.type));
    return readImportedStructure(scene_path, o, info);  // scene_import.cpp: node labels in info
  }
  keys({"mass", "stiffness", "mesh", "damping_matrix", "gravity_load"});
  return readMatrixMarketBody(scene_path, o, true);  // rigid_load from the full M, before the supports
}

/// structure.nodal_masses: concentrated masses (and rotary inertias) at nodes.
void readNodalMasses(const JsonValue& nm, FeModel& m, const StructureInfo& info) {
  for (const JsonValue& e : nm.array()) {
    e.requireKeys({"node", "mass", "rotary_inertia"});
    const int node = structureNode(e.at("node"), m, info);
    const double mass = e.at("mass", "mass >= 0 [kg]").nonNegative();
    const double rot = e.number("rotary_inertia", 0.0);
    if (e.has("rotary_inertia")) e.at("rotary_inertia").nonNegative();
    wrap(e, [&] { addNodalMass(m, node, mass, rot); });
  }
}

/// structure.supports: the fixed components of each node (applySupports).
void readSupports(const JsonValue& sup, FeModel& m, const StructureInfo& info) {
  std::vector<Support> supports;
  for (const JsonValue& e : sup.array()) {
    e.requireKeys({"node", "fix"});
    Support s;
    s.node = structureNode(e.at("node"), m, info);
    const JsonValue fix = e.at("fix", "\"all\", \"translations\" or a list of components");
    if (fix.json().is_string()) {
      const std::string f = fix.choice({"all", "translations"});
      for (int c = 0; c < 6; ++c) s.fixed[c] = f == "all" || c < 3;
    } else {
      for (const JsonValue& c : fix.array(1)) s.fixed[readComponent(c, m.dim)] = true;
    }
    supports.push_back(s);
  }
  wrap(sup, [&] { applySupports(m, supports); });
}

}  // namespace

FeModel readStructure(const std::string& scene_path, const JsonValue& o, StructureInfo& info) {
  // "modal" (given modes) is read by readModalStructure (scene_modal.cpp) before this; it is in
  // the list so that a misspelt type names every type there is.
  const std::vector<std::string> types{"beam",         "planar_truss",  "box_truss",   "matrix_market",
                                       "nastran_dmig", "abaqus_matrix", "ansys_hbmat", "modal"};
  std::string listed;
  for (std::size_t i = 0; i < types.size(); ++i)
    listed += (i == 0 ? "" : i + 1 == types.size() ? " or " : ", ") + ("\"" + types[i] + "\"");
  info.type = o.at("type", listed).choice(types);
  if (info.type == "modal") throw std::logic_error("readStructure: a modal structure goes to readModalStructure");
  FeModel m = readStructureModel(scene_path, o, info);
  m.name = "structure";

  if (auto nm = o.find("nodal_masses")) readNodalMasses(*nm, m, info);
  // A beam keeps rho l of the member itself (Eq. 83); the others count every mass, the nodal
  // masses included. The scene may give rho l itself (structure.rho_l).
  if (info.type != "beam") {
    int axis = 0;
    info.total_mass = totalMass(m, &axis);
    info.mass_source = std::string("r^T M r, the mass of a unit rigid translation along ") + "xyz"[axis] +
                       " of the unsupported structure";
  }
  if (auto v = o.find("rho_l")) {
    info.total_mass = v->positive();
    info.mass_source = "structure.rho_l";
  }

  if (auto sup = o.find("supports")) readSupports(*sup, m, info);
  if (m.numDofs() < 1) o.failMessage("the structure has no free DOFs left after the supports");
  info.solved = checkRigidBodyModes(m, o, info.type);
  return m;
}

}  // namespace flextrack::detail
