#include "flextrack/reduction/modal.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <cstring>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "linalg/block_lanczos.hpp"
#include "reduction/mechanism_check.hpp"
#include "flextrack/common/progress.hpp"
#include "flextrack/fe/rigid_body.hpp"
#include "flextrack/linalg/sparse_cholesky.hpp"

namespace flextrack {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// Rayleigh-Ritz in the span of `basis`: M-orthonormal Ritz vectors sorted by eigenvalue (cleans
// up Spectra's output: close eigenvalues need not come M-orthogonal).
void rayleighRitz(const SpMat& K, const SpMat& M, const Eigen::MatrixXd& basis, Eigen::VectorXd& lambda,
                  Eigen::MatrixXd& phi) {
  // basis^T K basis and basis^T M basis by blocks of 16 columns: one pass over K and M per
  // block (sparseTimesBlock) instead of one per column, and an n x 16 temporary instead of n x m.
  const Eigen::Index m = basis.cols(), n = basis.rows(), chunk = 16;
  Eigen::MatrixXd Kr(m, m), Mr(m, m), tmp(n, std::min(chunk, m));
  for (Eigen::Index j = 0; j < m; j += chunk) {
    const Eigen::Index c = std::min(chunk, m - j);
    sparseTimesBlock(K, basis.middleCols(j, c), tmp.leftCols(c));
    Kr.middleCols(j, c).noalias() = basis.transpose() * tmp.leftCols(c);
    sparseTimesBlock(M, basis.middleCols(j, c), tmp.leftCols(c));
    Mr.middleCols(j, c).noalias() = basis.transpose() * tmp.leftCols(c);
  }
  tmp.resize(0, 0);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Kr + Kr.transpose()),
                                                               0.5 * (Mr + Mr.transpose()));
  if (es.info() != Eigen::Success) throw std::runtime_error("modal reduction: Rayleigh-Ritz step failed");
  lambda = es.eigenvalues();
  phi.resize(n, m);
  phi.noalias() = basis * es.eigenvectors();  // Mr-normalised -> phi^T M phi = I; no n x m temporary
}

// Dense solve of the nf lowest flexible modes on V, an orthonormal basis of the Euclidean
// complement of M Z (x = V y is M-orthogonal to the rigid modes Z).
// K M-solve: eigenvalue errors are about eps * lambda_max, so when lambda_max / lambda_1
// exceeds ~1e12 (a 5 mm element next to 4 m ones: tiny rotary masses on huge stiffnesses)
// the lowest modes are lost in round-off. When V^T K V is positive definite (no mechanism)
// solve M x = nu K x instead (nu = 1/lambda): its errors are eps * nu_max = eps / lambda_1,
// so the lowest modes keep full accuracy.
void denseFlexible(const SpMat& K, const SpMat& M, const Eigen::MatrixXd& MZ, int nf, Eigen::VectorXd& lambda,
                   Eigen::MatrixXd& phi) {
  const int n = static_cast<int>(K.rows()), r = static_cast<int>(MZ.cols());
  Eigen::MatrixXd V;
  if (r > 0) {
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(MZ);
    V = (qr.householderQ() * Eigen::MatrixXd::Identity(n, n)).rightCols(n - r);
  } else {
    V = Eigen::MatrixXd::Identity(n, n);
  }
  Eigen::MatrixXd Kv = V.transpose() * (K * V), Mv = V.transpose() * (M * V);
  Kv = 0.5 * (Kv + Kv.transpose()).eval();
  Mv = 0.5 * (Mv + Mv.transpose()).eval();
  const int nv = n - r;
  const Eigen::LLT<Eigen::MatrixXd> llt(Kv);
  if (llt.info() == Eigen::Success) {
    // Kv = L L^T, C = L^-1 Mv L^-T, C y = nu y, x = L^-T y (x^T Kv x = 1, x^T Mv x = nu).
    Eigen::MatrixXd C = llt.matrixL().solve(Mv);
    C = llt.matrixL().solve(C.transpose()).eval();
    C = 0.5 * (C + C.transpose()).eval();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C);  // nu ascending
    // Only the nf largest nu are used; the smallest (the stiffest modes) may come out at
    // round-off, eps * nu_max, even slightly negative: that is expected and harmless.
    if (es.info() == Eigen::Success && es.eigenvalues()(nv - nf) > 0) {
      lambda.resize(nf);
      phi.resize(n, nf);
      for (int j = 0; j < nf; ++j) {
        const double nu = es.eigenvalues()(nv - 1 - j);  // largest nu = lowest lambda
        lambda(j) = 1.0 / nu;
        // phi = x / sqrt(nu): phi^T M phi = 1
        phi.col(j) = V * (llt.matrixU().solve(es.eigenvectors().col(nv - 1 - j)) / std::sqrt(nu));
      }
      return;
    }
  }
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kv, Mv);
  if (es.info() != Eigen::Success)
    throw std::runtime_error("modal reduction: dense eigen-solve failed (is M positive definite?)");
  lambda = es.eigenvalues().head(nf);
  phi = V * es.eigenvectors().leftCols(nf);
}

