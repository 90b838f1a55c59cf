#include "linalg/block_lanczos.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace flextrack {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// W <- W R^-1 with W^T M W = I (MW <- M W likewise), by Cholesky QR twice in the M inner
// product (the second pass restores orthonormality to round-off when W is moderately
// ill-conditioned; "CholeskyQR2", Fukaya et al. 2014). R accumulates the two factors, so that
// W_in = W_out R. False when the Gram matrix is not numerically positive definite or the result
// is not M-orthonormal to 1e-10 (a rank-deficient block: the caller falls back).
bool mOrthonormalize(const SpMat& M, Eigen::MatrixXd& W, Eigen::MatrixXd& MW, Eigen::MatrixXd& R) {
  const Eigen::Index p = W.cols();
  sparseTimesBlock(M, W, MW);
  R = Eigen::MatrixXd::Identity(p, p);
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::MatrixXd G = W.transpose() * MW;
    G = 0.5 * (G + G.transpose()).eval();
    const Eigen::LLT<Eigen::MatrixXd> llt(G);
    if (llt.info() != Eigen::Success) return false;
    const Eigen::MatrixXd U = llt.matrixU();
    if (!(U.diagonal().minCoeff() > 0)) return false;
    U.triangularView<Eigen::Upper>().solveInPlace<Eigen::OnTheRight>(W);
    U.triangularView<Eigen::Upper>().solveInPlace<Eigen::OnTheRight>(MW);
    R = (U * R).eval();
  }
  // Orthonormality check: 1e-10 is far above what CholeskyQR2 leaves on a block of condition
  // < 1e8 (O(n eps) ~ 1e-10 only at n ~ 1e6 with the worst-case constant) and far below what a
  // rank-deficient block gives (O(1)).
  const Eigen::MatrixXd G = W.transpose() * MW - Eigen::MatrixXd::Identity(p, p);
  return G.cwiseAbs().maxCoeff() <= 1e-10;
}

// Q.leftCols(kk) <- Q.leftCols(k) * S (k x kk, kk <= k) in place, by chunks of rows (no n x kk
// temporary: at 1e6 DOFs that would be 0.4 GB more at the peak).
void multiplyInPlace(Eigen::MatrixXd& Q, Eigen::Index k, const Eigen::MatrixXd& S) {
  const Eigen::Index n = Q.rows(), kk = S.cols(), chunk = 4096;
  Eigen::MatrixXd tmp(chunk, kk);
  for (Eigen::Index r0 = 0; r0 < n; r0 += chunk) {
    const Eigen::Index rows = std::min(chunk, n - r0);
    tmp.topRows(rows).noalias() = Q.block(r0, 0, rows, k) * S;
    Q.block(r0, 0, rows, kk) = tmp.topRows(rows);
  }
}

// Full re-orthogonalisation of the new block W = Op Q_cur against the basis Q (columns [0, k)),
// block classical Gram-Schmidt twice ("twice is enough": the second pass removes what round-off
// left of the first). The coefficients H (k x p) fill T's column block cur and its transpose.
// @return ||H||_F = ||Op Q_cur||_F.
double orthogonalizeAgainstBasis(const SpMat& M, const Eigen::MatrixXd& Q, int k, int cur, Eigen::MatrixXd& W,
                                 Eigen::MatrixXd& MW, Eigen::MatrixXd& T) {
  const Eigen::Index p = W.cols();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(k, p);
  for (int pass = 0; pass < 2; ++pass) {
    sparseTimesBlock(M, W, MW);
    const Eigen::MatrixXd h = Q.leftCols(k).transpose() * MW;
    W.noalias() -= Q.leftCols(k) * h;
    H += h;
  }
  T.block(0, cur, k, p) = H;
  T.block(cur, 0, p, k) = H.transpose();
  const Eigen::MatrixXd Hcc = H.middleRows(cur, p);
  T.block(cur, cur, p, p) = 0.5 * (Hcc + Hcc.transpose());
  return H.norm();
}

