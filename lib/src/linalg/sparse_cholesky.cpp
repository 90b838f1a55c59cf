#include "flextrack/linalg/sparse_cholesky.hpp"

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>

#ifdef FLEXTRACK_HAVE_CHOLMOD
#include <cholmod.h>
#endif

namespace flextrack {

using SpMat = Eigen::SparseMatrix<double>;

#ifdef FLEXTRACK_HAVE_CHOLMOD

namespace {

/// The CHOLMOD supernodal factor and its solve workspace.
struct CholmodFactor {
  mutable cholmod_common c;  // solveInPlace (logically const) updates its status
  cholmod_factor* L = nullptr;
  // solve2 workspace, reused across solves (mutable: solveInPlace is logically const).
  mutable cholmod_dense* X = nullptr;
  mutable cholmod_dense* Y = nullptr;
  mutable cholmod_dense* E = nullptr;
  CholmodFactor() {
    cholmod_start(&c);
    c.supernodal = CHOLMOD_SUPERNODAL;  // the brief: supernodal (BLAS-3 on dense supernodes)
    c.print = 0;                        // a non-positive-definite matrix is a status, not a message
    // c.nmethods = 0 (default): CHOLMOD tries AMD and, when its fill is high, METIS.
  }
  ~CholmodFactor() {
    freeFactor();
    cholmod_finish(&c);
  }
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;
  void freeFactor() {
    if (X) cholmod_free_dense(&X, &c);
    if (Y) cholmod_free_dense(&Y, &c);
    if (E) cholmod_free_dense(&E, &c);
    if (L) cholmod_free_factor(&L, &c);
  }

  /// @return true if positive definite; else `failed_column` is the column of the pivot.
  bool factorize(const SpMat& lower, long& failed_column, long& factor_nnz) {
    freeFactor();
    // A view of the Eigen matrix (no copy): CSC, int indices, lower triangle (stype -1).
    cholmod_sparse A{};
    A.nrow = A.ncol = static_cast<size_t>(lower.rows());
    A.nzmax = static_cast<size_t>(lower.nonZeros());
    A.p = const_cast<int*>(lower.outerIndexPtr());
    A.i = const_cast<int*>(lower.innerIndexPtr());
    A.x = const_cast<double*>(lower.valuePtr());
    A.stype = -1;
    A.itype = CHOLMOD_INT;
    A.xtype = CHOLMOD_REAL;
    A.dtype = CHOLMOD_DOUBLE;
    A.sorted = 1;
    A.packed = 1;
    L = cholmod_analyze(&A, &c);
    if (!L)
      throw std::runtime_error("CHOLMOD analyze failed (status " + std::to_string(c.status) + ") for a " +
                               std::to_string(lower.rows()) + "-DOF matrix: out of memory?");
    cholmod_factorize(&A, L, &c);
    if (c.status == CHOLMOD_NOT_POSDEF || L->minor < L->n) {
      failed_column = L->minor < L->n ? static_cast<long>(static_cast<int*>(L->Perm)[L->minor]) : -1;
      freeFactor();
      return false;
    }
    if (c.status < CHOLMOD_OK)
      throw std::runtime_error("CHOLMOD factorize failed (status " + std::to_string(c.status) + ") for a " +
                               std::to_string(lower.rows()) +
                               "-DOF matrix: out of memory or too large for int indices?");
    factor_nnz = static_cast<long>(c.lnz);
    return true;
  }

