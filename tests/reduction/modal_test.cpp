// Modal reduction of body 1 (flextrack/reduction/modal.hpp): rigid-body modes are counted by what
// they are, whatever the mesh; the lowest flexible modes match the analytic free-free beam.

#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "flextrack/fe/fe_model.hpp"
#include "flextrack/reduction/modal.hpp"
#include "flextrack/report/plausibility.hpp"
#include "flextrack/fe/rigid_body.hpp"
#include "flextrack/scene/scene.hpp"
#include "common/core_fixtures.hpp"

using namespace flextrack;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kBetaL1 = 4.730040744862704;  // first root of cos(bL) cosh(bL) = 1

/// A steel beam: 10 m, E 2.1e11, A 0.01, I 1e-5, rho 7850.
BeamSection steel() {
  BeamSection s;
  s.E = 2.1e11;
  s.A = 0.01;
  s.Iz = s.Iy = 1e-5;
  s.J = 2e-5;
  s.G = 8.1e10;
  s.rho = 7850;
  return s;
}

/// |phi|^T |K| |phi|: the scale of the round-off in the Rayleigh quotient phi^T K phi.
double absEnergy(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& phi) {
  const Eigen::VectorXd a = phi.cwiseAbs();
  double e = 0;
  for (int c = 0; c < K.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it)
      e += a(it.row()) * std::abs(it.value()) * a(it.col());
  return e;
}

/// Most nonzeros in one column of K (K symmetric: in one row).
int maxNonzerosPerRow(const Eigen::SparseMatrix<double>& K) {
  int w = 0;
  for (int c = 0; c < K.outerSize(); ++c) {
    int nnz = 0;
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it) ++nnz;
    w = std::max(w, nnz);
  }
  return w;
}

}  // namespace

BOOST_AUTO_TEST_CASE(free_free_planar_beam_has_three_rigid_modes_on_any_mesh) {
  const BeamSection s = steel();
  const double L = 10;
  const double lambda1 = std::pow(kBetaL1, 4) * s.E * s.Iz / (s.rho * s.A * std::pow(L, 4));  // 36.59^2
  for (int elements : {100, 700, 1500, 5000}) {
    const FeModel b = makeBeam(2, L, elements, s, MassKind::Consistent, BeamEnds::FreeFree);
    const Modes modes = lowestModes(b, 6);
    BOOST_TEST_MESSAGE(elements << " elements: " << modes.rigid << " rigid, first flexible omega = "
                                << modes.omega()(std::min<int>(modes.rigid, 5)) << " rad/s (analytic omega_1 = " << std::sqrt(lambda1) << ")");
    BOOST_TEST(modes.rigid == 3, elements << " elements");
    if (modes.rigid != 3) continue;
    // Tolerance on lambda_1, two parts:
    //  - FE discretisation: Hermite cubics with consistent mass overestimate lambda by
    //    (k h)^4 / 720 to leading order (k = bL / L, h = L / elements); bound it by twice that.
    //    100 elements: 7e-9 relative; 5000: 4e-15.
    //  - round-off: the computed lambda is the Rayleigh quotient phi^T K phi; forming K phi
    //    (w terms per row) and the dot product err by at most w eps |phi|^T |K| |phi| (Higham
    //    Sec. 3.5, first order), the dominant term on fine meshes (5000 elements: 1.7e-14 of it
    //    is lambda_1, w = 9, so up to 1 % in the worst case; 1e-5 at 1500 elements).
    const double kh = kBetaL1 / elements;
    const Eigen::VectorXd phi = modes.phi.col(3);
    const double tol = 2 * std::pow(kh, 4) / 720 * lambda1 + maxNonzerosPerRow(b.K) * kEps * absEnergy(b.K, phi);
    BOOST_TEST(std::abs(modes.lambda(3) - lambda1) <= tol,
               elements << " elements: lambda_1 = " << modes.lambda(3) << ", analytic " << lambda1 << ", tolerance " << tol);
  }
}

BOOST_AUTO_TEST_CASE(free_free_spatial_beam_has_six_rigid_modes) {
  // 3D: three translations and three rotations, the lowest flexible pair being the bending
  // modes in the two planes (Iy = Iz: equal omega_1).
  const BeamSection s = steel();
  const double L = 10;
  const double lambda1 = std::pow(kBetaL1, 4) * s.E * s.Iz / (s.rho * s.A * std::pow(L, 4));
  for (int elements : {100, 1500}) {
    const FeModel b = makeBeam(3, L, elements, s, MassKind::Consistent, BeamEnds::FreeFree);
    const Modes modes = lowestModes(b, 8);
    BOOST_TEST_MESSAGE(elements << " elements, 3D: " << modes.rigid << " rigid, first flexible omega = "
                                << modes.omega()(std::min<int>(modes.rigid, 7)));
    BOOST_TEST(modes.rigid == 6, elements << " elements");
    if (modes.rigid != 6) continue;
    const double kh = kBetaL1 / elements;
    for (int j : {6, 7}) {
      const double tol =
          2 * std::pow(kh, 4) / 720 * lambda1 + maxNonzerosPerRow(b.K) * kEps * absEnergy(b.K, modes.phi.col(j));
      BOOST_TEST(std::abs(modes.lambda(j) - lambda1) <= tol, "mode " << j << ": " << modes.lambda(j) << " vs " << lambda1);
    }
  }
}

