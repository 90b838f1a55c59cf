#pragma once
/// @file
/// Private header: the dense kernels of the per-step path at the reduced model's sizes
/// (m = m1 + m2 of a few tens, n_c of a few), written so that they give the SAME bits as the
/// Eigen expressions they replace, without Eigen's general-size overhead (GEMM packing and
/// blocking for a 2 x 16 operand, the blocked-LU dispatch).
///
/// Why the bits are the same (checked bit for bit against Eigen by tests/linalg/small_dense_test.cpp):
///  - Eigen 3.4 evaluates a dynamic-size product whose rhs.rows() + dst.rows() + dst.cols() is
///    at least 20 with its GEMM kernel (gebp). Without FMA every gebp micro-kernel forms
///    acc = ((0 + a_0 b_0) + a_1 b_1) + ... in the order of the inner index, then
///    dst = dst + alpha acc, as long as the inner dimension is below 8 (from 8 on, its
///    one-packet kernel splits the sum into even and odd k, GeneralBlockPanelKernel.h "even k
///    will accumulate in C*"). addAtB below forms the same sums in the same order; for the
///    cases it does not reproduce (smaller products, inner dimension >= 8) it calls the Eigen
///    expression itself.
///  - Eigen's PartialPivLU factorizes matrices up to 16 x 16 unblocked: for each column k the
///    first entry of largest magnitude is the pivot, its row is swapped with row k, the column
///    below is divided by the pivot and the trailing block gets a_ij = a_ij - l_ik u_kj. Each
///    entry thus sees the same sequence of operations whatever the loop order; SmallLU does
///    them with plain loops and fills the Eigen object, whose solve() is then used unchanged.
///    Larger matrices (blocked LU with GEMM updates) go to Eigen's compute().

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <utility>

namespace flextrack::detail {

/// Below this inner dimension Eigen's gebp sums in index order (see the file comment).
inline constexpr Eigen::Index kSequentialDepth = 8;
/// Eigen's switch from GEMM to the coefficient-based product (EIGEN_GEMM_TO_COEFFBASED_THRESHOLD).
inline constexpr Eigen::Index kCoeffBasedThreshold = 20;

/// True when Eigen computes dst (r x c) op= A^T B (inner dimension k) with GEMM and in index
/// order, so that addAtB gives the same bits.
inline bool gemmSequential(Eigen::Index k, Eigen::Index r, Eigen::Index c) {
  return k > 0 && k < kSequentialDepth && r > 1 && c > 1 && k + r + c >= kCoeffBasedThreshold;
}

/// Column j of dst (r entries at d) gets d_i = d_i + alpha acc_i (Assign: d_i = 0 + alpha
/// acc_i, Eigen's zero-then-add), acc_i = ((0 + at_0i b_0) + at_1i b_1) + ... for the K (<
/// kSequentialDepth) columns of At. The i loop has independent iterations (vectorized).
template <int K, bool Assign>
inline void kernelColumn(double alpha, const double* __restrict at, Eigen::Index r, const double* __restrict b,
                         double* __restrict d) {
  for (Eigen::Index i = 0; i < r; ++i) {
    double a = 0.0;
    for (int q = 0; q < K; ++q) a += at[q * r + i] * b[q];
    d[i] = (Assign ? 0.0 : d[i]) + alpha * a;
  }
}

template <int K, bool Assign>
inline void kernelFixedDepth(double alpha, const Eigen::MatrixXd& At, const Eigen::MatrixXd& B, double* dst,
                             Eigen::Index dst_stride) {
  const Eigen::Index r = At.rows(), c = B.cols();
  for (Eigen::Index j = 0; j < c; ++j)
    kernelColumn<K, Assign>(alpha, At.data(), r, B.data() + j * K, dst + j * dst_stride);
}

/// dst = dst + alpha (A^T B) for A (k x r), B (k x c), with At = A^T (r x k, contiguous
/// columns) given by the caller; Assign: dst = A^T B. Same bits as Eigen's
/// `dst.noalias() += alpha * (A.transpose() * B)` (Assign: `dst.noalias() = A.transpose() * B`)
/// when gemmSequential(k, r, c); the caller checks that. dst is a matrix or a block of one
/// (column-major, unit inner stride). No allocation.
template <bool Assign, typename Dst>
inline void addAtBKernel(double alpha, const Eigen::MatrixXd& At, const Eigen::MatrixXd& B, Dst&& dst) {
  double* d = dst.data();
  const Eigen::Index stride = dst.outerStride();
  switch (At.cols()) {
    case 1: kernelFixedDepth<1, Assign>(alpha, At, B, d, stride); break;
    case 2: kernelFixedDepth<2, Assign>(alpha, At, B, d, stride); break;
    case 3: kernelFixedDepth<3, Assign>(alpha, At, B, d, stride); break;
    case 4: kernelFixedDepth<4, Assign>(alpha, At, B, d, stride); break;
    case 5: kernelFixedDepth<5, Assign>(alpha, At, B, d, stride); break;
    case 6: kernelFixedDepth<6, Assign>(alpha, At, B, d, stride); break;
    case 7: kernelFixedDepth<7, Assign>(alpha, At, B, d, stride); break;
    default: break;  // not reached: gemmSequential requires 0 < k < 8
  }
}
static_assert(kSequentialDepth == 8, "addAtBKernel has a case for every depth below kSequentialDepth");

/// dst += alpha (A^T B) (or dst = A^T B with assign), through addAtBKernel where it
/// reproduces Eigen, else through Eigen. At must hold A^T.
template <typename Dst>
inline void addAtB(double alpha, const Eigen::MatrixXd& A, const Eigen::MatrixXd& At, const Eigen::MatrixXd& B,
                   Dst&& dst) {
  if (gemmSequential(A.rows(), A.cols(), B.cols())) {
    addAtBKernel<false>(alpha, At, B, dst);
  } else if (alpha == 1.0) {
    dst.noalias() += A.transpose() * B;
  } else {
    dst.noalias() += alpha * (A.transpose() * B);
  }
}

/// dst = A^T B: Eigen's `dst.noalias() = A.transpose() * B` (zero, then add with alpha 1).
template <typename Dst>
inline void setAtB(const Eigen::MatrixXd& A, const Eigen::MatrixXd& At, const Eigen::MatrixXd& B, Dst&& dst) {
  if (gemmSequential(A.rows(), A.cols(), B.cols())) {
    addAtBKernel<true>(1.0, At, B, dst);
  } else {
    dst.noalias() = A.transpose() * B;
  }
}

/// dst += alpha (P B) for P (r x k) and B (k x c): Eigen's `dst.noalias() += alpha * (P * B)`
/// (P's contiguous columns are what addAtBKernel reads as At).
template <typename Dst>
inline void addPB(double alpha, const Eigen::MatrixXd& P, const Eigen::MatrixXd& B, Dst&& dst) {
  if (gemmSequential(P.cols(), P.rows(), B.cols())) {
    addAtBKernel<false>(alpha, P, B, dst);
  } else if (alpha == 1.0) {
    dst.noalias() += P * B;
  } else {
    dst.noalias() += alpha * (P * B);
  }
}

/// dst = P B: Eigen's `dst.noalias() = P * B`.
template <typename Dst>
inline void setPB(const Eigen::MatrixXd& P, const Eigen::MatrixXd& B, Dst&& dst) {
  if (gemmSequential(P.cols(), P.rows(), B.cols())) {
    addAtBKernel<true>(1.0, P, B, dst);
  } else {
    dst.noalias() = P * B;
  }
}

/// Eigen's PartialPivLU with a plain-loop factorization for n <= 16 (the same bits; see the
/// file comment). Use factor() instead of compute(); solve() and the rest are Eigen's.
class SmallLU : public Eigen::PartialPivLU<Eigen::MatrixXd> {
  // col_j = col_j - l u (m entries): the trailing update of one column (distinct columns).
  static void rankOneColumn(const double* __restrict l, double* __restrict col, double u, Eigen::Index m) {
    for (Eigen::Index i = 0; i < m; ++i) col[i] -= l[i] * u;
  }

