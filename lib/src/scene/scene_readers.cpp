// Readers of the scene file's sections (scene_readers.hpp): structure (with the rigid-body
// mode check), rails, damping, time functions, motion helpers.

#include "scene/scene_readers.hpp"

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
#include "flextrack/fe/rigid_body.hpp"
#include "common/text_detail.hpp"

namespace flextrack::detail {

using json = nlohmann::json;

/// Component name -> Component, valid in `dim`.
int readComponent(const JsonValue& v, int dim) {
  const std::vector<std::string> names2{"Ux", "Uy", "Rz"};
  const std::string c = v.choice(dim == 2 ? names2 : kComponentNames);
  return static_cast<int>(std::find(kComponentNames.begin(), kComponentNames.end(), c) -
                          kComponentNames.begin());
}

BeamSection readSection(const JsonValue& v, int dim, bool bending_optional) {
  v.requireKeys({"E", "A", "I", "Iz", "Iy", "J", "G", "rho", "mass_per_length",
                 "added_mass_per_length"});
  BeamSection s;
  s.E = v.at("E", "Young's modulus > 0 [Pa]").positive();
  s.A = v.at("A", "area > 0 [m^2]").positive();
  const std::string ik = v.atMostOne({"I", "Iz"});
  if (!ik.empty()) s.Iz = v.at(ik).positive();
  else if (!bending_optional) v.at("I", "second moment of area > 0 [m^4]");
  if (dim == 2) {
    for (const char* k : {"Iy", "J", "G"})
      if (v.has(k)) v.at(k).failMessage(std::string("\"") + k + "\" is for 3D models only (dim 3)");
  } else {
    if (v.has("Iy")) {
      s.Iy = v.at("Iy").positive();
    } else if (ik == "I") {
      s.Iy = s.Iz;  // "I": the same second moment in both bending planes
    } else if (!bending_optional) {
      v.at("Iy", "second moment of area > 0 [m^4] (or give \"I\" for both planes)");
    }
    if (v.has("J") || !bending_optional) s.J = v.at("J", "torsion constant > 0 [m^4]").positive();
    if (v.has("G") || !bending_optional) s.G = v.at("G", "shear modulus > 0 [Pa]").positive();
  }
  const std::string mk = v.exactlyOne({"rho", "mass_per_length"});
  if (mk == "rho") s.rho = v.at("rho").positive();
  else s.rho = v.at("mass_per_length").positive() / s.A;
  s.added_mass_per_length = v.number("added_mass_per_length", 0.0);
  if (v.has("added_mass_per_length")) v.at("added_mass_per_length").nonNegative();
  return s;
}

MassKind readMassKind(const JsonValue& o) {
  const auto v = o.find("mass");
  if (!v) return MassKind::Consistent;
  return v->choice({"consistent", "lumped"}) == "lumped" ? MassKind::Lumped : MassKind::Consistent;
}

/// Total translational mass: r^T M r over the unit rigid translations, the largest over the axes.
double totalMass(const FeModel& m, int* axis) {
  double best = 0;
  int best_axis = 0;
  for (int c = 0; c < m.dim; ++c) {
    Eigen::VectorXd r = Eigen::VectorXd::Zero(m.numDofs());
    for (int n = 0; n < m.numNodes(); ++n)
      if (m.dof(n, c) >= 0) r(m.dof(n, c)) = 1;
    const double mass = r.dot(m.M * r);
    // Strictly larger: along x unless another axis carries more (a model without Ux DOFs).
    if (mass > best * (1 + 1e-12)) {
      best = mass;
      best_axis = c;
    }
  }
  if (axis) *axis = best_axis;
  return best;
}

std::string resolvePath(const std::string& scene_path, const JsonValue& v) {
  const std::string p = v.string();
  if (p.empty()) v.fail("a file path");
  std::filesystem::path fp(p);
  if (fp.is_relative()) fp = std::filesystem::path(scene_path).parent_path() / fp;
  if (!std::filesystem::exists(fp)) v.fail("an existing file (looked for " + fp.string() + ")");
  return fp.string();
}

FeModel readMatrixMarketBody(const std::string& scene_path, const JsonValue& o, bool structure) {
  const std::string mass = resolvePath(scene_path, o.at("mass", "a Matrix Market file"));
  const std::string stiffness = resolvePath(scene_path, o.at("stiffness", "a Matrix Market file"));
  const std::string mesh = resolvePath(scene_path, o.at("mesh", "a JSON mesh file"));
  std::string damping;
  if (o.has("damping_matrix")) damping = resolvePath(scene_path, o.at("damping_matrix"));
  // readFeModel's InputError already names the matrix/mesh file and the entry.
  // A structure's K is tested by the factorisation of its eigen-solve (the mechanism check or
  // the build, lowestModes), not by a second one here.
  FeModel m = readFeModel(mass, stiffness, mesh, damping, !structure);
  // Unit-acceleration loads for matrices exported already constrained (readFeModel's M r
  // cannot rebuild the coupling to DOFs that are not in the file).
  if (auto v = o.find("gravity_load")) readGravityLoadFile(m, scene_path, *v);
  return m;
}

DampingSpec readDamping(const JsonValue& v, const FeModel& body, int modes, bool structure, const std::string& type) {
  if (structure)
    v.requireKeys({"modal_ratio", "modal_ratios", "rayleigh", "matrix", "rigid_body_modes", "en1991_additional", "span"});
  else
    v.requireKeys({"modal_ratio", "modal_ratios", "rayleigh", "matrix"});
  DampingSpec d;
  if (auto r = v.find("rigid_body_modes")) d.rigid_body_modes = r->boolean();
  const std::string k = v.exactlyOne({"modal_ratio", "modal_ratios", "rayleigh", "matrix"});
  if (k == "modal_ratio") {
    d.kind = DampingSpec::Kind::Modal;
    d.ratio = v.at(k).inRange(0, 1, false, true);
  } else if (k == "modal_ratios") {
    d.kind = DampingSpec::Kind::Modal;
    const std::vector<JsonValue> items = v.at(k).array(1);
    if (static_cast<int>(items.size()) > modes)
      v.at(k).fail("at most " + std::to_string(modes) + " ratios (one per kept mode)");
    d.ratios.resize(static_cast<int>(items.size()));
    for (std::size_t i = 0; i < items.size(); ++i)
      d.ratios(static_cast<int>(i)) = items[i].inRange(0, 1, false, true);
  } else if (k == "rayleigh") {
    const std::vector<JsonValue> ab = v.at(k).array();
    if (ab.size() != 2) v.at(k).fail("[alpha, beta] (D = alpha M + beta K) [1/s, s]");
    d.kind = DampingSpec::Kind::Rayleigh;
    d.alpha = ab[0].nonNegative();
    d.beta = ab[1].nonNegative();
  } else {
    if (!v.at(k).boolean()) v.at(k).fail("true (use the damping matrix of the model) or remove it");
    if (!body.D) {
      const std::string what = structure ? "structure" : "vehicle";
      if (type == "matrix_market")
        v.at(k).failMessage("the " + what + " has no damping matrix: give " + what + ".damping_matrix (a Matrix Market file)");
      v.at(k).failMessage("a " + what + " of type \"" + type + "\" has no damping matrix (only a \"matrix_market\" " + what +
                          " reads one, from \"damping_matrix\"): give \"modal_ratio\", \"modal_ratios\" or \"rayleigh\"");
    }
    d.kind = DampingSpec::Kind::Matrix;
  }
  return d;
}

// ---------------------------------------------------------------- structure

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

// ---------------------------------------------------------------- rails

/// Element chain -> node chain, checking connectivity.
std::vector<int> chainNodes(const FeModel& m, const std::vector<int>& elements, const JsonValue& where) {
  const Element& e0 = m.elements[elements[0]];
  std::vector<int> nodes;
  if (elements.size() == 1) return {e0.a, e0.b};
  const Element& e1 = m.elements[elements[1]];
  if (e0.b == e1.a || e0.b == e1.b) nodes = {e0.a, e0.b};
  else if (e0.a == e1.a || e0.a == e1.b) nodes = {e0.b, e0.a};
  else where.failMessage("rail elements " + std::to_string(elements[0]) + " and " +
                         std::to_string(elements[1]) + " do not share a node");
  for (std::size_t i = 1; i < elements.size(); ++i) {
    const Element& e = m.elements[elements[i]];
    const int last = nodes.back();
    if (e.a == last) nodes.push_back(e.b);
    else if (e.b == last) nodes.push_back(e.a);
    else where.failMessage("rail element " + std::to_string(elements[i]) + " does not continue the chain at node " +
                           std::to_string(last));
  }
  return nodes;
}

/// The element joining two nodes (preferring Beam elements), or -1.
int elementBetween(const FeModel& m, int a, int b) {
  int found = -1;
  for (std::size_t i = 0; i < m.elements.size(); ++i) {
    const Element& e = m.elements[i];
    if ((e.a == a && e.b == b) || (e.a == b && e.b == a)) {
      if (e.kind == ElementKind::Beam) return static_cast<int>(i);
      found = static_cast<int>(i);
    }
  }
  return found;
}

std::vector<int> elementsOfPath(const FeModel& m, const std::vector<int>& path, const JsonValue& where) {
  std::vector<int> els;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const int e = elementBetween(m, path[i], path[i + 1]);
    if (e < 0)
      where.failMessage("no element joins nodes " + std::to_string(path[i]) + " and " +
                        std::to_string(path[i + 1]));
    els.push_back(e);
  }
  return els;
}

