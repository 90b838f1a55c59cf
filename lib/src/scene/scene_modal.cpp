// Modal input (modal_input.hpp): the scene structure type "modal", read from modal.json,
// mesh.json and shapes.mtx, and the writer that exports a built-in model's modes in that form.

#include "scene/scene_modal.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "flextrack/common/errors.hpp"
#include "flextrack/io/matrix_market.hpp"
#include "flextrack/scene/modal_input.hpp"

namespace flextrack {

namespace detail {

using json = nlohmann::json;

bool isModalStructure(const JsonValue& st) {
  return st.json().is_object() && st.json().contains("type") && st.json()["type"] == "modal";
}

namespace {

// A path inside modal.json, relative to it.
std::string relativeTo(const std::string& base_file, const JsonValue& v, const char* what) {
  const std::string p = v.string();
  if (p.empty()) v.fail(what);
  std::filesystem::path fp(p);
  if (fp.is_relative()) fp = std::filesystem::path(base_file).parent_path() / fp;
  if (!std::filesystem::exists(fp)) v.fail(std::string(what) + " that exists (looked for " + fp.string() + ")");
  return fp.string();
}

// m rows of `width` finite numbers.
Eigen::MatrixXd rows(const JsonValue& v, int m, int width) {
  const std::vector<JsonValue> items = v.array();
  if (static_cast<int>(items.size()) != m) v.fail(std::to_string(m) + " rows, one per mode");
  Eigen::MatrixXd out(m, width);
  for (int j = 0; j < m; ++j) {
    const Eigen::VectorXd r = items[j].numbers();
    if (r.size() != width) items[j].fail(std::to_string(width) + " numbers");
    out.row(j) = r.transpose();
  }
  return out;
}

/// The modal file's JSON document. @throws InputError naming the file (and byte) if unreadable.
json readModalFile(const std::string& modal_path) {
  std::ifstream in(modal_path);
  if (!in) throw InputError(modal_path, "", "cannot open the file for reading");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(modal_path, "byte " + std::to_string(e.byte), std::string("invalid JSON: ") + e.what());
  }
}

/// Eigenvalues omega^2 [rad^2/s^2] (or frequencies f [Hz]: omega^2 = (2 pi f)^2), ascending, the
/// first `rigid` of them 0 and the others > 0. `which` is the key that gave them.
Eigen::VectorXd readEigenvalues(const JsonValue& root, int& rigid, std::string& which) {
  which = root.exactlyOne({"eigenvalues", "frequencies_hz"});
  const JsonValue ev = root.at(which);
  Eigen::VectorXd lambda = ev.numbers(1);
  const int nm = static_cast<int>(lambda.size());
  const std::vector<JsonValue> ev_items = ev.array();
  for (int j = 0; j < nm; ++j) {
    if (lambda(j) < 0) ev_items[j].fail("a value >= 0");
    if (which == "frequencies_hz") lambda(j) = std::pow(2 * 3.14159265358979323846 * lambda(j), 2);
  }
  rigid = root.has("rigid_modes") ? root.at("rigid_modes").integerAtLeast(0) : 0;
  if (rigid > nm) root.at("rigid_modes").fail("at most the " + std::to_string(nm) + " modes given");
  for (int j = 0; j < nm; ++j) {
    if (j < rigid && lambda(j) != 0) ev_items[j].fail("0 (mode " + std::to_string(j + 1) + " is a rigid-body mode)");
    if (j >= rigid && !(lambda(j) > 0))
      ev_items[j].fail("a value > 0 (a flexible mode; declare rigid-body modes with rigid_modes)");
    if (j > 0 && lambda(j) < lambda(j - 1)) ev_items[j].fail("ascending values (mode " + std::to_string(j + 1) +
                                                             " is below mode " + std::to_string(j) + ")");
  }
  return lambda;
}

/// Shapes: n x nm, rows in the mesh's DOF index order.
Eigen::MatrixXd readShapes(const JsonValue& root, const std::string& modal_path, int n, int nm,
                           const std::string& which) {
  const JsonValue sh = root.at("shapes", "the mode-shape file (Matrix Market, one column per mode)");
  const std::string shapes_path = relativeTo(modal_path, sh, "a Matrix Market file");
  const Eigen::SparseMatrix<double> S = readMatrixMarket(shapes_path);
  if (S.rows() != n || S.cols() != nm)
    throw InputError(shapes_path, "", "the mode shapes are " + std::to_string(S.rows()) + " x " +
                                          std::to_string(S.cols()) + ", expected " + std::to_string(n) + " x " +
                                          std::to_string(nm) + ": one row per DOF of the mesh and one column per " +
                                          which.substr(0, which.find('_')) + " entry of " + modal_path);
  return Eigen::MatrixXd(S);
}

/// The given modes, mass-normalised: the modal masses phi_j^T M phi_j of the given shapes are
/// scaled to 1 here (Eq. 20), with the participations and gravity loads.
std::shared_ptr<GivenModes> massNormalisedGivenModes(const JsonValue& root, Eigen::VectorXd lambda, Eigen::MatrixXd phi, int rigid) {
  const int nm = static_cast<int>(lambda.size());
  Eigen::VectorXd mu = Eigen::VectorXd::Ones(nm);
  if (auto v = root.find("modal_masses")) {
    mu = v->numbers();
    if (mu.size() != nm) v->fail(std::to_string(nm) + " modal masses, one per mode");
    const std::vector<JsonValue> items = v->array();
    for (int j = 0; j < nm; ++j)
      if (!(mu(j) > 0)) items[j].fail("a modal mass > 0 [kg]");
  }
  auto given = std::make_shared<GivenModes>();
  given->rigid_projections = rows(root.at("participation", "phi_j^T M r for the unit translations x, y, z and "
                                                           "rotations about x, y, z through the origin, one row of "
                                                           "6 per mode"),
                                  nm, 6);
  if (auto v = root.find("gravity_load")) given->gravity_load = rows(*v, nm, 3);
  else given->gravity_load = given->rigid_projections.leftCols(3);
  for (int j = 0; j < nm; ++j) {
    const double s = 1.0 / std::sqrt(mu(j));
    if (mu(j) == 1.0) continue;  // mass-normalised already: no rounding
    phi.col(j) *= s;
    given->rigid_projections.row(j) *= s;
    given->gravity_load.row(j) *= s;
  }
  given->modes.lambda = std::move(lambda);
  given->modes.phi = std::move(phi);
  given->modes.rigid = rigid;
  given->modes.rigid_source = "given by the modal input (" + std::to_string(rigid) + " rigid-body modes)";
  return given;
}

/// Diagonal masses at the mesh DOFs (only the mode kinds read them), else 1; K left empty.
void setDofMasses(const JsonValue& root, FeModel& m) {
  const int n = m.numDofs();
  Eigen::VectorXd dm = Eigen::VectorXd::Ones(n);
  if (auto v = root.find("dof_masses")) {
    dm = v->numbers();
    if (dm.size() != n) v->fail(std::to_string(n) + " masses, one per mesh DOF");
    const std::vector<JsonValue> items = v->array();
    for (int i = 0; i < n; ++i)
      if (!(dm(i) > 0)) items[i].fail("a mass > 0");
  }
  m.M.resize(n, n);
  m.M.reserve(Eigen::VectorXi::Ones(n));
  for (int i = 0; i < n; ++i) m.M.insert(i, i) = dm(i);
  m.M.makeCompressed();
  m.K.resize(n, n);
  m.rigid_load = Eigen::MatrixX3d::Zero(n, 3);  // unused: the gravity load is given per mode
}

}  // namespace

void readModalStructure(const std::string& scene_path, const JsonValue& st, ModelSpec& spec, StructureInfo& info) {
  st.requireKeys({"type", "modal", "modes", "damping", "rho_l"});
  info.type = "modal";
  const std::string modal_path = resolvePath(scene_path, st.at("modal", "the modal input file (modal.json)"));
  const json doc = readModalFile(modal_path);
  const JsonValue root(doc, "", modal_path);
  if (!doc.is_object()) root.fail("a JSON object at the top level");
  root.requireKeys({"mesh", "shapes", "eigenvalues", "frequencies_hz", "modal_masses", "rigid_modes",
                    "participation", "gravity_load", "dof_masses", "total_mass", "description"});

  FeModel m = readMesh(relativeTo(modal_path, root.at("mesh", "the mesh file (nodes, DOF map, rail elements)"),
                                  "a mesh file"));
  m.name = "structure";
  int rigid = 0;
  std::string which;
  Eigen::VectorXd lambda = readEigenvalues(root, rigid, which);
  const int nm = static_cast<int>(lambda.size());
  Eigen::MatrixXd phi = readShapes(root, modal_path, m.numDofs(), nm, which);
  std::shared_ptr<GivenModes> given = massNormalisedGivenModes(root, std::move(lambda), std::move(phi), rigid);
  setDofMasses(root, m);

  info.total_mass = 0;
  info.mass_source = "not given (modal input: give total_mass in the modal file or structure.rho_l)";
  if (auto v = root.find("total_mass")) {
    info.total_mass = v->positive();
    info.mass_source = "total_mass of the modal input " + modal_path;
  }
  if (auto v = st.find("rho_l")) {
    info.total_mass = v->positive();
    info.mass_source = "structure.rho_l";
  }
  spec.structure = std::move(m);
  spec.structure_modes = readModes(st, "modes", nm, nm, "the modal input");
  spec.structure_given = std::move(given);
}

double givenFirstOmega(const GivenModes& given, const JsonValue& where) {
  const Modes& m = given.modes;
  if (m.rigid >= m.lambda.size()) where.failMessage("the modal input has no flexible mode");
  return std::sqrt(m.lambda(m.rigid));
}

}  // namespace detail

