// The zero-energy (mechanism) test of the structure's modes (mechanism_check.hpp).
//
// A mode is a mechanism when its strain energy rho = phi^T K phi is zero to within what K
// itself tells. Two round-offs are apart here:
// - The product K phi in double precision cancels: each term phi_i (K phi)_i errs by at most
//   w eps |phi_i| (|K| |phi|)_i (w = most nonzeros per row); with random signs the sum errs by
//   about w eps || phi o (|K| |phi|) ||_2 (the root-sum-square rule; the worst case, all signs
//   alike, w eps |phi|^T |K| |phi|, is sqrt(n) larger). That is floor(j), kept per mode
//   (lambda_roundoff): the eigen-solve works in double precision and knows lambda to it.
// - K's entries carry their own rounding, eps relative: a perturbation |dK_ij| <= eps |K_ij|
//   moves rho by at most eps |phi_i| (|K| |phi|)_i per row, eps || phi o (|K| |phi|) ||_2 =
//   floor(j) / w root-sum-square ("entries" below). Below that K does not say whether the mode
//   has stiffness.
// rho is evaluated exactly (exactEnergy: double-double, none of the first round-off); rho <
// -entries means K is not positive semidefinite. On the 100 m pinned 3D beam of
// tests/reduction/modal_test.cpp (I = 0.004 m^4, 800 kg/m, lambda_1 = 1.023 rad^2/s^2 closed
// form) the double floor reaches lambda_1 near 24,000 elements (floor 1.77 at 24,000, 2.86 at
// 30,000), while the exact rho is 1.61 and 0.858 against entries = 0.29 and 0.47. Both floors
// grow as elements^3.5 on a beam (|K| as h^-3, sqrt(n)): past about 36,000 elements on that
// beam K's entries no longer resolve the lowest modes (at 40,000: rho = 1.023, entries 0.9).
//
// Energy alone then cannot tell such a mode from a mechanism; the geometry can. K is the sum
// of its elements' stiffnesses A_e^T K_e A_e (FeModel::element_stiffness), each K_e positive
// semidefinite with the element's rigid-body motions as its null space, so K u = 0 exactly
// when every element moves rigidly under u. The element deformation ratio r(u) (element_
// rigidity.hpp: the nodal displacements of each element, rotations times its length, less
// their projection on its rigid motions, summed, over the norm of u in the same unit) is the
// square root of an energy with unit stiffness, and does not carry K's h^-3 scale: on the
// lowest bending mode of a span L in elements of length h it is 0.71 (pi h / L)^2 (measured:
// 7.8e-9 at h = L / 30,000, 4.4e-9 at L / 40,000, falling as h^2, where the energy ratio to
// K's entries falls as h^4), while a mechanism's computed vector has r at the round-off of the
// projections and of the eigen-solve (a node nothing holds on that beam: 5.6e-14 and 2.7e-15
// at 30,000 elements, 9.4e-15 and 3.2e-15 at 40,000). kRigid = 1e-11 is 180 times the largest
// of those, and 0.71 (pi h / L)^2 stays above it to L / h = pi sqrt(0.71e11) = 840,000
// elements per half wave.
// The test, with geometry: the candidates are the modes whose exact rho is within the double
// floor (what the eigen-solve cannot resolve, so that its vectors may come as any mixture of
// them) or within the worst case of the entries' round-off, eps |phi|^T |K| |phi| (on a
// mechanism spread over many elements the root-sum-square rule underestimates it: a 150-bay
// pin-jointed truss with one bay open racks with rho = 1.7e-10, twice that estimate, while its
// r is 9.4e-14). Among them the least deformed directions are those of the generalized eigen-
// problem D c = mu N c (D, N the Gram matrices of the candidates' element deformations and
// scaled norms); the directions with mu < kRigid^2 are the mechanisms in their span. When there
// are some, the candidates are rotated (an orthogonal Q, which keeps phi^T M phi = I) so that
// the first ones span those directions. A candidate is then a mechanism when r <= kRigid (an
// element-rigid field has no energy in the elements' stiffness, whatever rho's round-off);
// every other candidate whose energy K's entries cannot resolve (|rho| <= entries), or that
// was rotated, takes lambda = rho (its exact Rayleigh quotient), and one with rho <= 0 is
// refused as unresolved, not as a mechanism.
// Without geometry (imported matrices), a mode with |rho| <= entries is a mechanism.
// A mechanism's mode as the eigen-solve returns it is not exact: a null vector of K plus a
// small part of the other modes, whose energy rho picks up (a node nothing holds on the
// 24,000-element beam: 3e-11 of the stiff modes, rho = 6.6e-16, where the entries' round-off on
// that vector, concentrated where K is zero, is 5e-21). Only a mechanism makes the sparse solve
// shift (sigma = -delta: K_ff has a zero pivot), and its Lanczos accepts theta = 1 / (lambda +
// delta) to 1e-12 relative, i.e. lambda to 1e-12 delta absolute: solve_floor = 1e-12 delta is
// a second floor on entries (0 on the unshifted solve, whose accuracy is relative to lambda).
// Where the double lambda is not positive but the exact rho is above the floor, lambda is the
// exact rho (the Rayleigh quotient of the same vector, without the cancellation).

