#pragma once
/// @file
/// Sparse Cholesky factorisation A = L L^T (fill-reducing ordering) of a symmetric matrix, used
/// for the shift-invert eigen-solve of body 1 and the static response. Two backends:
///  - CHOLMOD supernodal (SuiteSparse), when flextrack was built with it (the default when
///    CMake finds libcholmod; FLEXTRACK_USE_CHOLMOD=OFF leaves it out). Ordering: CHOLMOD's
///    default choice (AMD, and METIS when AMD's fill is high).
///  - Eigen's SimplicialLLT with AMD ordering: always compiled, the default without CHOLMOD.
/// The default is chosen at run time: CHOLMOD when compiled in, unless the environment says
/// FLEXTRACK_SPARSE_CHOLESKY=simplicial (so that one build tests both: sparse_cholesky_test).
/// Both report a matrix that is not positive definite as a failed factorize() (the pivot test
/// of the Cholesky itself: no second factorisation is needed to know it).

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

namespace flextrack {

/// A = L L^T of a sparse symmetric positive definite matrix given by its lower triangle.
/// Not copyable (the factor can be gigabytes); movable.
class SparseCholesky {
 public:
  enum class Backend { Default, Cholmod, Simplicial };
  /// @param backend Default: defaultBackend(). @throws std::invalid_argument for a backend not
  ///   compiled in (or a bad FLEXTRACK_SPARSE_CHOLESKY).
  explicit SparseCholesky(Backend backend = Backend::Default);
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// Factorise the symmetric matrix whose lower triangle (diagonal included) is `lower`
  /// (n x n, column-major; entries above the diagonal are ignored).
  /// @return true if A is positive definite (every pivot > 0), false otherwise (then solve()
  ///   must not be called). Never throws for a numerical failure.
  /// @throws std::invalid_argument if `lower` is not square; std::runtime_error if the
  ///   backend fails for another reason (out of memory, a problem too large for 32-bit indices).
  bool factorize(const Eigen::SparseMatrix<double>& lower);
  /// true after a successful factorize().
  bool ok() const { return ok_; }
  /// Column (in the original order) at which the factorisation found a non-positive pivot, or
  /// -1 if it succeeded or the backend does not tell (Eigen's SimplicialLLT).
  long failedColumn() const { return failed_column_; }
  /// x = A^-1 b in place (b of size n). No allocation after the first call with CHOLMOD.
  void solveInPlace(Eigen::Ref<Eigen::VectorXd> b) const;
  /// X = A^-1 B in place for a block of right-hand sides (B n x p, column-major, contiguous):
  /// one pass through the factor for all p columns (CHOLMOD's supernodal solve takes the block
  /// to its BLAS-3 kernels), which is what makes a block eigensolver pay on a large factor.
  void solveBlockInPlace(Eigen::Ref<Eigen::MatrixXd> B) const;
  /// Nonzeros of the factor L (after fill), for memory reports.
  long factorNonZeros() const { return factor_nnz_; }
  /// The backend this object factorises with (never Default).
  Backend backendUsed() const;
  /// Whether `backend` is compiled in (Simplicial always; Cholmod with FLEXTRACK_HAVE_CHOLMOD).
  static bool available(Backend backend);
  /// CHOLMOD if compiled in, unless FLEXTRACK_SPARSE_CHOLESKY is "simplicial" ("cholmod" asks
  /// for it explicitly). @throws std::invalid_argument for another value, or "cholmod" without it.
  static Backend defaultBackend();
  /// "CHOLMOD supernodal" or "Eigen SimplicialLLT (AMD)".
  static const char* name(Backend backend);
  /// name(defaultBackend()): the backend a default-constructed SparseCholesky uses.
  static const char* backend();
  /// Factorisations attempted by every SparseCholesky of the process so far (each factorize
  /// call): tests count the factorisations of a large model that a run makes.
  static long factorizationsAttempted();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool ok_ = false;
  long failed_column_ = -1;
  long factor_nnz_ = 0;
};

/// The lower triangle of a K + b M restricted to the DOFs with keep[i] >= 0 (keep[i] is the
/// row in the result, numbered 0.. in DOF order; -1 drops the DOF): built column by column
/// without triplets, so that a 1e6-DOF model needs no more than the result's own storage.
/// K and M symmetric, column-major, n x n; keep.size() == n.
Eigen::SparseMatrix<double> lowerCombination(const Eigen::SparseMatrix<double>& K, double a,
                                             const Eigen::SparseMatrix<double>& M, double b,
                                             const std::vector<int>& keep);

}  // namespace flextrack