BOOST_AUTO_TEST_CASE(long_supported_box_truss_is_not_refused) {
  // transporter3d's truss (supported: no rigid-body mode) at 4000 bays, 96k DOFs: its low
  // flexible modes are far below 1e-10 max(K_ii)/max(M_ii) but are no mechanism. (80k DOFs:
  // the issue's 96k counted six DOFs a node; the box truss has no Rx.)
  std::ifstream in(std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/transporter3d.json");
  nlohmann::json j = nlohmann::json::parse(in);
  const int bays = 4000;
  nlohmann::json& st = j["structure"];
  st["bays"] = bays;
  // Supports of the reference scene at the far end move with the bay count: node 10 -> bays,
  // 11 -> bays + 1, 21 -> 2 bays + 1 (longeron j node i is j (bays + 1) + i).
  st["supports"] = nlohmann::json::parse(R"([{"node": 0, "fix": ["Ux", "Uy", "Uz"]}])");
  st["supports"].push_back({{"node", bays + 1}, {"fix", {"Uy", "Uz"}}});
  st["supports"].push_back({{"node", bays}, {"fix", {"Uy", "Uz"}}});
  st["supports"].push_back({{"node", 2 * bays + 1}, {"fix", {"Uz"}}});
  // (The rails are given by longeron: they follow the bay count.)
  try {
    const Scene scene = parseScene(j.dump(), "transporter3d_4000.json");
    // 4 longerons x (bays + 1) nodes x 5 DOFs (no Rx), less the 8 fixed ones.
    BOOST_TEST(scene.model.structure.numDofs() == 20 * (bays + 1) - 8);
  } catch (const std::exception& e) {
    BOOST_ERROR("the 4000-bay supported truss was refused: " << e.what());
  }
}

BOOST_AUTO_TEST_CASE(rigid_body_count_follows_the_supports) {
  // Independent count: the rigid motions a support set leaves free, by hand.
  const BeamSection s = steel();
  struct Case {
    int dim;
    BeamEnds ends;
    int expected;
  };
  for (const Case& c : {Case{2, BeamEnds::FreeFree, 3}, Case{2, BeamEnds::PinnedPinned, 0}, Case{2, BeamEnds::ClampedFree, 0},
                        Case{3, BeamEnds::FreeFree, 6}, Case{3, BeamEnds::PinnedPinned, 0}}) {
    for (int elements : {10, 2000}) {
      const FeModel b = makeBeam(c.dim, 10, elements, s, MassKind::Consistent, c.ends);
      const RigidBodyModes rb = rigidBodyModes(b);
      BOOST_TEST(rb.count() == c.expected, "dim " << c.dim << ", " << elements << " elements: " << rb.summary());
      BOOST_TEST(rb.fields == (c.dim == 2 ? 3 : 6));
      // The gap: what is not counted is far above the round-off bound (see rigid_body.cpp).
      BOOST_TEST(rb.nearest_other > 1e6, rb.summary());
    }
  }
  // Free-free 2D beam held at node 0 in Uy only: Ux translation and the rotation about node 0.
  FeModel b = makeBeam(2, 10, 50, s, MassKind::Consistent, BeamEnds::FreeFree);
  applySupports(b, {Support{0, {false, true, false, false, false, false}}});
  BOOST_TEST(rigidBodyModes(b).count() == 2);
  // The basis is strain free and orthonormal.
  const RigidBodyModes rb = rigidBodyModes(b);
  BOOST_TEST((rb.basis.transpose() * rb.basis - Eigen::Matrix2d::Identity()).norm() < 1e-14);
  BOOST_TEST(rb.rigid_residual <= 1.0);
}

// Adds a node at (x, y) joined to nothing: two translations of 100 kg each with no stiffness
// (K gains two empty rows), and no rigid-load rows (rigid_load is cleared).
static void addLooseNode(FeModel& b, double x, double y) {
  const int n = b.numDofs(), node = b.numNodes();
  b.nodes.conservativeResize(node + 1, 3);
  b.nodes.row(node) << x, y, 0;
  b.dof.conservativeResize(node + 1, 6);
  b.dof.row(node).setConstant(-1);
  b.dof(node, Ux) = n;
  b.dof(node, Uy) = n + 1;
  b.K.conservativeResize(n + 2, n + 2);
  b.M.conservativeResize(n + 2, n + 2);
  b.M.coeffRef(n, n) = b.M.coeffRef(n + 1, n + 1) = 100;
  b.M.makeCompressed();
  b.rigid_load.resize(0, 3);
}

BOOST_AUTO_TEST_CASE(a_node_nothing_holds_is_a_zero_energy_mode_not_a_rigid_one) {
  // A free-free beam plus a point mass at (5, 1) joined to nothing: K has two extra zero
  // rows. Rigid motions move the mass too, so there are still 3 rigid-body modes; the mass's
  // own two translations are zero-energy modes that are not rigid motions (a mechanism).
  for (int elements : {20, 400}) {  // dense and sparse branches
    FeModel b = makeBeam(2, 10, elements, steel(), MassKind::Consistent, BeamEnds::FreeFree);
    addLooseNode(b, 5, 1);
    BOOST_TEST(rigidBodyModes(b).count() == 3);
    const Modes modes = lowestModes(b, 7);
    BOOST_TEST(modes.rigid == 3);
    BOOST_TEST(modes.zero_energy == 2, elements << " elements: " << modes.zero_energy << " zero-energy modes");
    BOOST_TEST(modes.lambda(modes.firstFlexible()) > 0);
  }
}

BOOST_AUTO_TEST_CASE(a_fine_3d_pinned_beam_is_no_mechanism_and_a_loose_node_on_it_is) {
  // A 100 m pinned-pinned 3D beam (E 2.1e11, A 0.05, Iy = Iz = 0.004, J 0.008, G 8e10,
  // 800 kg/m; lambda_1 = (pi / L)^4 EI / m = 1.023 rad^2/s^2 twice) in 24,000 elements, the
  // fewest at which the double-precision floor of phi^T K phi (lambda_roundoff: 1.77) exceeds
  // the first modes' lambda and the former test took both bending modes for a mechanism. K's
  // entries resolve them (their round-off, lambda_roundoff / w, is 0.29): no zero-energy mode,
  // lambda_1 positive, and the run is told that its lowest modes are round-off (the note of
  // modeRoundoffNotes: floor above 1 % of omega^2). The same beam with a node nothing holds
  // (two translations, 100 kg each, no stiffness): its translations are zero-energy modes
  // (K phi = 0 in the stored entries at any size; the solve's vectors carry about 1e-11 of the
  // stiff modes, which the shifted solve's floor 1e-12 delta covers), the bending modes not.
  const BeamSection s = testing::fineBeamSection();
  FeModel b = makeBeam(3, 100.0, 24000, s, MassKind::Consistent, BeamEnds::PinnedPinned);
  const Modes modes = lowestModes(b, 6);
  BOOST_TEST_MESSAGE("24,000 elements: " << modes.zero_energy << " zero-energy modes, lambda_1 " << modes.lambda(0)
                                         << ", floor " << modes.lambda_roundoff(0));
  BOOST_TEST(modes.zero_energy == 0);
  BOOST_TEST(modes.lambda(0) > 0);
  BOOST_TEST(modes.lambda_roundoff(0) > 0.01 * modes.lambda(0));
  BOOST_TEST(!modeRoundoffNotes(modes).empty());
  addLooseNode(b, 50, 1);
  BOOST_TEST(rigidBodyModes(b).count() == 0);
  const Modes loose = lowestModes(b, 6);
  BOOST_TEST_MESSAGE("with a loose node: " << loose.zero_energy << " zero-energy modes");
  BOOST_TEST(loose.zero_energy == 2);
  BOOST_TEST(loose.lambda(loose.firstFlexible()) > 0);
}

BOOST_AUTO_TEST_CASE(modes_are_eigenpairs_and_M_orthonormal) {
  // Residual of the defining equation (Spectra's test pattern) for the deflated sparse solve.
  // Spectra stops when the operator's Ritz pairs satisfy ||K^-1 M x - theta x|| <= tol theta
  // ||x|| (tol = 1e-12), i.e. ||K x - lambda M x|| <= tol ||K|| ||x||; forming K phi adds
  // w eps || |K| |phi| || <= w eps ||K||_inf ||phi|| (w nonzeros per row). Rigid modes: only
  // the round-off. ||K|| bounded by the largest absolute row sum.
  const FeModel b = makeBeam(2, 10, 700, steel(), MassKind::Consistent, BeamEnds::FreeFree);
  const Modes modes = lowestModes(b, 8);
  const Eigen::MatrixXd I = modes.phi.transpose() * (b.M * modes.phi);
  // M-orthonormality: Rayleigh-Ritz and the Cholesky of Z^T M Z, to a few eps kappa(M).
  BOOST_TEST((I - Eigen::MatrixXd::Identity(8, 8)).cwiseAbs().maxCoeff() < 1e-10);
  const Eigen::VectorXd row_sums = b.K.cwiseAbs() * Eigen::VectorXd::Ones(b.numDofs());
  const double knorm = row_sums.maxCoeff();
  for (int j = 0; j < 8; ++j) {
    const Eigen::VectorXd Kp = b.K * modes.phi.col(j), Mp = b.M * modes.phi.col(j);
    const double res = (Kp - modes.lambda(j) * Mp).norm();
    const double bound = (1e-12 + maxNonzerosPerRow(b.K) * kEps) * knorm * modes.phi.col(j).norm();
    BOOST_TEST(res <= bound, "mode " << j << ": residual " << res << ", bound " << bound);
  }
  BOOST_TEST(modes.lambda.head(3).cwiseAbs().maxCoeff() == 0.0);
  BOOST_TEST(modes.rigid_source.find("from the geometry: 3 of 3") == 0u, modes.rigid_source);
}
