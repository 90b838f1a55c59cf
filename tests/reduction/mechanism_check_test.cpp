// The mechanism test of the structure's modes (lib/src/reduction/mechanism_check.cpp,
// docs/theory.md "Mechanisms and round-off"): on a beam so fine that K's entries no longer
// resolve its lowest modes the element deformations still tell them from a mechanism, and
// nodes nothing holds, a node hung on one bar, a truss bay without a diagonal are found.

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "fe/fe_elements.hpp"
#include "flextrack/fe/fe_model.hpp"
#include "flextrack/fe/rigid_body.hpp"
#include "flextrack/reduction/modal.hpp"
#include "common/core_fixtures.hpp"

using namespace flextrack;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The beam of the tests: 100 m, E 2.1e11, A 0.05, Iy = Iz = 0.004, J 0.008, G 8e10, 800 kg/m.
BeamSection section() { return testing::fineBeamSection(); }

// lambda_1 = (pi / L)^4 EI / m of the pinned-pinned Euler-Bernoulli beam (twice in 3D: Iy = Iz).
double pinnedLambda1() { return std::pow(kPi / 100.0, 4) * 2.1e11 * 0.004 / 800.0; }

// Adds a node at p with `translations` translations (Ux, Uy[, Uz]) of 100 kg each, joined to
// nothing (K gains that many empty rows); rigid_load is cleared.
int addLooseNode(FeModel& b, const Eigen::Vector3d& p, int translations) {
  const int n = b.numDofs(), node = b.numNodes();
  b.nodes.conservativeResize(node + 1, 3);
  b.nodes.row(node) = p.transpose();
  b.dof.conservativeResize(node + 1, 6);
  b.dof.row(node).setConstant(-1);
  for (int c = 0; c < translations; ++c) b.dof(node, c) = n + c;
  b.K.conservativeResize(n + translations, n + translations);
  b.M.conservativeResize(n + translations, n + translations);
  for (int c = 0; c < translations; ++c) b.M.coeffRef(n + c, n + c) = 100;
  b.M.makeCompressed();
  b.rigid_load.resize(0, 3);
  return node;
}

// Joins `node` (translations only) to beam node `to` by a bar of the beam's section: K gains
// (EA / l) e e^T on the two nodes' relative translation (barElement), and the element list the
// bar, so that K stays the sum of its elements' stiffnesses.
void addBar(FeModel& b, int to, int node) {
  Eigen::MatrixXd Ke, Me;
  detail::barElement(3, b.nodes.row(to).transpose(), b.nodes.row(node).transpose(), section(), MassKind::Consistent,
                     Ke, Me);
  for (int p = 0; p < 6; ++p)
    for (int q = 0; q < 6; ++q) {
      const int dp = b.dof(p < 3 ? to : node, p % 3), dq = b.dof(q < 3 ? to : node, q % 3);
      if (dp >= 0 && dq >= 0 && Ke(p, q) != 0) b.K.coeffRef(dp, dq) += Ke(p, q);
    }
  b.K.makeCompressed();
  b.elements.push_back(Element{to, node, ElementKind::Bar});
}