// The Ritz values theta (ascending: the wanted ones, largest, last) and vectors S of T's leading
// k x k block, and whether the nev largest have converged. Ritz pair (theta_i, Q s_i):
// Op Q s_i - theta_i Q s_i = Q_next R s_i(cur block), whose M-norm is ||R s_i(cur block)||_2
// (Q_next M-orthonormal). Converged as in Spectra (SymEigsBase): residual <= tol *
// max(eps^(2/3), |theta|).
struct RitzCheck {
  bool solved = false;     ///< the eigen-solve of T succeeded
  bool converged = false;  ///< all nev wanted pairs converged
  double worst = 0;        ///< largest relative residual of the wanted pairs
};
RitzCheck ritzPairs(const Eigen::MatrixXd& T, int k, int cur, const Eigen::MatrixXd& R, int nev, double tol,
                    Eigen::VectorXd& theta, Eigen::MatrixXd& S) {
  RitzCheck out;
  const Eigen::Index p = R.rows();
  const double eps23 = std::pow(kEps, 2.0 / 3.0);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(T.topLeftCorner(k, k));
  if (es.info() != Eigen::Success) return out;
  out.solved = true;
  theta = es.eigenvalues();
  S = es.eigenvectors();
  bool all = true;
  for (int j = 0; j < nev; ++j) {
    const Eigen::Index i = k - 1 - j;
    const double r = (R * S.block(cur, i, p, 1)).norm();
    const double scale = std::max(eps23, std::abs(theta(i)));
    out.worst = std::max(out.worst, r / scale);
    if (!(r <= tol * scale)) all = false;
  }
  out.converged = all;
  return out;
}

// Thick restart (Wu & Simon 2000, in block form): keep the kk best Ritz vectors, whose T is
// diag(theta); the residual block W = Q_next couples to them through R S(cur block, kept).
// Sets k and cur for the basis [kept Ritz vectors, Q_next].
void thickRestart(Eigen::MatrixXd& Q, Eigen::MatrixXd& T, int& k, int& cur, int ncv, int nev,
                  const Eigen::MatrixXd& R, const Eigen::MatrixXd& S, const Eigen::VectorXd& theta,
                  const Eigen::MatrixXd& W) {
  const int p = static_cast<int>(W.cols());
  const int kk = std::min(ncv - 2 * p, nev + p);
  const Eigen::MatrixXd Sk = S.rightCols(kk);
  const Eigen::MatrixXd C = R * Sk.middleRows(cur, p);
  multiplyInPlace(Q, k, Sk);
  T.setZero();
  T.diagonal().head(kk) = theta.tail(kk);
  T.block(kk, 0, p, kk) = C;
  T.block(0, kk, kk, p) = C.transpose();
  Q.middleCols(kk, p) = W;
  cur = kk;
  k = kk + p;
}

}  // namespace

EigenMethod eigenMethod() {
  const char* e = std::getenv("FLEXTRACK_EIGENSOLVER");
  const std::string v = e ? e : "";
  if (v.empty() || v == "block") return EigenMethod::Block;
  if (v == "spectra") return EigenMethod::Spectra;
  throw std::invalid_argument("FLEXTRACK_EIGENSOLVER: found \"" + v +
                              "\", expected \"block\" or \"spectra\" (or unset: block)");
}

int lanczosBlockSize() {
  const char* e = std::getenv("FLEXTRACK_LANCZOS_BLOCK");
  if (!e || !*e) return 4;
  char* end = nullptr;
  const long p = std::strtol(e, &end, 10);
  if (*end != '\0' || p < 1 || p > 64)
    throw std::invalid_argument(std::string("FLEXTRACK_LANCZOS_BLOCK: found \"") + e +
                                "\", expected an integer from 1 to 64 (or unset: 4)");
  return static_cast<int>(p);
}

Eigen::MatrixXd startBlock(Eigen::Index n, int p) {
  Eigen::MatrixXd S(n, p);
  for (int j = 0; j < p; ++j)
    for (Eigen::Index i = 0; i < n; ++i) {
      std::uint64_t z = (static_cast<std::uint64_t>(i) << 8 | static_cast<std::uint64_t>(j)) + 0x9E3779B97F4A7C15ull;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      z ^= z >> 31;
      S(i, j) = static_cast<double>(z >> 11) * 0x1.0p-53 - 0.5;
    }
  return S;
}

SparseSolveInfo& lastSparseSolve() {
  thread_local SparseSolveInfo info;
  return info;
}