// ---------------------------------------------------------------- writer

namespace {

using json = nlohmann::json;

void writeJson(const std::filesystem::path& p, const json& j) {
  std::ofstream out(p);
  if (!out) throw std::runtime_error("writeModalInput: cannot open '" + p.string() + "' for writing");
  out << j.dump(1) << '\n';
  out.flush();
  if (!out) throw std::runtime_error("writeModalInput: writing '" + p.string() + "' failed");
}

const char* const kComp[6] = {"Ux", "Uy", "Uz", "Rx", "Ry", "Rz"};

/// The part of the structure's mesh a modal input keeps: the rail nodes, the nodes of
/// structure-DOF probes and the loaded structure nodes, renumbered, with their DOFs in
/// node-major order and the rail elements.
struct KeptMesh {
  std::map<int, int> new_node;  ///< old node -> new node
  std::vector<int> old_dof;     ///< new DOF -> old DOF
  json nodes = json::array(), dofs = json::array(), elements = json::array(), rails = json::array();
};

KeptMesh keptMesh(const Scene& scene, const ModelSpec& spec, const ContactKinematics& ck) {
  const FeModel& s1 = spec.structure;
  std::set<int> keep;
  for (int r = 0; r < static_cast<int>(spec.rails.size()); ++r)
    for (int node : ck.railNodes(r)) keep.insert(node);
  for (const Probe& p : scene.run.probes)
    if (p.kind == Probe::Kind::StructureDof) keep.insert(p.node);
  for (const NodalLoad& l : spec.loads)
    if (l.body == NodalLoad::Body::Structure) keep.insert(l.node);
  KeptMesh k;
  for (int node : keep) k.new_node[node] = static_cast<int>(k.new_node.size());
  for (int node : keep) {
    k.nodes.push_back({s1.nodes(node, 0), s1.nodes(node, 1), s1.nodes(node, 2)});
    for (int c = 0; c < 6; ++c)
      if (s1.dof(node, c) >= 0) {
        k.dofs.push_back({k.new_node[node], kComp[c], static_cast<int>(k.old_dof.size())});
        k.old_dof.push_back(s1.dof(node, c));
      }
  }
  std::map<int, int> new_element;
  for (const Rail& rail : spec.rails) {
    json list = json::array();
    for (int e : rail.elements) {
      if (!new_element.count(e)) {
        const Element& el = s1.elements[e];
        new_element[e] = static_cast<int>(new_element.size());
        k.elements.push_back({k.new_node.at(el.a), k.new_node.at(el.b), el.kind == ElementKind::Beam ? "beam" : "bar"});
      }
      list.push_back(new_element[e]);
    }
    k.rails.push_back({{"elements", list}, {"approach", rail.approach_length}, {"exit", rail.exit_length}});
  }
  return k;
}

/// modal.json: eigenvalues, unit modal masses, the per-mode projections of the whole model
/// (participation, gravity load) and the kept DOFs' diagonal masses.
json modalDocument(const Scene& scene, const ReducedModel& model, const KeptMesh& k) {
  const FeModel& s1 = model.spec().structure;
  const Modes& modes = model.structureModes();
  const int m1 = model.m1();
  Eigen::MatrixXd gravity = Eigen::MatrixXd::Zero(m1, 3);
  for (int c = 0; c < s1.dim; ++c)
    gravity.col(c) = modes.phi.transpose() * gravityLoad(s1, Eigen::Vector3d::Unit(c));
  const Eigen::MatrixXd& P = model.phi1MRigid();
  json participation = json::array(), gravity_load = json::array(), dof_masses = json::array();
  for (int j = 0; j < m1; ++j) {
    json row = json::array(), grow = json::array();
    for (int c = 0; c < 6; ++c) row.push_back(P(j, c));
    for (int c = 0; c < 3; ++c) grow.push_back(gravity(j, c));
    participation.push_back(row);
    gravity_load.push_back(grow);
  }
  for (int i : k.old_dof) dof_masses.push_back(s1.M.coeff(i, i));
  std::vector<double> lambda(modes.lambda.data(), modes.lambda.data() + m1);
  json modal = {{"description", "modes of " + scene.path + " (flextrack modes --write-modal)"},
                {"mesh", "mesh.json"},
                {"shapes", "shapes.mtx"},
                {"eigenvalues", lambda},
                {"modal_masses", std::vector<double>(m1, 1.0)},
                {"rigid_modes", modes.rigid},
                {"participation", participation},
                {"gravity_load", gravity_load},
                {"dof_masses", dof_masses}};
  if (scene.scales.structure_mass > 0) modal["total_mass"] = scene.scales.structure_mass;
  return modal;
}

/// scene.json: the same scene on the modal structure (nodes renumbered in probes and loads,
/// the vehicle's file paths made absolute: they were relative to the original scene).
json modalScene(const std::string& scene_text, const Scene& scene, int m1, const KeptMesh& k) {
  json sc = json::parse(scene_text);
  const json old_st = sc["structure"];
  json st = {{"type", "modal"}, {"modal", "modal.json"}, {"modes", m1}};
  if (old_st.contains("damping")) st["damping"] = old_st["damping"];
  if (scene.scales.structure_mass > 0) st["rho_l"] = scene.scales.structure_mass;
  sc["structure"] = st;
  // The rails on the kept mesh, with their contact offsets (rails[r].offset) as given.
  json rails = k.rails;
  if (sc.contains("rails") && sc["rails"].is_array())
    for (std::size_t r = 0; r < rails.size() && r < sc["rails"].size(); ++r)
      if (sc["rails"][r].contains("offset")) rails[r]["offset"] = sc["rails"][r]["offset"];
  sc["rails"] = rails;
  auto renumber = [&](json& item) {
    if (item.contains("node") && item["node"].is_number_integer()) item["node"] = k.new_node.at(item["node"].get<int>());
  };
  if (sc.contains("output") && sc["output"].contains("probes"))
    for (json& p : sc["output"]["probes"])
      if (p.value("body", "") == "structure") renumber(p);
  if (sc.contains("loads") && sc["loads"].contains("nodal"))
    for (json& l : sc["loads"]["nodal"])
      if (l.value("body", "structure") == "structure") renumber(l);
  if (sc.contains("vehicle"))
    for (const char* key : {"mass", "stiffness", "mesh", "damping_matrix"})
      if (sc["vehicle"].contains(key) && sc["vehicle"][key].is_string()) {
        std::filesystem::path fp(sc["vehicle"][key].get<std::string>());
        if (fp.is_relative()) fp = std::filesystem::absolute(std::filesystem::path(scene.path).parent_path() / fp);
        sc["vehicle"][key] = fp.string();
      }
  return sc;
}

}  // namespace