// A planar pin-jointed truss of `bays` square bays of 2 m (nodes: bottom 0..bays, top
// bays+1..2 bays+1), every member a bar, a diagonal in every bay but `open` (-1: none open),
// pinned at the bottom left, on a roller at the bottom right, the joints' rotations removed
// (bars carry none and have no rotary mass).
FeModel pinJointedTruss(int bays, int open) {
  const int nb = bays + 1;
  Eigen::MatrixX3d nodes(2 * nb, 3);
  for (int i = 0; i < nb; ++i) {
    nodes.row(i) << 2.0 * i, 0, 0;
    nodes.row(nb + i) << 2.0 * i, 2.0, 0;
  }
  detail::Assembler as(2, nodes);
  BeamSection bar;
  bar.E = 2.1e11;
  bar.A = 0.01;
  bar.rho = 7850;
  for (int i = 0; i < bays; ++i) {
    as.addBar(i, i + 1, bar, MassKind::Consistent);
    as.addBar(nb + i, nb + i + 1, bar, MassKind::Consistent);
    if (i != open) as.addBar(i, nb + i + 1, bar, MassKind::Consistent);
  }
  for (int i = 0; i < nb; ++i) as.addBar(i, nb + i, bar, MassKind::Consistent);
  FeModel m = as.finish("pin-jointed truss");
  std::vector<Support> s;
  for (int k = 0; k < 2 * nb; ++k) {
    Support r{k, {}};
    r.fixed[Rz] = true;
    r.fixed[Ux] = k == 0;
    r.fixed[Uy] = k == 0 || k == bays;
    s.push_back(r);
  }
  applySupports(m, s);
  return m;
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_pinned_3d_beam_past_the_resolution_of_its_entries_is_no_mechanism) {
  // 30,000 elements (K's entries still resolve lambda_1: exact rho 0.858 against their
  // round-off 0.47) and 40,000 (they do not: rho 1.023 against 0.9, where the energy test alone
  // found two zero-energy modes, a "mechanism"). The element deformation of the two bending
  // modes is 0.71 (pi h / L)^2 = 7.8e-9 and 4.4e-9, a mechanism's below 1e-11: no zero-energy
  // mode, and lambda_1 is the exact Rayleigh quotient of the stored K, which K's entries know to
  // their round-off: within lambda_roundoff (the double floor, w times that) of the closed form
  // (the discretisation error, (pi h / L)^4 / 720 relative, is 1e-22).
  for (int elements : {30000, 40000}) {
    const FeModel b = makeBeam(3, 100.0, elements, section(), MassKind::Consistent, BeamEnds::PinnedPinned);
    const Modes modes = lowestModes(b, 6);
    BOOST_TEST_MESSAGE(elements << " elements: " << modes.zero_energy << " zero-energy modes, lambda_1 "
                                << modes.lambda(0) << " (closed form " << pinnedLambda1() << "), floor "
                                << modes.lambda_roundoff(0));
    BOOST_TEST(modes.zero_energy == 0, elements << " elements");
    for (int j = 0; j < 2; ++j) {
      BOOST_TEST(modes.lambda(j) > 0);
      BOOST_TEST(std::abs(modes.lambda(j) - pinnedLambda1()) <= modes.lambda_roundoff(j), "mode " << j);
    }
  }
}

// 100,000 elements (h = 1 mm): K's entries leave the lowest modes' energy undetermined to
// about 46 rad^2/s^2, 45 lambda_1 (lambda_1 comes out 7.99, with the round-off note), but the
// solve's vectors deform the elements (r = 1.9e-9, the (h / L)^2 of a smooth field) and are no
// mechanism. About 20 s in Release:
// registered apart, labelled slow (tests/cmake/slow.cmake).
BOOST_AUTO_TEST_CASE(a_100000_element_pinned_3d_beam_is_no_mechanism, *boost::unit_test::disabled()) {
  const FeModel b = makeBeam(3, 100.0, 100000, section(), MassKind::Consistent, BeamEnds::PinnedPinned);
  const Modes modes = lowestModes(b, 6);
  BOOST_TEST_MESSAGE("100,000 elements: " << modes.zero_energy << " zero-energy modes, lambda_1 " << modes.lambda(0)
                                          << ", floor " << modes.lambda_roundoff(0));
  BOOST_TEST(modes.zero_energy == 0);
  BOOST_TEST(modes.lambda(0) > 0);
}