void sparseTimesBlock(const SpMat& A, const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::Ref<Eigen::MatrixXd> Y) {
  const Eigen::Index n = A.cols(), p = X.cols();
  Y.setZero();
  if (!A.isCompressed()) {
    Y.noalias() = A * X;
    return;
  }
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* val = A.valuePtr();
  const double* x = X.data();
  double* y = Y.data();
  const Eigen::Index ldx = X.outerStride(), ldy = Y.outerStride();
  std::vector<double> xc(static_cast<std::size_t>(p));
  // Column c of A scatters A(r, c) X(c, :) into the rows r: for an FE matrix with a banded
  // ordering the touched rows of Y stay in cache, and A is read once for all p columns.
  for (Eigen::Index c = 0; c < n; ++c) {
    for (Eigen::Index k = 0; k < p; ++k) xc[k] = x[c + k * ldx];
    for (int e = outer[c]; e < outer[c + 1]; ++e) {
      const double v = val[e];
      double* yr = y + inner[e];
      for (Eigen::Index k = 0; k < p; ++k) yr[k * ldy] += v * xc[k];
    }
  }
}

BlockLanczosResult blockLanczos(const SpMat& M, const std::function<void(Eigen::MatrixXd&, Eigen::MatrixXd&)>& op,
                                const Eigen::MatrixXd& start, int nev, int ncv, double tol, int max_restarts) {
  const Eigen::Index n = start.rows();
  const int p = static_cast<int>(start.cols());
  BlockLanczosResult res;
  if (p < 1 || nev < 1 || ncv < nev + 2 * p || ncv > n) return res;
  // The basis Q (M-orthonormal columns [0, k)), the current block at columns [cur, cur + p), and
  // T = Q^T M Op Q (k x k, symmetric: Op is M-self-adjoint), filled column block by column block
  // from the Gram-Schmidt coefficients, so that Op Q = Q T + Q_next R E^T (E: the current block's
  // columns) holds to round-off also after a thick restart, when T is no longer block tridiagonal.
  Eigen::MatrixXd Q(n, ncv);
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(ncv, ncv);
  Eigen::MatrixXd W = start, MW(n, p), MV, R;
  if (!mOrthonormalize(M, W, MW, R)) return res;
  Q.leftCols(p) = W;
  MV.swap(MW);
  MW.resize(n, p);
  int cur = 0, k = p;
  for (;;) {
    op(MV, W);  // W = Op Q_cur (MV = M Q_cur, consumed)
    ++res.block_solves;
    res.solves += p;
    const double hnorm = orthogonalizeAgainstBasis(M, Q, k, cur, W, MW, T);
    // What is left is Q_next R. An (exactly) invariant basis leaves round-off only: 1e-12 of
    // ||Op Q_cur||_F (= ||H||_F, 1 ulp ~ 1e-16 times the O(k) terms of the sums, with margin).
    sparseTimesBlock(M, W, MW);
    const double wnorm = std::sqrt(std::max(0.0, (W.transpose() * MW).trace()));
    const bool invariant = !(wnorm > 1e-12 * hnorm);
    bool orthonormal = false;
    if (invariant) R = Eigen::MatrixXd::Zero(p, p);
    else orthonormal = mOrthonormalize(M, W, MW, R);
    if (!invariant && !orthonormal) return res;  // a rank-deficient block: the caller falls back
    Eigen::VectorXd theta;
    Eigen::MatrixXd S;
    if (k >= nev) {
      const RitzCheck ritz = ritzPairs(T, k, cur, R, nev, tol, theta, S);
      if (!ritz.solved) return res;
      res.max_residual = ritz.worst;
      if (ritz.converged) {
        res.converged = true;
        res.theta = theta.tail(nev).reverse();
        // The Ritz vectors in place in Q, whose storage then shrinks to n x nev (realloc: Eigen's
        // conservativeResize keeps a column-major matrix's leading columns): no second n x nev
        // matrix beside the basis (0.4 GB at 1e6 DOFs and 50 modes).
        const Eigen::MatrixXd Sn = S.rightCols(nev).rowwise().reverse();
        multiplyInPlace(Q, k, Sn);
        Q.conservativeResize(n, nev);
        res.vectors.swap(Q);
        return res;
      }
    }
    if (invariant) return res;  // the Krylov space closed before nev pairs converged
    if (k + p <= ncv) {  // room for the next block
      Q.middleCols(k, p) = W;
      T.block(k, cur, p, p) = R;
      T.block(cur, k, p, p) = R.transpose();
      cur = k;
      k += p;
    } else {
      if (res.restarts >= max_restarts) return res;
      ++res.restarts;
      thickRestart(Q, T, k, cur, ncv, nev, R, S, theta, W);
    }
    MV.swap(MW);  // M Q_cur for the next application
    MW.resize(n, p);
  }
}

}  // namespace flextrack