// Spectra operator y = P (K - sigma M)_ff^-1 P^T x on the M-orthogonal complement of the
// rigid modes Z (Z^T M Z = I; P = I - Z Z^T M): x is Euclidean-projected off M Z (so that
// K y = x is consistent), the system is solved on the DOFs not `held` (held ones stay 0) and
// the result is M-projected off Z. With sigma = 0 and the r held DOFs chosen so that Z is
// nonsingular on them, the solution is K's exact inverse on the complement (any solution
// of K y = x plus a rigid motion that zeroes the held DOFs): eigenvalues 1 / lambda of the
// flexible modes, 0 for the rigid ones. With no DOF held and sigma < 0 it is the shifted
// inverse, 1 / (lambda - sigma), deflated.
// The factorisation is a sparse Cholesky (sparse_cholesky.hpp: CHOLMOD supernodal, or Eigen's
// SimplicialLLT) of the lower triangle of (K - sigma M)_ff, so it is also the positive-
// definiteness test: a failed factorize() means K_ff has a zero or negative pivot (a
// mechanism, or K not positive semidefinite), which the caller handles.
class DeflatedShiftInvert {
 public:
  using Scalar = double;
  DeflatedShiftInvert(const SpMat& K, const SpMat& M, const Eigen::MatrixXd& Z, const Eigen::MatrixXd& MZ,
                      const std::vector<int>& held)
      : K_(K), M_(M), Z_(Z), MZ_(MZ), row_(K.rows(), 0) {
    for (int d : held) row_[d] = -1;
    for (int i = 0, k = 0; i < static_cast<int>(row_.size()); ++i)
      if (row_[i] >= 0) row_[i] = k++;
    nf_ = static_cast<int>(K.rows() - held.size());
    b_.resize(nf_);
    xp_.resize(K.rows());
  }
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.rows(); }
  bool ok() const { return chol_.ok(); }
  /// The DOF at which the Cholesky found a non-positive pivot, or -1 (unknown or none).
  int failedDof() const {
    const long c = chol_.failedColumn();
    if (c < 0) return -1;
    for (int i = 0; i < static_cast<int>(row_.size()); ++i)
      if (row_[i] == c) return i;
    return -1;
  }
  long solves() const { return solves_; }
  void set_shift(double sigma) {
    if (chol_.ok() && sigma == sigma_) return;  // factorised already (Spectra calls this again)
    sigma_ = sigma;
    progressPhase("factorising K" + std::string(sigma != 0 ? " - sigma M" : "_ff") + " (" + std::to_string(nf_) +
                  " DOFs, " + SparseCholesky::backend() + ")");
    const SpMat A = lowerCombination(K_, 1.0, M_, -sigma, row_);  // freed once factorised
    chol_.factorize(A);
    if (chol_.ok())
      progressPhase("Lanczos (factor " + formatBytes(12.0 * static_cast<double>(chol_.factorNonZeros())) + ")");
  }
  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Map<const Eigen::VectorXd> x(x_in, K_.rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, K_.rows());
    xp_.noalias() = x - MZ_ * (Z_.transpose() * x);
    for (int i = 0; i < static_cast<int>(row_.size()); ++i)
      if (row_[i] >= 0) b_(row_[i]) = xp_(i);
    chol_.solveInPlace(b_);
    for (int i = 0; i < static_cast<int>(row_.size()); ++i) y(i) = row_[i] >= 0 ? b_(row_[i]) : 0.0;
    y -= Z_ * (MZ_.transpose() * y);
    ++solves_;
    progressTick([this] { return "Lanczos, " + std::to_string(solves_) + " solves"; });
  }
  /// The same operator on a block: Y = P (K - sigma M)_ff^-1 P^T X for X = M V (n x p,
  /// overwritten), with one block solve through the factor.
  void applyBlock(Eigen::MatrixXd& X, Eigen::MatrixXd& Y) const {
    const Eigen::Index n = K_.rows(), p = X.cols();
    if (Z_.cols() > 0) X -= MZ_ * (Z_.transpose() * X);
    B_.resize(nf_, p);
    for (Eigen::Index k = 0; k < p; ++k)
      for (int i = 0; i < static_cast<int>(row_.size()); ++i)
        if (row_[i] >= 0) B_(row_[i], k) = X(i, k);
    chol_.solveBlockInPlace(B_);
    Y.resize(n, p);
    for (Eigen::Index k = 0; k < p; ++k)
      for (int i = 0; i < static_cast<int>(row_.size()); ++i) Y(i, k) = row_[i] >= 0 ? B_(row_[i], k) : 0.0;
    if (Z_.cols() > 0) Y -= Z_ * (MZ_.transpose() * Y);
    solves_ += p;
    progressTick([this] { return "block Lanczos, " + std::to_string(solves_) + " solves"; });
  }

 private:
  const SpMat& K_;
  const SpMat& M_;
  const Eigen::MatrixXd& Z_;
  const Eigen::MatrixXd& MZ_;
  std::vector<int> row_;  // row of each DOF in the factorised block, -1 if held
  int nf_ = 0;
  mutable Eigen::VectorXd b_, xp_;
  mutable Eigen::MatrixXd B_;
  mutable long solves_ = 0;
  double sigma_ = 0;
  SparseCholesky chol_;
};