namespace {

/// The elements of one rail, given `how` ("elements", "nodes", "path", "along", "chord" or
/// "longeron", with value hv); `beam`: the rail's own beam section (imported models).
std::vector<int> readRailElements(const std::string& how, const JsonValue& hv, FeModel& m, StructureInfo& info,
                                  const std::optional<BeamSection>& beam, bool imported) {
  std::vector<int> els;
  if (how == "elements") {
    for (const JsonValue& e : hv.array(1)) els.push_back(e.index(static_cast<int>(m.elements.size()), "an element"));
  } else if (how == "nodes" || how == "path") {
    std::vector<int> path;
    const std::vector<JsonValue> items = hv.array(2);
    if (how == "nodes") {
      if (items.size() != 2) hv.fail("[first, last] (a consecutive node range)");
      const int a = items[0].index(m.numNodes(), "a structure node");
      const int b = items[1].index(m.numNodes(), "a structure node");
      if (a == b) hv.fail("two different nodes");
      for (int n = a; n != b; n += (b > a ? 1 : -1)) path.push_back(n);
      path.push_back(b);
    } else {
      for (const JsonValue& n : items) path.push_back(structureNode(n, m, info));
    }
    els = imported ? importedRailElements(m, path, info, beam, hv) : elementsOfPath(m, path, hv);
  } else if (how == "along") {
    hv.choice({"beam"});
    if (info.type != "beam") hv.failMessage("\"along\": \"beam\" needs structure.type \"beam\"");
    for (std::size_t i = 0; i < m.elements.size(); ++i) els.push_back(static_cast<int>(i));
  } else if (how == "chord") {
    const std::string c = hv.choice({"bottom", "top"});
    if (info.type != "planar_truss") hv.failMessage("\"chord\" needs structure.type \"planar_truss\"");
    std::vector<int> path;
    const int first = c == "bottom" ? 0 : info.bays + 1;
    for (int i = 0; i <= info.bays; ++i) path.push_back(first + i);
    els = elementsOfPath(m, path, hv);
  } else {
    if (info.type != "box_truss") hv.failMessage("\"longeron\" needs structure.type \"box_truss\"");
    const int j = hv.index(4, "a longeron (0..3)");
    std::vector<int> path;
    for (int i = 0; i <= info.bays; ++i) path.push_back(j * (info.bays + 1) + i);
    els = elementsOfPath(m, path, hv);
  }
  return els;
}

/// The geometry of a rail on elements `els`: a straight chain of beam elements.
RailGeometry railGeometry(const FeModel& m, const std::vector<int>& els, const JsonValue& hv,
                          const StructureInfo& info) {
  for (std::size_t i = 0; i < els.size(); ++i)
    if (m.elements[els[i]].kind != ElementKind::Beam)
      hv.failMessage("element " + std::to_string(els[i]) +
                     " is a bar (axial only): rails must run on beam elements (G_s, G_ss need rotations)");
  RailGeometry g;
  g.nodes = chainNodes(m, els, hv);
  g.origin = m.nodes.row(g.nodes.front()).transpose();
  const Eigen::Vector3d span = m.nodes.row(g.nodes.back()).transpose() - g.origin;
  g.length = span.norm();
  if (!(g.length > 0)) hv.failMessage("the rail has zero length");
  g.direction = span / g.length;
  for (int n : g.nodes) {
    const Eigen::Vector3d d = m.nodes.row(n).transpose() - g.origin;
    if ((d - d.dot(g.direction) * g.direction).norm() > 1e-9 * g.length)
      hv.failMessage("node " + structureNodeName(n, info) + " is off the straight rail line (rails are rectilinear)");
  }
  return g;
}

}  // namespace

