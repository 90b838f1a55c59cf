// The rails on the structure (scene_readers.hpp): chains of elements given as element lists or
// node paths, their geometry, and the rails section's checks (docs/scene-format.md, "rails").

#include "scene/scene_readers.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace flextrack::detail {

using json = nlohmann::json;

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

}  // namespace flextrack::detail