enum class SolveStatus { Converged, NotPositiveDefinite, Failed };

// The nf Ritz vectors of the block Lanczos on the factorised operator, or an empty matrix if it
// did not converge. Same convergence test and tolerance as the Spectra call (spectraVectors):
// a Ritz pair of the shift-invert operator is accepted when ||Op y - theta y||_M <= 1e-12
// theta. For a symmetric operator the Ritz value is then within that residual of an eigenvalue
// (relative 1e-12 on theta = 1 / (lambda - sigma), so on lambda too), and within residual^2 /
// gap when the gap to the rest of the spectrum is larger; the final Rayleigh-Ritz on K and M
// recomputes lambda from the vectors anyway.
Eigen::MatrixXd blockVectors(const DeflatedShiftInvert& op, const SpMat& M, const Eigen::MatrixXd& start, int nf,
                             int ncv, double sigma) {
  BlockLanczosResult br = blockLanczos(
      M, [&op](Eigen::MatrixXd& X, Eigen::MatrixXd& Y) { op.applyBlock(X, Y); }, start, nf, ncv, 1e-12, 50);
  std::ostringstream os;
  os.precision(2);
  os << "block Lanczos (p = " << start.cols() << "): " << br.solves << " solves in " << br.block_solves
     << " blocks, " << br.restarts << " restarts, max Ritz residual " << br.max_residual << "; peak RSS "
     << formatBytes(peakRssBytes());
  lastSparseSolve() =
      SparseSolveInfo{br.converged, br.solves, br.restarts, (br.theta.array().inverse() + sigma).matrix()};
  if (!br.converged) {
    progressPhase(os.str() + ": not converged, Spectra's Lanczos instead");
    return Eigen::MatrixXd();
  }
  progressPhase("Rayleigh-Ritz (" + os.str() + ")");
  return std::move(br.vectors);  // no copy of n x nf
}

// Spectra's single-vector shift-invert Lanczos on the factorised operator (its set_shift keeps
// the factor: same sigma). false if it failed.
bool spectraVectors(DeflatedShiftInvert& op, const SpMat& M, const Eigen::VectorXd& v0, int nf, int ncv, double sigma,
                    Eigen::MatrixXd& vecs) {
  Spectra::SparseSymMatProd<double> bop(M);
  Spectra::SymGEigsShiftSolver<DeflatedShiftInvert, Spectra::SparseSymMatProd<double>, Spectra::GEigsMode::ShiftInvert>
      geigs(op, bop, nf, ncv, sigma);
  try {
    geigs.init(v0.data());
    geigs.compute(Spectra::SortRule::LargestMagn, 2000, 1e-12);
  } catch (const std::exception&) {
    return false;
  }
  if (geigs.info() != Spectra::CompInfo::Successful) return false;
  vecs = geigs.eigenvectors();
  Eigen::VectorXd ritz = geigs.eigenvalues();  // lambda = 1 / theta + sigma, descending theta
  std::sort(ritz.data(), ritz.data() + ritz.size());
  lastSparseSolve() = SparseSolveInfo{false, op.solves(), 0, ritz};
  progressPhase("Rayleigh-Ritz (" + std::to_string(op.solves()) + " solves)");
  return true;
}

