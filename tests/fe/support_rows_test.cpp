// The supports' rows of the stiffness that applySupports keeps (FeModel::support_K,
// support_dofs, support_rigid_load; flextrack/fe/fe_model.hpp): they are the rows of the
// unsupported K at the fixed DOFs, over the free ones, through repeated applySupports, and the
// reactions they give balance the loads (equilibrium of the whole beam).
#include <boost/test/unit_test.hpp>

#include <Eigen/SparseCholesky>
#include <cmath>

#include "common/fixtures.hpp"
#include "flextrack/fe/fe_model.hpp"

using namespace flextrack;

BOOST_AUTO_TEST_CASE(support_rows_are_the_unsupported_rows_through_two_calls) {
  const FeModel full = makeBeam(2, 10.0, 8, testBeamSection(), MassKind::Consistent, BeamEnds::FreeFree);
  FeModel m = full;
  Support a{0, {}}, b{8, {}};
  a.fixed[Ux] = a.fixed[Uy] = true;
  b.fixed[Uy] = true;
  applySupports(m, {a});
  applySupports(m, {b});  // the rows of the first call lose node 8's Uy column
  BOOST_REQUIRE_EQUAL(m.support_dofs.size(), 3u);
  BOOST_REQUIRE_EQUAL(m.support_K.rows(), 3);
  BOOST_REQUIRE_EQUAL(m.support_K.cols(), m.numDofs());
  const Eigen::MatrixXd K = Eigen::MatrixXd(full.K), S = Eigen::MatrixXd(m.support_K);
  for (int r = 0; r < 3; ++r) {
    const int node = m.support_dofs[r][0], comp = m.support_dofs[r][1];
    const int i = full.dof(node, comp);
    for (int k = 0; k < m.numNodes(); ++k)
      for (int c = 0; c < 6; ++c)
        if (m.dof(k, c) >= 0) BOOST_TEST(S(r, m.dof(k, c)) == K(i, full.dof(k, c)));  // copied, not recomputed
    BOOST_TEST(m.support_rigid_load.row(r) == full.rigid_load.row(i));
  }
}

BOOST_AUTO_TEST_CASE(reactions_from_the_support_rows_balance_the_loads) {
  // A pinned beam under a nodal force F at node 3 and its self weight: the reactions
  // R = S u - f_fixed sum to minus the total load, and their moment about node 0 balances the
  // loads' (the whole beam's equilibrium, an identity the rows must satisfy to round-off).
  FeModel m = testBeam2d(8);
  const Eigen::Vector3d g(0, -9.81, 0);
  Eigen::VectorXd f = gravityLoad(m, g);
  const double F = -5e3;
  f(m.dof(3, Uy)) += F;
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(m.K);
  const Eigen::VectorXd u = ldlt.solve(f);
  const Eigen::VectorXd R = m.support_K * u - m.support_rigid_load * g;
  double sum_y = 0, moment = 0;
  for (std::size_t r = 0; r < m.support_dofs.size(); ++r)
    if (m.support_dofs[r][1] == Uy) {
      sum_y += R(r);
      moment += R(r) * m.nodes(m.support_dofs[r][0], 0);
    }
  const BeamSection sec = testBeamSection();
  const double W = sec.massPerLength() * 10.0 * 9.81;  // the beam's weight [N]
  BOOST_TEST(std::abs(sum_y - (W - F)) < 1e-9 * W);
  // Moments about x = 0: R_end * 10 = W * 5 - F * x_3 (x_3 = 3.75 m).
  BOOST_TEST(std::abs(moment - (W * 5 - F * m.nodes(3, 0))) < 1e-9 * W * 10);
}
