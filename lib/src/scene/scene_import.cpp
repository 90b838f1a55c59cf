// Structures from FE codes in the scene (scene_readers.hpp): structure.type "nastran_dmig"
// (read_dmig.cpp), "abaqus_matrix" (read_abaqus_mtx.cpp) and "ansys_hbmat"
// (read_ansys_hbmat.cpp), their node labels, and rails on them. docs/scene-format.md documents the keys, docs/own-model.md the export.

#include <algorithm>
#include <utility>
#include <vector>

#include "io/fe_labelled.hpp"
#include "flextrack/io/matrix_market.hpp"
#include "flextrack/common/errors.hpp"
#include "scene/scene_readers.hpp"
#include "io/unit_systems.hpp"

namespace flextrack::detail {

// (declared in scene_readers.hpp; used by the matrix_market type too)
void readGravityLoadFile(FeModel& m, const std::string& scene_path, const JsonValue& v) {
  const std::string load = resolvePath(scene_path, v);
  try {
    readGravityLoad(m, load);
  } catch (const InputError& e) {
    // The load file's message, plus the scene field that named the file.
    const std::string head = e.file() + (e.location().empty() ? "" : ":" + e.location()) + ": ";
    const std::string what = e.what();
    throw InputError(e.file(), e.location(),
                     what.substr(std::min(head.size(), what.size())) + " (the file given as " + v.path() + " in " +
                         v.file() + ")");
  }
}

bool isImportedType(const std::string& type) {
  return type == "nastran_dmig" || type == "abaqus_matrix" || type == "ansys_hbmat";
}

std::vector<std::string> importedKeys(const std::string& type) {
  if (type == "nastran_dmig") return {"punch", "bulk", "stiffness", "mass", "gravity_load", "dim", "units"};
  if (type == "ansys_hbmat") return {"stiffness", "mass", "mapping", "input", "gravity_load", "dim", "units"};
  return {"stiffness", "mass", "input", "gravity_load", "dim", "units"};
}

FeModel readImportedStructure(const std::string& scene_path, const JsonValue& o, StructureInfo& info) {
  int dim = 3;
  if (auto d = o.find("dim")) {
    dim = d->integer();
    if (dim != 2 && dim != 3) d->fail("2 (planar: DOFs Ux, Uy, Rz only) or 3");
  }
  std::string load_dmig;
  std::optional<JsonValue> load_file;
  int rhs_axis = -1;  // ansys_hbmat: the right-hand side is the load of gravity rhs_g along this axis
  double rhs_g = 0;
  if (auto g = o.find("gravity_load")) {
    const std::vector<std::string> allowed =
        info.type == "nastran_dmig"  ? std::vector<std::string>{"dmig", "matrix_market"}
        : info.type == "ansys_hbmat" ? std::vector<std::string>{"rhs", "matrix_market"}
                                     : std::vector<std::string>{"matrix_market"};
    if (!g->json().is_object())
      g->fail(info.type == "nastran_dmig"  ? "{\"dmig\": NAME} or {\"matrix_market\": file}"
              : info.type == "ansys_hbmat" ? "{\"rhs\": [gx, gy(, gz)]} or {\"matrix_market\": file}"
                                           : "{\"matrix_market\": file}");
    g->requireKeys(allowed);
    const std::string k = g->exactlyOne(allowed);
    if (k == "dmig") {
      load_dmig = g->at(k).string();
      if (load_dmig.empty()) g->at(k).fail("the name of a DMIG matrix in the punch file (e.g. \"PAX\")");
    } else if (k == "rhs") {
      const JsonValue v = g->at(k);
      const Eigen::Vector3d a = v.vector3(dim == 2);
      const std::string want =
          "the gravity [m/s^2] whose load the right-hand side is (ANSYS ACEL with the opposite sign: ACEL,,9.81 is "
          "[0, -9.81" + std::string(dim == 3 ? ", 0" : "") + "]), along one axis";
      int nonzero = 0;
      for (int c = 0; c < 3; ++c)
        if (a(c) != 0) ++nonzero, rhs_axis = c;
      if (nonzero != 1 || rhs_axis >= dim) v.fail(want);
      rhs_g = a(rhs_axis);
    } else {
      load_file = g->at(k);
    }
  }
  LabelledModel lm;
  if (info.type == "nastran_dmig") {
    const std::string punch = resolvePath(scene_path, o.at("punch", "the .pch file with the DMIG matrices"));
    std::vector<std::string> bulk;
    if (auto b = o.find("bulk")) bulk.push_back(resolvePath(scene_path, *b));
    auto name = [&](const char* key, const char* fallback) {
      const auto v = o.find(key);
      if (!v) return std::string(fallback);
      const std::string s = v->string();
      if (s.empty()) v->fail("the name of a DMIG matrix in the punch file");
      return s;
    };
    lm = readNastranDmig(punch, bulk, name("stiffness", "KAAX"), name("mass", "MAAX"), load_dmig, dim);
    info.labels_file = punch;
  } else if (info.type == "ansys_hbmat") {
    const std::string k = resolvePath(scene_path, o.at("stiffness", "the HBMAT file of the stiffness (HBMAT,...,STIFF)"));
    const std::string m = resolvePath(scene_path, o.at("mass", "the HBMAT file of the mass (HBMAT,...,MASS)"));
    const std::string inp = resolvePath(scene_path, o.at("input", "the ANSYS input (.cdb) with NBLOCK or N commands"));
    // HBMAT writes Fname.mapping next to each matrix; "mapping" names one file for both.
    std::string km = hbmatMappingPath(k), mm = hbmatMappingPath(m);
    if (auto v = o.find("mapping")) km = mm = resolvePath(scene_path, *v);
    lm = readAnsysHbmat(k, m, km, mm, inp, dim, rhs_axis, rhs_g);
    info.labels_file = km;
  } else {
    const std::string k = resolvePath(scene_path, o.at("stiffness", "the stiffness .mtx file"));
    const std::string m = resolvePath(scene_path, o.at("mass", "the mass .mtx file"));
    const std::string inp = resolvePath(scene_path, o.at("input", "the .inp file with the *NODE blocks"));
    lm = readAbaqusMatrices(k, m, inp, dim);
    info.labels_file = k;
  }
  if (load_file) readGravityLoadFile(lm.model, scene_path, *load_file);
  if (auto u = o.find("units")) toSi(lm.model, readUnitSystem(*u));
  info.node_labels = lm.node_labels;
  return lm.model;
}

int structureNode(const JsonValue& v, const FeModel& m, const StructureInfo& info) {
  if (info.node_labels.empty()) return v.index(m.numNodes(), "a structure node");
  const int label = v.integer();
  const auto it = std::lower_bound(info.node_labels.begin(), info.node_labels.end(), label);
  if (it == info.node_labels.end() || *it != label)
    v.failMessage("node label " + std::to_string(label) + " is not a node of the matrices in " + info.labels_file +
                  " (labels " + std::to_string(info.node_labels.front()) + ".." +
                  std::to_string(info.node_labels.back()) + ", " + std::to_string(info.node_labels.size()) +
                  " nodes); expected the FE code's label of a node with DOFs");
  return static_cast<int>(it - info.node_labels.begin());
}

std::string structureNodeName(int node, const StructureInfo& info) {
  if (info.node_labels.empty() || node < 0 || node >= static_cast<int>(info.node_labels.size()))
    return std::to_string(node);
  return "label " + std::to_string(info.node_labels[node]);
}

namespace {

/// A node of the model on the rail line strictly between two consecutive nodes of `path`: the
/// rail would pass it without touching it (an imported model has no elements to say that the
/// two are joined, and the rail's element between them would skip the node's stiffness and
/// support). Nodes are on the line within 1e-6 of the rail's length (a GRID card's 8-character
/// field holds about 6 significant digits); strictly between means more than that from both.
void requireNoSkippedNode(const FeModel& m, const std::vector<int>& path, const StructureInfo& info,
                          const JsonValue& where) {
  const Eigen::Vector3d o = m.nodes.row(path.front()).transpose();
  const Eigen::Vector3d span = m.nodes.row(path.back()).transpose() - o;
  const double length = span.norm();
  if (!(length > 0)) return;  // readRails reports the zero-length rail
  const Eigen::Vector3d d = span / length;
  const double tol = 1e-6 * length;
  std::vector<std::pair<double, int>> on;  // nodes on the rail line by rail coordinate
  for (int n = 0; n < m.numNodes(); ++n) {
    const Eigen::Vector3d r = m.nodes.row(n).transpose() - o;
    const double t = r.dot(d);
    if ((r - t * d).norm() <= tol) on.emplace_back(t, n);
  }
  std::sort(on.begin(), on.end());
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double ta = (m.nodes.row(path[i]).transpose() - o).dot(d);
    const double tb = (m.nodes.row(path[i + 1]).transpose() - o).dot(d);
    const auto it = std::upper_bound(on.begin(), on.end(), std::make_pair(std::min(ta, tb) + tol, m.numNodes()));
    if (it == on.end() || !(it->first < std::max(ta, tb) - tol)) continue;
    where.failMessage("node " + structureNodeName(it->second, info) + " lies on the rail between " +
                      structureNodeName(path[i], info) + " and " + structureNodeName(path[i + 1], info) +
                      ", consecutive in the path (entries " + std::to_string(i) + " and " + std::to_string(i + 1) +
                      "): the rail would skip it; add it to the path between them (or give the rail its own "
                      "beam elements, \"beam\", to span from one to the other)");
  }
}

}  // namespace