// r DOFs on which the r rigid modes Z are best conditioned (column-pivoted QR of Z^T): K
// restricted to the others is positive definite unless there is a mechanism.
std::vector<int> heldDofs(const Eigen::MatrixXd& Z) {
  std::vector<int> held;
  const int r = static_cast<int>(Z.cols());
  if (r > 0) {
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Z.transpose());
    for (int j = 0; j < r; ++j) held.push_back(qr.colsPermutation().indices()(j));
  }
  return held;
}

// The shift delta for a K_ff with a non-positive pivot (a DOF nothing holds, a mechanism):
// sigma = -delta with K + delta M positive definite in floating point. The rigid modes are
// deflated, so delta only has to dominate the round-off of K in the zero-energy directions,
// about w eps max(K_ii) per unit of max(M_ii); 1e3 above that. (Only a refused model takes
// this path: convergence may be slower when delta is above the lowest flexible eigenvalues.)
double mechanismShift(const SpMat& K, const SpMat& M) {
  const int n = static_cast<int>(K.rows());
  double kmax = 0, mmax = 0;
  for (int i = 0; i < n; ++i) {
    kmax = std::max(kmax, std::abs(K.coeff(i, i)));
    mmax = std::max(mmax, std::abs(M.coeff(i, i)));
  }
  return 1e3 * 64 * kEps * (mmax > 0 ? kmax / mmax : 1.0);
}

// The Cholesky of K + delta M itself is the test: an eigenvalue of K x = lambda M x below
// -delta (well beyond round-off), so K is not positive semidefinite.
[[noreturn]] void throwNotSemidefinite(double delta, int bad_dof) {
  std::ostringstream os;
  os << "stiffness: K + delta M (delta = " << delta << ") is not positive definite: its Cholesky factorisation ("
     << SparseCholesky::backend() << ") found a non-positive pivot"
     << (bad_dof >= 0 ? " at DOF " + std::to_string(bad_dof) : std::string())
     << "; expected K positive semidefinite";
  throw std::invalid_argument(os.str());
}