std::vector<Rail> readRails(const std::optional<JsonValue>& rails_v, const JsonValue& root,
                            FeModel& m, StructureInfo& info,
                            std::vector<RailGeometry>& geo) {
  json default_rails;
  std::optional<JsonValue> holder;
  if (!rails_v) {
    if (info.type != "beam")
      root.at("rails", "a list of rails (required unless the structure is a beam)");
    default_rails = json::array({json{{"along", "beam"}}});
    holder.emplace(default_rails, "rails", root.file());
  }
  const JsonValue& rv = rails_v ? *rails_v : *holder;
  std::vector<Rail> rails;
  for (const JsonValue& r : rv.array(1)) {
    r.requireKeys({"elements", "nodes", "path", "along", "chord", "longeron", "approach", "exit", "beam", "offset"});
    const std::string how = r.exactlyOne({"elements", "nodes", "path", "along", "chord", "longeron"});
    const JsonValue hv = r.at(how);
    const bool imported = !info.node_labels.empty();
    if (imported && how != "path")
      hv.failMessage("a model from an FE code (structure.type \"" + info.type +
                     "\") takes its rails as \"path\": the chain of the FE code's node labels in travel order");
    std::optional<BeamSection> beam;
    if (auto b = r.find("beam")) {
      if (!imported) b->failMessage("\"beam\" (the rail's own beam elements) is for structures from FE codes");
      beam = readSection(*b, m.dim, false);
    }
    const std::vector<int> els = readRailElements(how, hv, m, info, beam, imported);
    RailGeometry g = railGeometry(m, els, hv, info);
    if (r.has("approach")) g.approach = r.at("approach").nonNegative();
    if (r.has("exit")) g.exit = r.at("exit").nonNegative();
    Rail rail;
    rail.elements = els;
    rails.push_back(rail);
    geo.push_back(g);
  }
  for (std::size_t i = 1; i < geo.size(); ++i)
    if ((geo[i].direction - geo[0].direction).norm() > 1e-9)
      rv.array()[i].failMessage("rail " + std::to_string(i) +
                                " is not parallel to rail 0 with the same travel direction");
  return rails;
}