std::vector<int> importedRailElements(FeModel& m, const std::vector<int>& path, StructureInfo& info,
                                      const std::optional<BeamSection>& beam, const JsonValue& where) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    if (path[i] == path[i + 1]) where.failMessage("node " + structureNodeName(path[i], info) + " twice in a row");
  // A rail with its own beams may span between the nodes it is fastened to; one that runs on
  // the model's nodes must visit every node on its line.
  if (!beam) requireNoSkippedNode(m, path, info, where);
  if (beam) {
    std::vector<int> els;
    const double added = wrap(where, [&] { return addRailBeams(m, path, *beam, els); });
    if (info.mass_source.rfind("r^T M r", 0) == 0) {
      info.total_mass += added;
      info.mass_source += ", plus the rail beams";
    }
    return els;
  }
  // The contact interpolates a rail between its nodes with beam (Hermite) shape functions: the
  // slope comes from the rotations. A node with translations but no rotation is a solid or
  // membrane node; a node with no DOF at all is fixed (a constrained export) and fine.
  for (int n : path) {
    bool translation = false, rotation = false;
    for (int c = 0; c < 3; ++c) translation = translation || m.dof(n, c) >= 0;
    for (int c = 3; c < 6; ++c) rotation = rotation || m.dof(n, c) >= 0;
    if (m.dim == 2) rotation = m.dof(n, Rz) >= 0;
    if (translation && !rotation)
      where.failMessage("rail node " + structureNodeName(n, info) + " has translations but no rotational DOF" +
                        (m.dim == 2 ? " Rz" : "") + " in " + info.labels_file +
                        " (a solid or membrane model?): a rail needs the rotations (its slope between nodes); "
                        "give the rail its own beam elements (\"beam\": a section object on this rail) or model "
                        "the track as beam elements in the FE code");
  }
  std::vector<int> els;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    int e = elementBetween(m, path[i], path[i + 1]);
    if (e < 0) {
      m.elements.push_back(Element{path[i], path[i + 1], ElementKind::Beam});
      e = static_cast<int>(m.elements.size()) - 1;
    }
    els.push_back(e);
  }
  return els;
}

}  // namespace flextrack::detail