// Sparse solve of the nf lowest flexible modes (block shift-and-invert Lanczos, Spectra's as the
// fallback; deflated).
// spread: |lambda - the Lanczos Ritz values| (Modes::lambda_spread), empty if the solver gave none.
void sparseFlexible(const SpMat& K, const SpMat& M, const Eigen::MatrixXd& Z, const Eigen::MatrixXd& MZ, int nf,
                    Eigen::VectorXd& lambda, Eigen::MatrixXd& phi, Eigen::VectorXd& spread, double& shift) {
  const int n = static_cast<int>(K.rows()), r = static_cast<int>(Z.cols());
  const std::vector<int> held = heldDofs(Z);
  const int ncv = std::min(n - r, std::max(2 * nf + 1, nf + 20));
  // Start vector: fixed pseudo-random (repeatable), M-projected off the rigid modes.
  Eigen::VectorXd v0(n);
  for (int i = 0; i < n; ++i) v0(i) = std::sin(1.0 + 12.9898 * i) + 0.1;
  v0 -= Z * (MZ.transpose() * v0);
  int bad_dof = -1;
  // The block method (block_lanczos.hpp) unless FLEXTRACK_EIGENSOLVER=spectra; its basis holds
  // as many vectors as Spectra's (about 2 nf), so the peak memory is the same; the block size p
  // is FLEXTRACK_LANCZOS_BLOCK (default 4). Should it fail (a rank-deficient block, no
  // convergence), Spectra's single-vector Lanczos runs on the same factorisation.
  const int p = lanczosBlockSize();
  const int ncv_block = std::min(n - r, std::max(nf + 3 * p, 2 * nf + p));
  const bool use_block = eigenMethod() == EigenMethod::Block && ncv_block >= nf + 2 * p;
  Eigen::MatrixXd start;
  if (use_block) {
    start = startBlock(n, p);
    start.col(0) = v0;  // Spectra's start vector first
    start -= Z * (MZ.transpose() * start);
  }
  auto solve = [&](const std::vector<int>& hold, double sigma) -> SolveStatus {
    Eigen::MatrixXd vecs;
    {
      // Scoped: the factor and the Lanczos basis (n x ncv) are freed before Rayleigh-Ritz.
      DeflatedShiftInvert op(K, M, Z, MZ, hold);
      op.set_shift(sigma);
      if (!op.ok()) {
        bad_dof = op.failedDof();
        return SolveStatus::NotPositiveDefinite;
      }
      if (use_block) vecs = blockVectors(op, M, start, nf, ncv_block, sigma);
      if (vecs.size() == 0 && !spectraVectors(op, M, v0, nf, ncv, sigma, vecs)) return SolveStatus::Failed;
    }
    if (!vecs.allFinite()) return SolveStatus::Failed;
    if (r > 0) vecs -= Z * (MZ.transpose() * vecs);  // (with r = 0 the product is an n x nf temporary of zeros)
    rayleighRitz(K, M, vecs, lambda, phi);
    // Both ascending: the Rayleigh-Ritz step rotates the vectors within their span only.
    const Eigen::VectorXd& ritz = lastSparseSolve().ritz_lambda;
    if (ritz.size() == lambda.size()) spread = (lambda - ritz).cwiseAbs();
    else spread.resize(0);
    return lambda.allFinite() ? SolveStatus::Converged : SolveStatus::Failed;
  };
  shift = 0;
  const SolveStatus held_status = solve(held, 0.0);
  if (held_status == SolveStatus::Converged) return;
  // A non-positive pivot of K_ff (a DOF nothing holds, a mechanism): shift instead.
  const double delta = mechanismShift(K, M);
  shift = delta;
  const SolveStatus shifted_status = solve({}, -delta);
  if (shifted_status == SolveStatus::Converged) return;
  if (shifted_status == SolveStatus::NotPositiveDefinite) throwNotSemidefinite(delta, bad_dof);
  throw std::runtime_error("modal reduction: Spectra shift-invert Lanczos did not converge for " + std::to_string(nf) +
                           " flexible modes of a " + std::to_string(n) + "-DOF model");
}

}  // namespace

Modes lowestModes(const SpMat& K, const SpMat& M, int m, const Eigen::Ref<const Eigen::MatrixXd>& rigid,
                  const FeModel* geometry) {
  const int n = static_cast<int>(K.rows());
  if (K.cols() != n || M.rows() != n || M.cols() != n)
    throw std::invalid_argument("lowestModes: K is " + std::to_string(K.rows()) + "x" + std::to_string(K.cols()) +
                                " and M is " + std::to_string(M.rows()) + "x" + std::to_string(M.cols()) +
                                ", expected two square matrices of one size");
  if (m < 1 || m > n)
    throw std::invalid_argument("modes: found " + std::to_string(m) + ", expected 1 <= modes <= " +
                                std::to_string(n) + " (the number of free DOFs)");
  if (rigid.rows() != n || rigid.cols() > n)
    throw std::invalid_argument("lowestModes: rigid-body basis is " + std::to_string(rigid.rows()) + "x" +
                                std::to_string(rigid.cols()) + ", expected " + std::to_string(n) + " rows");
  // Rigid modes, M-orthonormal: Z = rigid L^-T with L L^T = rigid^T M rigid.
  Eigen::MatrixXd Z = rigid;
  const int r = static_cast<int>(Z.cols());
  if (r > 0) {
    const Eigen::MatrixXd G = Z.transpose() * (M * Z);
    const Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (G + G.transpose()));
    if (llt.info() != Eigen::Success)
      throw std::invalid_argument("lowestModes: the rigid-body basis is rank deficient, expected independent columns");
    Z = llt.matrixU().solve<Eigen::OnTheRight>(Z);  // Z U^-1 = Z L^-T
  }
  const Eigen::MatrixXd MZ = M * Z;
  Modes out;
  const int nf = std::max(0, std::min(m - r, n - r));
  Eigen::VectorXd lf, spread;
  Eigen::MatrixXd pf;
  double shift = 0;  // the sparse solve's -sigma (0 unless a mechanism made it shift)
  if (nf > 0) {
    if (n <= 600 || 3 * m > n) denseFlexible(K, M, MZ, nf, lf, pf);
    else sparseFlexible(K, M, Z, MZ, nf, lf, pf, spread, shift);
  }
  out.rigid = std::min(m, r);
  out.lambda = Eigen::VectorXd::Zero(out.rigid + nf);
  out.lambda.tail(nf) = lf;
  if (nf > 0 && spread.size() == nf) {
    out.lambda_spread = Eigen::VectorXd::Zero(out.rigid + nf);
    out.lambda_spread.tail(nf) = spread;
  }
  if (out.rigid == 0) {
    out.phi.swap(pf);  // no copy of an n x m matrix (gigabytes at 1e6 DOFs)
  } else {
    out.phi.resize(n, out.rigid + nf);
    out.phi.leftCols(out.rigid) = Z.leftCols(out.rigid);
    // Only rigid modes asked (m <= r): no flexible block, and pf is empty (0 x 0, not n x 0).
    if (nf > 0) out.phi.rightCols(nf) = pf;
    pf.resize(0, 0);
  }
  if (geometry && (!geometry->element_stiffness || geometry->numDofs() != n)) geometry = nullptr;
  out.zero_energy =
      detail::classifyZeroEnergy(K, geometry, out.phi, out.rigid, out.lambda, out.lambda_roundoff, 1e-12 * shift);
  // Zeroed modes first (stable: the rigid ones keep their place).
  std::vector<int> order(out.lambda.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return out.lambda(a) < out.lambda(b); });
  if (!std::is_sorted(order.begin(), order.end())) {  // only with zero-energy modes
    const Eigen::VectorXd l = out.lambda, f = out.lambda_spread, fl = out.lambda_roundoff;
    const Eigen::MatrixXd p = out.phi;
    for (int j = 0; j < static_cast<int>(order.size()); ++j) {
      out.lambda(j) = l(order[j]);
      out.lambda_roundoff(j) = fl(order[j]);
      if (f.size() > 0) out.lambda_spread(j) = f(order[j]);
      out.phi.col(j) = p.col(order[j]);
    }
  }
  out.rigid_source = "given (" + std::to_string(r) + " rigid-body modes)";
  return out;
}