BOOST_AUTO_TEST_CASE(a_loose_node_and_a_node_on_one_bar_are_mechanisms_on_the_fine_beam) {
  // The 40,000-element beam with a node nothing holds (two translations of 100 kg: two
  // zero-energy modes; the energy test alone counted the two bending modes too, four), and with
  // a node of three translations hung from midspan by one bar along y instead (it may still
  // move along x and z, turning the bar rigidly about its other end: two). The first flexible
  // mode is still lambda_1 to the floor. (With 6 modes asked, the shifted Lanczos returned
  // only one of the hung node's two null vectors, the bending modes filling the rest: 8.)
  FeModel b = makeBeam(3, 100.0, 40000, section(), MassKind::Consistent, BeamEnds::PinnedPinned);
  FeModel hung = b;
  addLooseNode(b, Eigen::Vector3d(50, 1, 0), 2);
  BOOST_TEST(rigidBodyModes(b).count() == 0);
  const Modes loose = lowestModes(b, 6);
  BOOST_TEST_MESSAGE("loose node: " << loose.zero_energy << " zero-energy modes");
  BOOST_TEST(loose.zero_energy == 2);
  const int f = loose.firstFlexible();
  BOOST_TEST(std::abs(loose.lambda(f) - pinnedLambda1()) <= loose.lambda_roundoff(f));
  addBar(hung, 20000, addLooseNode(hung, Eigen::Vector3d(50, 1, 0), 3));
  const Modes on_bar = lowestModes(hung, 8);
  BOOST_TEST_MESSAGE("node on one bar: " << on_bar.zero_energy << " zero-energy modes");
  BOOST_TEST(on_bar.zero_energy == 2);
  BOOST_TEST(on_bar.lambda(on_bar.firstFlexible()) > 0);
}

BOOST_AUTO_TEST_CASE(without_element_stiffness_the_energy_test_alone_decides) {
  // The same 40,000-element beam with its element data disowned (as matrices read from a file:
  // FeModel::element_stiffness false): only the energy test is left, and K's entries do not
  // resolve the two bending modes, which it counts as zero energy.
  FeModel b = makeBeam(3, 100.0, 40000, section(), MassKind::Consistent, BeamEnds::PinnedPinned);
  b.element_stiffness = false;
  BOOST_TEST(lowestModes(b, 6).zero_energy == 2);
}

BOOST_AUTO_TEST_CASE(a_planar_free_free_beam_has_its_three_rigid_modes_and_no_mechanism) {
  // 100 m in 40,000 planar elements, free-free: the 3 rigid-body modes from the geometry, no
  // zero-energy mode, the first flexible lambda = (4.730 / L)^4 EI / m to its floor.
  const FeModel b = makeBeam(2, 100.0, 40000, section(), MassKind::Consistent, BeamEnds::FreeFree);
  const Modes modes = lowestModes(b, 6);
  const double lambda1 = std::pow(4.730040744862704 / 100.0, 4) * 2.1e11 * 0.004 / 800.0;
  BOOST_TEST_MESSAGE("free-free: " << modes.rigid << " rigid, " << modes.zero_energy << " zero-energy, lambda "
                                   << modes.lambda(3) << " (closed form " << lambda1 << ")");
  BOOST_TEST(modes.rigid == 3);
  BOOST_TEST(modes.zero_energy == 0);
  BOOST_TEST(std::abs(modes.lambda(3) - lambda1) <= std::max(modes.lambda_roundoff(3), 1e-6 * lambda1));
}

BOOST_AUTO_TEST_CASE(a_truss_bay_without_its_diagonal_racks) {
  // Pin-jointed, statically determinate with every diagonal (2 j = m + 3); without one, one
  // mechanism: the open bay racks. 3 bays (dense solve) and 150 (sparse, the shifted solve).
  for (int bays : {3, 150}) {
    const Modes braced = lowestModes(pinJointedTruss(bays, -1), 4);
    BOOST_TEST(braced.zero_energy == 0, bays << " bays, braced");
    const Modes open = lowestModes(pinJointedTruss(bays, bays / 2), 4);
    BOOST_TEST(open.zero_energy == 1, bays << " bays, one bay open: " << open.zero_energy);
    BOOST_TEST(open.lambda(1) > 0);
  }
}