// ---------------------------------------------------------------- helpers for time functions

std::function<double(double)> readTimeFunction(const JsonValue& v) {
  v.at("type", "\"constant\", \"sine\", \"ramp\" or \"table\"");
  const std::string type = v.at("type").choice({"constant", "sine", "ramp", "table"});
  if (type == "constant") {
    v.requireKeys({"type"});
    return {};
  }
  if (type == "sine") {
    v.requireKeys({"type", "frequency", "phase"});
    const double f = v.at("frequency", "frequency > 0 [Hz]").positive();
    const double ph = v.number("phase", 0.0);
    return [f, ph](double t) { return std::sin(2 * kPi * f * t + ph); };
  }
  if (type == "ramp") {
    v.requireKeys({"type", "start", "duration"});
    const double t0 = v.number("start", 0.0);
    const double T = v.at("duration", "ramp duration > 0 [s]").positive();
    return [t0, T](double t) { return std::clamp((t - t0) / T, 0.0, 1.0); };
  }
  v.requireKeys({"type", "t", "f"});
  const Eigen::VectorXd t = v.at("t", "increasing times [s]").numbers(2);
  const Eigen::VectorXd f = v.at("f", "factors [-]").numbers(2);
  if (t.size() != f.size()) v.at("f").fail(std::to_string(t.size()) + " values (as many as t)");
  for (int i = 1; i < t.size(); ++i)
    if (!(t(i) > t(i - 1))) v.at("t").array()[i].fail("a time greater than the previous one");
  // Piecewise linear, constant outside the table.
  return [t, f](double x) {
    if (x <= t(0)) return f(0);
    if (x >= t(t.size() - 1)) return f(f.size() - 1);
    const int i = static_cast<int>(std::upper_bound(t.data(), t.data() + t.size(), x) - t.data()) - 1;
    const double w = (x - t(i)) / (t(i + 1) - t(i));
    return (1 - w) * f(i) + w * f(i + 1);
  };
}

