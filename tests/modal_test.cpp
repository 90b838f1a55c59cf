// Modal reduction of body 1 (flextrack/modal.hpp): rigid-body modes are counted by what they
// are, whatever the mesh; the lowest flexible modes match the analytic free-free beam.

#define BOOST_TEST_MODULE modal
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "flextrack/fe_model.hpp"
#include "flextrack/modal.hpp"
#include "flextrack/scene.hpp"

using namespace flextrack;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kBetaL1 = 4.730040744862704;  // first root of cos(bL) cosh(bL) = 1

/// The steel beam of issue 9: 10 m, E 2.1e11, A 0.01, I 1e-5, rho 7850.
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
  for (int c = 0; c < K.outerSize(); ++c) w = std::max(w, static_cast<int>(K.outerIndexPtr()[c + 1] - K.outerIndexPtr()[c]));
  return w;
}

}  // namespace

BOOST_AUTO_TEST_CASE(free_free_planar_beam_has_three_rigid_modes_on_any_mesh) {
  const BeamSection s = steel();
  const double L = 10;
  const double lambda1 = std::pow(kBetaL1, 4) * s.E * s.Iz / (s.rho * s.A * std::pow(L, 4));  // 36.59^2
  for (int elements : {100, 700, 1500, 5000}) {
    const FeModel b = makeBeam(2, L, elements, s, MassKind::Consistent, BeamEnds::FreeFree);
    const Modes modes = lowestModes(b.K, b.M, 6);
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
    const Modes modes = lowestModes(b.K, b.M, 8);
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
  // flexible modes are far below 1e-10 max(K_ii)/max(M_ii) but are no mechanism.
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
    BOOST_TEST(scene.model.structure.numDofs() > 90000);
  } catch (const std::exception& e) {
    BOOST_ERROR("the 4000-bay supported truss was refused: " << e.what());
  }
}