  /// The p columns of `b` (n x p, leading dimension `ld`) replaced by A^-1 b.
  void solveInPlace(double* b, Eigen::Index n, Eigen::Index p, Eigen::Index ld) const {
    cholmod_dense B{};
    B.nrow = static_cast<size_t>(n);
    B.ncol = static_cast<size_t>(p);
    B.nzmax = static_cast<size_t>(ld * p);
    B.d = static_cast<size_t>(ld);
    B.x = b;
    B.xtype = CHOLMOD_REAL;
    B.dtype = CHOLMOD_DOUBLE;
    if (!cholmod_solve2(CHOLMOD_A, L, &B, nullptr, &X, nullptr, &Y, &E, &c))
      throw std::runtime_error("CHOLMOD solve failed (status " + std::to_string(c.status) + ")");
    // X is n x p with leading dimension X->d (solve2 reallocates it when p changes).
    const double* x = static_cast<const double*>(X->x);
    for (Eigen::Index j = 0; j < p; ++j)
      std::copy(x + j * static_cast<Eigen::Index>(X->d), x + j * static_cast<Eigen::Index>(X->d) + n, b + j * ld);
  }
};

}  // namespace

#endif

struct SparseCholesky::Impl {
  Backend backend = Backend::Simplicial;
  Eigen::SimplicialLLT<SpMat, Eigen::Lower, Eigen::AMDOrdering<int>> llt;
#ifdef FLEXTRACK_HAVE_CHOLMOD
  std::unique_ptr<CholmodFactor> cholmod;
#endif
};

bool SparseCholesky::available(Backend b) {
#ifdef FLEXTRACK_HAVE_CHOLMOD
  (void)b;
  return true;
#else
  return b != Backend::Cholmod;
#endif
}

SparseCholesky::Backend SparseCholesky::defaultBackend() {
  if (const char* e = std::getenv("FLEXTRACK_SPARSE_CHOLESKY")) {
    const std::string v = e;
    if (v == "simplicial") return Backend::Simplicial;
    if (v == "cholmod") {
      if (!available(Backend::Cholmod))
        throw std::invalid_argument("FLEXTRACK_SPARSE_CHOLESKY: found \"cholmod\", but this flextrack was built "
                                    "without CHOLMOD (FLEXTRACK_USE_CHOLMOD, libsuitesparse-dev)");
      return Backend::Cholmod;
    }
    if (!v.empty())
      throw std::invalid_argument("FLEXTRACK_SPARSE_CHOLESKY: found \"" + v +
                                  "\", expected \"cholmod\" or \"simplicial\" (or unset: the default)");
  }
  return available(Backend::Cholmod) ? Backend::Cholmod : Backend::Simplicial;
}

const char* SparseCholesky::name(Backend b) {
  return b == Backend::Cholmod ? "CHOLMOD supernodal" : "Eigen SimplicialLLT (AMD)";
}

const char* SparseCholesky::backend() { return name(defaultBackend()); }

SparseCholesky::SparseCholesky(Backend b) : impl_(std::make_unique<Impl>()) {
  if (b == Backend::Default) b = defaultBackend();
  if (!available(b))
    throw std::invalid_argument("SparseCholesky: the CHOLMOD backend is not compiled in (FLEXTRACK_USE_CHOLMOD)");
  impl_->backend = b;
}

SparseCholesky::Backend SparseCholesky::backendUsed() const { return impl_->backend; }

namespace {
std::atomic<long> g_factorizations{0};
}  // namespace

long SparseCholesky::factorizationsAttempted() { return g_factorizations.load(); }

bool SparseCholesky::factorize(const SpMat& lower) {
  ++g_factorizations;
  if (lower.rows() != lower.cols())
    throw std::invalid_argument("SparseCholesky: matrix is " + std::to_string(lower.rows()) + "x" +
                                std::to_string(lower.cols()) + ", expected square");
  if (!lower.isCompressed()) throw std::invalid_argument("SparseCholesky: expected a compressed sparse matrix");
  ok_ = false;
  failed_column_ = -1;
  factor_nnz_ = 0;
#ifdef FLEXTRACK_HAVE_CHOLMOD
  if (impl_->backend == Backend::Cholmod) {
    if (!impl_->cholmod) impl_->cholmod = std::make_unique<CholmodFactor>();
    ok_ = impl_->cholmod->factorize(lower, failed_column_, factor_nnz_);
    return ok_;
  }
#endif
  impl_->llt.compute(lower);  // reads the lower triangle only (UpLo = Lower)
  ok_ = impl_->llt.info() == Eigen::Success;
  factor_nnz_ = ok_ ? static_cast<long>(impl_->llt.matrixL().nestedExpression().nonZeros()) : 0;
  return ok_;
}

void SparseCholesky::solveInPlace(Eigen::Ref<Eigen::VectorXd> b) const {
  if (!ok_) throw std::logic_error("SparseCholesky::solveInPlace: no successful factorisation");
#ifdef FLEXTRACK_HAVE_CHOLMOD
  if (impl_->backend == Backend::Cholmod) return impl_->cholmod->solveInPlace(b.data(), b.size(), 1, b.size());
#endif
  b = impl_->llt.solve(b).eval();
}

void SparseCholesky::solveBlockInPlace(Eigen::Ref<Eigen::MatrixXd> B) const {
  if (!ok_) throw std::logic_error("SparseCholesky::solveInPlace: no successful factorisation");
  if (B.cols() == 0) return;
#ifdef FLEXTRACK_HAVE_CHOLMOD
  if (impl_->backend == Backend::Cholmod)
    return impl_->cholmod->solveInPlace(B.data(), B.rows(), B.cols(), B.outerStride());
#endif
  B = impl_->llt.solve(B).eval();
}

SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

SpMat lowerCombination(const SpMat& K, double a, const SpMat& M, double b, const std::vector<int>& keep) {
  const int n = static_cast<int>(K.rows());
  if (K.cols() != n || M.rows() != n || M.cols() != n || static_cast<int>(keep.size()) != n)
    throw std::invalid_argument("lowerCombination: K, M and keep disagree in size");
  int nk = 0;
  for (int k : keep) nk = std::max(nk, k + 1);
  // Upper bound of the result's nonzeros (K and M patterns overlap in FE models).
  long bound = 0;
  for (const SpMat* A : {&K, &M})
    for (int c = 0; c < n; ++c)
      if (keep[c] >= 0)
        for (SpMat::InnerIterator it(*A, c); it; ++it)
          if (it.row() >= c && keep[it.row()] >= 0) ++bound;
  SpMat out(nk, nk);
  out.reserve(bound);
  std::vector<double> acc(n, 0.0);
  std::vector<char> seen(n, 0);
  std::vector<int> rows;
  for (int c = 0; c < n; ++c) {
    if (keep[c] < 0) continue;
    rows.clear();
    for (const SpMat* A : {&K, &M}) {
      const double f = A == &K ? a : b;
      if (f == 0) continue;
      for (SpMat::InnerIterator it(*A, c); it; ++it) {
        const int r = static_cast<int>(it.row());
        if (r < c || keep[r] < 0) continue;
        if (!seen[r]) {
          seen[r] = 1;
          rows.push_back(r);
        }
        acc[r] += f * it.value();
      }
    }
    std::sort(rows.begin(), rows.end());
    out.startVec(keep[c]);
    for (int r : rows) {
      out.insertBack(keep[r], keep[c]) = acc[r];
      acc[r] = 0;
      seen[r] = 0;
    }
  }
  out.finalize();
  return out;
}

}  // namespace flextrack