void writeModalInput(const std::string& scene_text, const Scene& scene, const ReducedModel& model,
                     const std::string& dir) {
  if (model.phi1Pruned()) throw std::invalid_argument("writeModalInput: the model's phi_1 was pruned (prune_phi1)");
  const ModelSpec& spec = model.spec();
  if (spec.structure_damping.kind == DampingSpec::Kind::Matrix)
    throw std::invalid_argument("structure.damping: a damping matrix cannot be carried by modal input "
                                "(give modal or Rayleigh damping)");
  const KeptMesh k = keptMesh(scene, spec, model.contact());
  const int n = static_cast<int>(k.old_dof.size()), m1 = model.m1();
  Eigen::MatrixXd shapes(n, m1);
  for (int i = 0; i < n; ++i) shapes.row(i) = model.structureModes().phi.row(k.old_dof[i]);

  const std::filesystem::path d(dir);
  std::filesystem::create_directories(d);
  const json mesh = {{"dim", spec.structure.dim}, {"name", "modal input of " + scene.path}, {"nodes", k.nodes},
                     {"dofs", k.dofs}, {"elements", k.elements}};
  writeJson(d / "mesh.json", mesh);
  writeMatrixMarket((d / "shapes.mtx").string(), shapes.sparseView(0.0, 0.0));
  writeJson(d / "modal.json", modalDocument(scene, model, k));
  writeJson(d / "scene.json", modalScene(scene_text, scene, m1, k));
}

}  // namespace flextrack