Modes lowestModes(const FeModel& model, int m) {
  const RigidBodyModes rb = rigidBodyModes(model);
  Modes out = lowestModes(model.K, model.M, m, rb.basis, &model);
  out.rigid_source = "from the geometry: " + rb.summary();
  return out;
}

std::uint64_t matrixFingerprint(const SpMat& K, const SpMat& M) {
  // splitmix64's finaliser over every 64-bit word (sizes, outer and inner indices, values):
  // a changed entry, pattern or size changes the result except with probability ~2^-64.
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  auto mix = [&h](std::uint64_t x) {
    h ^= x + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    h ^= h >> 30;
    h *= 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 27;
    h *= 0x94d049bb133111ebULL;
    h ^= h >> 31;
  };
  for (const SpMat* A : {&K, &M}) {
    // Compressed, so that the arrays are the matrix and nothing else. Readers and generators
    // give compressed matrices: only an uncompressed one is copied (K alone is about 500 MB at
    // 1e6 DOFs, and the build fingerprints the structure once more).
    SpMat copy;
    if (!A->isCompressed()) {
      copy = *A;
      copy.makeCompressed();
    }
    const SpMat& c = A->isCompressed() ? *A : copy;
    mix(static_cast<std::uint64_t>(c.rows()));
    mix(static_cast<std::uint64_t>(c.cols()));
    mix(static_cast<std::uint64_t>(c.nonZeros()));
    for (Eigen::Index j = 0; j <= c.outerSize(); ++j) mix(static_cast<std::uint64_t>(c.outerIndexPtr()[j]));
    for (Eigen::Index k = 0; k < c.nonZeros(); ++k) {
      std::uint64_t bits;
      std::memcpy(&bits, c.valuePtr() + k, sizeof bits);
      mix(bits ^ (static_cast<std::uint64_t>(c.innerIndexPtr()[k]) << 1));
    }
  }
  return h;
}