 public:
  using Base = Eigen::PartialPivLU<Eigen::MatrixXd>;
  SmallLU() = default;
  explicit SmallLU(Eigen::Index n) : Base(n) {}

  /// Factorize S (n x n). No allocation once sized for n.
  void factor(const Eigen::MatrixXd& S) {
    const Eigen::Index n = S.rows();
    if (n > 16 || n != m_lu.rows()) {
      compute(S);
      return;
    }
    m_lu = S;
    double* lu = m_lu.data();
    int transpositions = 0;
    for (Eigen::Index k = 0; k < n; ++k) {
      double* colk = lu + k * n;
      // The first entry of largest magnitude (Eigen's maxCoeff visitor: strict >).
      Eigen::Index piv = k;
      double biggest = std::abs(colk[k]);
      for (Eigen::Index i = k + 1; i < n; ++i) {
        const double v = std::abs(colk[i]);
        if (v > biggest) {
          biggest = v;
          piv = i;
        }
      }
      m_rowsTranspositions.coeffRef(k) = static_cast<int>(piv);
      if (biggest != 0.0) {
        if (piv != k) {
          for (Eigen::Index j = 0; j < n; ++j) std::swap(lu[j * n + k], lu[j * n + piv]);
          ++transpositions;
        }
        const double pivot = colk[k];
        for (Eigen::Index i = k + 1; i < n; ++i) colk[i] /= pivot;
      }
      for (Eigen::Index j = k + 1; j < n; ++j) rankOneColumn(colk + k + 1, lu + j * n + k + 1, lu[j * n + k], n - k - 1);
    }
    m_det_p = (transpositions % 2) ? -1 : 1;
    m_p = m_rowsTranspositions;
    // rcond() is not used on the step path: NaN says so if anyone asks.
    m_l1_norm = std::numeric_limits<double>::quiet_NaN();
    m_isInitialized = true;
  }
};

}  // namespace flextrack::detail
