// Rails with their own beam elements on an imported model (scene_readers.hpp, addRailBeams):
// a solid or membrane model has no rotations at its nodes, but the contact needs the slope of
// the rail between nodes (Hermite shape functions of a beam element). The scene may give the
// rail a beam section: frame elements (fe_elements.hpp, beamElement) between consecutive rail
// nodes are added to K and M, sharing the nodes' translations and bringing the rotations.

#include <Eigen/SparseCore>

#include "fe/fe_elements.hpp"
#include "scene/scene_readers.hpp"

namespace flextrack::detail {

double addRailBeams(FeModel& m, const std::vector<int>& path, const BeamSection& section, std::vector<int>& elements) {
  const std::vector<Component>& comps = componentsOf(m.dim);
  const int n0 = m.numDofs();
  int n = n0;
  // A rail node without any rotation gets the rotations of `dim` as new DOFs; a node that has
  // some keeps what it has (a rotation it lacks is fixed by a support).
  for (int node : path) {
    bool any = false;
    for (Component c : comps) any = any || (c >= Rx && m.dof(node, c) >= 0);
    if (any) continue;
    for (Component c : comps)
      if (c >= Rx) m.dof(node, c) = n++;
  }
  std::vector<Eigen::Triplet<double>> k, mm;
  for (int c = 0; c < m.K.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(m.K, c); it; ++it) k.emplace_back(it.row(), it.col(), it.value());
  for (int c = 0; c < m.M.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(m.M, c); it; ++it)
      mm.emplace_back(it.row(), it.col(), it.value());
  Eigen::MatrixX3d load = Eigen::MatrixX3d::Zero(n, 3);
  if (m.rigid_load.rows() == n0) load.topRows(n0) = m.rigid_load;
  else load.topRows(n0) = m.M * [&] {
      Eigen::MatrixX3d r = Eigen::MatrixX3d::Zero(n0, 3);  // the model's own M r (gravityLoad's fallback)
      for (int node = 0; node < m.numNodes(); ++node)
        for (int c = 0; c < 3; ++c)
          if (m.dof(node, c) >= 0 && m.dof(node, c) < n0) r(m.dof(node, c), c) = 1;
      return r;
    }();
  double added_mass = 0;
  const int per = static_cast<int>(comps.size());
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const int a = path[i], b = path[i + 1];
    Eigen::MatrixXd Ke, Me;
    beamElement(m.dim, m.nodes.row(a).transpose(), m.nodes.row(b).transpose(), section, MassKind::Consistent, Ke, Me);
    std::vector<int> idx;
    for (int node : {a, b})
      for (Component c : comps) idx.push_back(m.dof(node, c));
    // The load of a unit acceleration along each axis on this element: Me times the unit
    // translation of both its nodes (fixed DOFs included, so the coupling to them stays).
    Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(2 * per, 3);
    for (int s = 0; s < 2; ++s)
      for (int j = 0; j < per; ++j)
        if (comps[j] < 3) unit(s * per + j, comps[j]) = 1;
    const Eigen::MatrixXd fe = Me * unit;
    for (int p = 0; p < 2 * per; ++p) {
      if (idx[p] < 0) continue;
      load.row(idx[p]) += fe.row(p);
      for (int q = 0; q < 2 * per; ++q) {
        if (idx[q] < 0) continue;
        if (Ke(p, q) != 0) k.emplace_back(idx[p], idx[q], Ke(p, q));
        if (Me(p, q) != 0) mm.emplace_back(idx[p], idx[q], Me(p, q));
      }
    }
    added_mass += section.massPerLength() * (m.nodes.row(b) - m.nodes.row(a)).norm();
    int e = elementBetween(m, a, b);
    if (e < 0) {
      m.elements.push_back(Element{a, b, ElementKind::Beam});
      e = static_cast<int>(m.elements.size()) - 1;
    }
    elements.push_back(e);
  }
  m.K.resize(n, n);
  m.K.setFromTriplets(k.begin(), k.end());
  m.M.resize(n, n);
  m.M.setFromTriplets(mm.begin(), mm.end());
  m.rigid_load = load;
  return added_mass;
}

}  // namespace flextrack::detail
