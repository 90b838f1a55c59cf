#pragma once
/// @file
/// Block shift-invert Lanczos with full re-orthogonalisation and thick restart, for the body-1
/// eigen-solve of large models (modal.cpp). Internal to the library.
///
/// Why a block method: at 1e6 DOFs one application of (K - sigma M)^-1 streams a 413 MB
/// Cholesky factor twice and the re-orthogonalisation streams the n x ncv basis; both are
/// memory bound, so a single-vector Lanczos (Spectra) pays them once per vector. Here they are
/// paid once per block of p vectors (CHOLMOD's supernodal solve takes the block to BLAS-3, and
/// the Gram-Schmidt steps become matrix-matrix products), docs/benchmarks.md "The 1e6-DOF line".

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>

namespace flextrack {

/// Y = A X for a sparse matrix stored whole (both triangles, column-major) and a dense block X
/// (n x p): one pass over A for all p columns (Eigen's sparse * dense product makes p passes).
void sparseTimesBlock(const Eigen::SparseMatrix<double>& A, const Eigen::Ref<const Eigen::MatrixXd>& X,
                      Eigen::Ref<Eigen::MatrixXd> Y);

/// Which sparse eigensolver lowestModes uses: the block Lanczos (default) or Spectra's
/// single-vector one, FLEXTRACK_EIGENSOLVER=block|spectra (tests and benchmarks compare them).
/// @throws std::invalid_argument for another value.
enum class EigenMethod { Block, Spectra };
EigenMethod eigenMethod();
/// Block size p of the block Lanczos: FLEXTRACK_LANCZOS_BLOCK (1..64), default 4.
/// @throws std::invalid_argument for another value.
int lanczosBlockSize();

/// A repeatable pseudo-random n x p start block (splitmix64 of (i, j), uniform in [-0.5, 0.5)):
/// independent columns, unlike sin(a i + b j), whose columns span only {sin, cos, 1}.
Eigen::MatrixXd startBlock(Eigen::Index n, int p);

/// What the last sparse eigen-solve of lowestModes on this thread did (tests check that the
/// block method ran rather than its Spectra fallback).
struct SparseSolveInfo {
  bool block = false;  ///< the block Lanczos converged and its vectors were used
  long solves = 0;     ///< right-hand sides solved
  int restarts = 0;
  /// The Ritz values of the shift-invert operator as eigenvalues, 1 / theta + sigma, ascending:
  /// accurate to the Lanczos tolerance, unlike phi^T K phi after the Rayleigh-Ritz step, whose
  /// round-off on a long soft structure (docs/benchmarks.md) can be far larger.
  Eigen::VectorXd ritz_lambda;
};
SparseSolveInfo& lastSparseSolve();

struct BlockLanczosResult {
  bool converged = false;
  Eigen::VectorXd theta;    ///< the nev largest Ritz values of the operator, descending
  Eigen::MatrixXd vectors;  ///< n x nev Ritz vectors, M-orthonormal
  long block_solves = 0;    ///< operator applications (blocks)
  long solves = 0;          ///< right-hand sides solved (block_solves * p)
  int restarts = 0;
  double max_residual = 0;  ///< max over the nev pairs of ||Op y - theta y||_M / theta
};

/// The nev largest eigenpairs of an operator Op that is self-adjoint in the M inner product
/// and positive semidefinite (shift-invert: Op = (K - sigma M)^-1 M with sigma below the
/// spectrum, eigenvalues 1 / (lambda - sigma)).
/// @param op W = Op(V) given MV = M V (n x p): op(MV, W); MV may be overwritten.
/// @param start n x p start block (its columns independent, M-orthogonal to any deflated space).
/// @param ncv most basis vectors kept (including the block being built), >= nev + 2 p.
/// @param tol a pair is converged when ||Op y - theta y||_M <= tol * theta (Spectra's test).
/// Returns converged = false on a breakdown (rank-deficient block) or after max_restarts.
BlockLanczosResult blockLanczos(const Eigen::SparseMatrix<double>& M,
                                const std::function<void(Eigen::MatrixXd& MV, Eigen::MatrixXd& W)>& op,
                                const Eigen::MatrixXd& start, int nev, int ncv, double tol, int max_restarts);

}  // namespace flextrack