int readModes(const JsonValue& o, const std::string& key, int fallback, int available,
              const std::string& what) {
  const auto v = o.find(key);
  if (!v) return std::min(fallback, available);
  const int k = v->integerAtLeast(key == "modes" && what == "structure" ? 1 : 0);
  if (k > available)
    v->fail("at most " + std::to_string(available) + " (" + what + " has " +
            std::to_string(available) + " DOFs available for modes)");
  return k;
}

void readStructureModes(const JsonValue& st, ModelSpec& spec) {
  const int available = spec.structure.numDofs();
  const auto v = st.find("modes");
  if (!v || !v->json().is_object()) {
    spec.structure_modes = readModes(st, "modes", 10, available, "structure");
    return;
  }
  v->requireKeys({"count", "kind"});
  spec.structure_modes = v->at("count", "an integer >= 1").integerAtLeast(1);
  if (spec.structure_modes > available)
    v->at("count").fail("at most " + std::to_string(available) + " (structure has " + std::to_string(available) +
                        " DOFs available for modes)");
  const JsonValue k = v->at("kind", "\"axial\", \"transverse\", \"lateral\", \"torsion\" or a list of them");
  std::vector<JsonValue> names = k.json().is_array() ? k.array(1) : std::vector<JsonValue>{k};
  for (const JsonValue& n : names) {
    ModeKind kind;
    parseModeKind(n.choice({"axial", "transverse", "lateral", "torsion"}), kind);
    spec.structure_mode_kinds.push_back(kind);
  }
}

std::vector<double> readAxleLoadMasses(const JsonValue& v, int count, double g) {
  const nlohmann::json& j = v.json();
  const std::string expected = R"({"kN": [loads...]} or {"N": [loads...]}, one load per wheel)";
  if (!j.is_object() || j.size() != 1) v.fail(expected);
  const std::string unit = j.begin().key();
  if (unit != "kN" && unit != "N") v.fail("the unit \"kN\" or \"N\" as the key: " + expected);
  if (!(g > 0)) v.failMessage("axle loads need loads.gravity (the wheel masses are load / |g|)");
  const JsonValue lv = v.at(unit);
  const std::vector<JsonValue> items = lv.array(1);
  if (static_cast<int>(items.size()) != count) lv.fail(std::to_string(count) + " loads (one per offset)");
  std::vector<double> masses;
  for (const JsonValue& f : items) masses.push_back(f.positive() * (unit == "kN" ? 1e3 : 1.0) / g);
  return masses;
}

double readSpeed(const JsonValue& v) {
  const nlohmann::json& j = v.json();
  if (!j.is_object()) return v.number();
  const std::string expected = R"(a speed: a number [m/s], {"m/s": v} or {"km/h": v})";
  if (j.size() != 1) v.fail(expected);
  const std::string unit = j.begin().key();
  if (unit == "m/s") return v.at(unit).number();
  if (unit == "km/h") return v.at(unit).number() * 1000.0 / 3600.0;
  v.fail("the unit \"m/s\" or \"km/h\" as the key: " + expected);
}

/// First flexible frequency of the structure [rad/s].
double firstFlexibleOmega(const FeModel& m, const JsonValue& where) {
  const int n = m.numDofs();
  const RigidBodyModes rb = rigidBodyModes(m);
  const int k = std::min(n, rb.count() + 2);  // the rigid ones, then the first flexible one
  Modes modes;
  try {
    modes = lowestModes(m.K, m.M, k, rb.basis, &m);
  } catch (const std::exception& e) {
    where.failMessage(std::string("cannot compute the structure's first frequency: ") + e.what());
  }
  if (modes.firstFlexible() >= modes.lambda.size())
    where.failMessage("the structure has no flexible mode among its lowest " + std::to_string(k));
  return std::sqrt(std::max(0.0, modes.lambda(modes.firstFlexible())));
}

}  // namespace flextrack::detail
