// The torsion share of a truss's modes (docs/theory.md, "Mode kinds"): a box truss twists by
// rotating its cross-sections about the track axis, a motion of the section's node
// translations (its bars carry no rotation, and makeBoxTruss removes the longerons' twist), so
// the share counts the rotation of each section fitted to its node translations. Checked
// against an independent fit: per section, a mass-weighted least-squares fit of the in-plane
// rigid motion (two translations and the rotation about x) to the node translations by a
// generic solver, its rotation's kinetic energy over the mode's.
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <vector>

#include "common/fixtures.hpp"
#include "flextrack/fe/fe_model.hpp"
#include "flextrack/reduction/modal.hpp"
#include "flextrack/reduction/mode_kinds.hpp"

using namespace flextrack;

namespace {

// The mode's kinetic energy in the rotations of its cross-sections about x (sections: the
// nodes of one x), over its whole lumped kinetic energy (translations and rotations, as
// modeShares weighs them: each node's mean diagonal translational and rotational mass).
double fittedTorsionShare(const FeModel& body, const Modes& m, int j) {
  std::map<long, std::vector<int>> sections;
  for (int node = 0; node < body.numNodes(); ++node) sections[std::lround(body.nodes(node, 0) * 1e6)].push_back(node);
  auto massOf = [&](int node, int c0) {
    double s = 0;
    int n = 0;
    for (int c = c0; c < c0 + 3; ++c)
      if (const int d = body.dof(node, c); d >= 0) s += body.M.coeff(d, d), ++n;
    return n > 0 ? s / n : 0.0;
  };
  double rot = 0, total = 0;
  for (int node = 0; node < body.numNodes(); ++node)
    for (int c = 0; c < 6; ++c)
      if (const int d = body.dof(node, c); d >= 0) total += massOf(node, c < 3 ? 0 : 3) * m.phi(d, j) * m.phi(d, j);
  for (const auto& [x, nodes] : sections) {
    if (nodes.size() < 2) continue;
    // Rows (uy, uz) of node i: [1 0 -(z_i - z0)] [ty tz theta]^T and [0 1 (y_i - y0)], weighted by
    // sqrt(m_i); (y0, z0) any point (the fit's translations absorb it).
    const int n = static_cast<int>(nodes.size());
    Eigen::MatrixXd A(2 * n, 3);
    Eigen::VectorXd b(2 * n);
    for (int k = 0; k < n; ++k) {
      const int node = nodes[k];
      const double w = std::sqrt(massOf(node, 0));
      const double y = body.nodes(node, 1), z = body.nodes(node, 2);
      A.row(2 * k) << w, 0, -w * z;
      A.row(2 * k + 1) << 0, w, w * y;
      b(2 * k) = w * m.phi(body.dof(node, Uy), j);
      b(2 * k + 1) = w * m.phi(body.dof(node, Uz), j);
    }
    const Eigen::Vector3d p = A.colPivHouseholderQr().solve(b);
    // The fitted rotation's energy: the part of A p that the rotation column adds beyond the
    // translations (the columns projected orthogonal to the translation columns).
    Eigen::MatrixXd T = A.leftCols(2);
    const Eigen::VectorXd r = A.col(2) - T * T.colPivHouseholderQr().solve(A.col(2));
    rot += std::pow(p(2), 2) * r.squaredNorm();
  }
  return rot / total;
}

}  // namespace

// A free 10-bay box truss (2 m bays, 2 m square): its torsion modes are those whose sections
// turn. Before the fit, every share of rotation about x was 0 (no nodal Rx DOF) and these
// modes were tagged transverse or lateral.
BOOST_AUTO_TEST_CASE(box_truss_torsion_modes_are_torsion) {
  BeamSection longeron = testBeamSection();
  BeamSection web = testBeamSection();
  web.A = 1e-3;
  const FeModel truss = makeBoxTruss(10, 2.0, 2.0, longeron, web, MassKind::Consistent);
  const Modes m = lowestModes(truss, 20);
  const TrackFrame frame = trackFrame(3, Eigen::Vector3d::UnitX(), Eigen::Vector3d(0, 0, -9.81));
  const std::vector<ModeShares> shares = modeShares(truss, m, frame);
  const std::vector<ModeKind> kinds = modeKinds(m, shares);
  int torsion = 0;
  for (int j = m.firstFlexible(); j < m.lambda.size(); ++j) {
    const double fit = fittedTorsionShare(truss, m, j);
    const ModeShares& s = shares[j];
    BOOST_TEST_MESSAGE("mode " << j << ": omega " << std::sqrt(m.lambda(j)) << " rad/s, shares axial " << s.axial
                               << " transverse " << s.transverse << " lateral " << s.lateral << " torsion "
                               << s.torsion << " (independent fit " << fit << "), kind " << modeKindName(kinds[j]));
    // The same quantity by a different algorithm: equal to round-off of the modal energies
    // (1e-12; the sums run over a few hundred terms of O(1)).
    BOOST_TEST(std::abs(s.torsion - fit) < 1e-12);
    BOOST_TEST(std::abs(s.axial + s.transverse + s.lateral + s.torsion - 1) < 1e-12);
    if (fit > 0.5) {
      ++torsion;
      BOOST_TEST((kinds[j] == ModeKind::Torsion));
    }
  }
  // The first two torsion modes lie among the lowest 14 flexible ones (155.8 and 301.9 rad/s in
  // `flextrack modes` of this truss).
  BOOST_TEST(torsion >= 2);
}