Modes leadingModes(const Modes& modes, int m) {
  const int have = static_cast<int>(modes.lambda.size());
  if (m < 1 || m > have)
    throw std::invalid_argument("leadingModes: " + std::to_string(m) + " modes asked of " + std::to_string(have));
  Modes out;
  out.lambda = modes.lambda.head(m);
  out.phi = modes.phi.leftCols(m);
  out.rigid = std::min(modes.rigid, m);
  out.zero_energy = std::min(modes.zero_energy, m - out.rigid);
  if (modes.lambda_spread.size() == have) out.lambda_spread = modes.lambda_spread.head(m);
  if (modes.lambda_roundoff.size() == have) out.lambda_roundoff = modes.lambda_roundoff.head(m);
  out.rigid_source = modes.rigid_source;
  return out;
}

VehicleReduction reduceVehicle(const FeModel& vehicle, const std::vector<int>& b, int m2) {
  const int n2 = vehicle.numDofs();
  VehicleReduction red;
  red.b = b;
  std::vector<char> is_b(n2, 0);
  for (int d : b) {
    if (d == -1) continue;  // a free contact coordinate: a zero column (the DOF stays internal)
    if (d < 0 || d >= n2) throw std::invalid_argument("vehicle: contact DOF " + std::to_string(d) + " out of range");
    if (is_b[d]) throw std::invalid_argument("vehicle: contact DOF " + std::to_string(d) + " listed twice (two wheels on one node?)");
    is_b[d] = 1;
  }
  for (int d = 0; d < n2; ++d)
    if (!is_b[d]) red.i.push_back(d);
  const int ni = static_cast<int>(red.i.size());
  const int nc = static_cast<int>(b.size());
  if (m2 < 0 || m2 > ni)
    throw std::invalid_argument("vehicle.modes: found " + std::to_string(m2) + ", expected 0 <= modes <= " +
                                std::to_string(ni) + " (the vehicle's internal DOFs)");
  red.phiTilde2 = Eigen::MatrixXd::Zero(n2, nc);
  red.phi2n = Eigen::MatrixXd::Zero(n2, m2);
  for (int c = 0; c < nc; ++c)
    if (b[c] >= 0) red.phiTilde2(b[c], c) = 1.0;
  if (ni == 0) {
    red.phi2ib.resize(0, nc);
    red.phi2ii.resize(0, 0);
    red.lambda2.resize(0);
    return red;
  }
  // Partitions (Eqs. 26-27). Dense: the internal part of a vehicle model is small; a large
  // vehicle would use a sparse LDLT here (precompute only, not per step).
  const Eigen::MatrixXd K = Eigen::MatrixXd(vehicle.K);
  const Eigen::MatrixXd M = Eigen::MatrixXd(vehicle.M);
  Eigen::MatrixXd Kii(ni, ni), Kib(ni, nc), Mii(ni, ni);
  for (int r = 0; r < ni; ++r) {
    for (int c = 0; c < ni; ++c) {
      Kii(r, c) = K(red.i[r], red.i[c]);
      Mii(r, c) = M(red.i[r], red.i[c]);
    }
    for (int c = 0; c < nc; ++c) Kib(r, c) = b[c] >= 0 ? K(red.i[r], b[c]) : 0.0;  // free: phi2ib column 0
  }
  Eigen::LDLT<Eigen::MatrixXd> ldlt(Kii);
  const double kscale = Kii.diagonal().cwiseAbs().maxCoeff();
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().cwiseAbs().minCoeff() > 1e-12 * kscale)) {
    throw std::invalid_argument(
        "vehicle: K_2ii (stiffness of the internal DOFs with the contact DOFs held) is singular, expected the "
        "vehicle to be restrained when its wheels are held (Eq. 25); a mechanism or an unconnected mass?");
  }
  red.phi2ib = -ldlt.solve(Kib);  // Eq. (25)
  if (m2 > 0) {
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kii, Mii);  // Eq. (24)
    if (es.info() != Eigen::Success)
      throw std::invalid_argument("vehicle: fixed-interface eigen-solve failed, expected M_2ii positive definite");
    red.lambda2 = es.eigenvalues().head(m2);
    red.phi2ii = es.eigenvectors().leftCols(m2);
  } else {
    red.lambda2.resize(0);
    red.phi2ii.resize(ni, 0);
  }
  // (m2 = 0: phi2n has no columns and no storage; Eigen's row() of it forms an offset from a
  // null pointer, which UBSan reports: skip it.)
  for (int r = 0; r < ni; ++r) {
    red.phiTilde2.row(red.i[r]) = red.phi2ib.row(r);
    if (m2 > 0) red.phi2n.row(red.i[r]) = red.phi2ii.row(r);
  }
  return red;
}

}  // namespace flextrack