#include "reduction/mechanism_check.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "fe/element_rigidity.hpp"
#include "linalg/exact_energy.hpp"

namespace flextrack::detail {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kRigid = 1e-11;  // the largest element deformation ratio of a mechanism (above)

struct Energy {
  double rho = 0;       // phi^T K phi, exact
  double entries = 0;   // its round-off from K's entries, root-sum-square (or the solve's floor)
  double worst = 0;     // the same, worst case: eps |phi|^T |K| |phi|
};

// Rotates the candidate columns of phi so that the first ones span the element-rigid
// directions of their span (those with D c = mu N c, mu < kRigid^2); false if there are none.
bool separateRigid(const FeModel& geometry, Eigen::MatrixXd& phi, const std::vector<int>& cand) {
  const int c = static_cast<int>(cand.size());
  Eigen::MatrixXd U(phi.rows(), c);
  for (int i = 0; i < c; ++i) U.col(i) = phi.col(cand[i]);
  const DeformationGram g = elementDeformationGram(geometry, U);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(g.deformation, g.norm);
  if (es.info() != Eigen::Success) return false;  // N singular: no candidate moves a node
  int k = 0;
  while (k < c && es.eigenvalues()(k) < kRigid * kRigid) ++k;
  if (k == 0) return false;
  // Q's first k columns span those of C (Householder QR of C's first k columns), the others
  // complete an orthonormal basis: phi Q stays M-orthonormal (phi^T M phi = I).
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(es.eigenvectors().leftCols(k));
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(c, c);
  const Eigen::MatrixXd rotated = U * Q;
  for (int i = 0; i < c; ++i) phi.col(cand[i]) = rotated.col(i);
  return true;
}

[[noreturn]] void throwUnresolved(int j, const Energy& e, double ratio) {
  std::ostringstream os;
  os.precision(3);
  os << "mode " << j + 1 << " deforms the elements (element deformation ratio " << ratio << ", a mechanism's is below "
     << kRigid << "), but its strain energy phi^T K phi = " << e.rho << ", evaluated exactly, is within the round-off of "
     << "K's entries (" << e.entries << ") and not positive: no mechanism, but K in double precision does not resolve "
     << "this mode (a mesh too fine: that round-off grows as elements^3.5 on a beam; coarsen the mesh)";
  throw std::invalid_argument(os.str());
}

}  // namespace

int classifyZeroEnergy(const SpMat& K, const FeModel* geometry, Eigen::MatrixXd& phi, int first,
                       Eigen::VectorXd& lambda, Eigen::VectorXd& floor, double solve_floor) {
  int w = 1;
  for (int c = 0; c < K.outerSize(); ++c) w = std::max(w, static_cast<int>(K.col(c).nonZeros()));
  const SpMat absK = K.cwiseAbs();
  const int m = static_cast<int>(lambda.size());
  floor = Eigen::VectorXd::Zero(m);
  std::vector<Energy> energy(m);
  auto measure = [&](int j) {
    const Eigen::VectorXd p = phi.col(j);
    energy[j].rho = exactEnergy(K, p);
    const Eigen::VectorXd Kp = absK * p.cwiseAbs();
    energy[j].entries = std::max(kEps * p.cwiseProduct(Kp).norm(), solve_floor);
    energy[j].worst = std::max(kEps * p.cwiseAbs().dot(Kp), solve_floor);
    floor(j) = w * energy[j].entries;
  };
  std::vector<int> cand;  // with geometry: the modes whose energy the double floor hides
  for (int j = first; j < m; ++j) {
    measure(j);
    if (geometry && std::abs(energy[j].rho) <= std::max(floor(j), energy[j].worst)) cand.push_back(j);
  }
  const bool rotated = geometry && !cand.empty() && separateRigid(*geometry, phi, cand);
  std::vector<char> is_cand(m, 0);
  for (int j : cand) {
    is_cand[j] = 1;
    if (rotated) measure(j);
  }
  int count = 0;
  for (int j = first; j < m; ++j) {
    const Energy& e = energy[j];
    // (A candidate's bound is the worst case: on a mechanism spread over many elements, a
    // truss bay racking, the root-sum-square rule underestimates the entries' round-off.)
    if (e.rho < -(is_cand[j] ? std::max(e.entries, e.worst) : e.entries))
      throw std::invalid_argument("stiffness: mode energy phi^T K phi = " + std::to_string(e.rho) +
                                  " < 0 (eigenvalue " + std::to_string(lambda(j)) +
                                  "), expected K positive semidefinite");
    const bool unresolved = std::abs(e.rho) <= e.entries;
    if (is_cand[j]) {
      const double ratio = elementDeformationRatio(*geometry, phi.col(j));
      if (ratio <= kRigid) {
        lambda(j) = 0;
        ++count;
      } else if (unresolved || rotated) {
        if (!(e.rho > 0)) throwUnresolved(j, e, ratio);
        lambda(j) = e.rho;
      } else if (lambda(j) <= 0) {
        lambda(j) = e.rho;
      }
    } else if (unresolved && !geometry) {
      lambda(j) = 0;
      ++count;
    } else if (lambda(j) <= 0) {
      lambda(j) = e.rho;
    }
  }
  return count;
}

}  // namespace flextrack::detail
