// The per-step dense kernels (lib/src/linalg/small_dense.hpp) give the same bits as the Eigen
// expressions they replace: that is what keeps the histories byte-identical after the
// per-step speed-up. Each case compares whole matrices with memcmp, on operands whose entries
// span many binades (so that a different summation order would show in the last bits).
#include <boost/test/unit_test.hpp>

#include <cstring>
#include <random>

#include "linalg/small_dense.hpp"

using flextrack::detail::addAtB;
using flextrack::detail::addPB;
using flextrack::detail::setPB;
using flextrack::detail::gemmSequential;
using flextrack::detail::setAtB;
using flextrack::detail::SmallLU;

namespace {

std::mt19937_64 rng(12345);

// Entries +-m 2^e, m in [1, 2), e in [-20, 20]: sums of such products round differently in
// almost every order.
Eigen::MatrixXd wide(Eigen::Index r, Eigen::Index c) {
  std::uniform_real_distribution<double> m(1.0, 2.0);
  std::uniform_int_distribution<int> e(-20, 20), sign(0, 1);
  Eigen::MatrixXd A(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) A(i, j) = (sign(rng) ? -1 : 1) * std::ldexp(m(rng), e(rng));
  return A;
}

bool sameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_transpose_b_matches_eigen_bit_for_bit) {
  int kernel_cases = 0;
  for (int k : {1, 2, 3, 4, 6, 7, 8, 12})
    for (int r : {1, 2, 3, 5, 8, 9, 12, 16, 17, 24, 40})
      for (int c : {1, 2, 5, 12, 16, 23}) {
        const Eigen::MatrixXd A = wide(k, r), B = wide(k, c), D = wide(r, c);
        const Eigen::MatrixXd At = A.transpose();
        for (double alpha : {1.0, -0.37, 3.0e5}) {
          Eigen::MatrixXd ref = D, got = D;
          if (alpha == 1.0) ref.noalias() += A.transpose() * B;
          else ref.noalias() += alpha * (A.transpose() * B);
          addAtB(alpha, A, At, B, got);
          BOOST_TEST(sameBits(ref, got), "dst += alpha A^T B, k=" << k << " r=" << r << " c=" << c << " alpha=" << alpha);
        }
        Eigen::MatrixXd ref(r, c), got = D;
        ref.noalias() = A.transpose() * B;
        setAtB(A, At, B, got);
        BOOST_TEST(sameBits(ref, got), "dst = A^T B, k=" << k << " r=" << r << " c=" << c);
        // The same through a block of a larger matrix (the top-left m1 x m1 corner of M0).
        Eigen::MatrixXd big_ref = wide(r + 3, c + 2), big_got = big_ref;
        big_ref.topLeftCorner(r, c).noalias() += 2.5 * (A.transpose() * B);
        addAtB(2.5, A, At, B, big_got.topLeftCorner(r, c));
        BOOST_TEST(sameBits(big_ref, big_got), "block dst, k=" << k << " r=" << r << " c=" << c);
        // P B with P (r x k) stored as is (Mcc B, Mnc B in evaluate()).
        const Eigen::MatrixXd P = At;
        Eigen::MatrixXd pref = D, pgot = D;
        pref.noalias() += -1.5 * (P * B);
        addPB(-1.5, P, B, pgot);
        BOOST_TEST(sameBits(pref, pgot), "dst += alpha P B, k=" << k << " r=" << r << " c=" << c);
        pref.noalias() = P * B;
        setPB(P, B, pgot);
        BOOST_TEST(sameBits(pref, pgot), "dst = P B, k=" << k << " r=" << r << " c=" << c);
        kernel_cases += gemmSequential(k, r, c);
      }
  // The kernel itself (not only the fall-back to Eigen) was exercised.
  BOOST_TEST(kernel_cases > 50);
}

BOOST_AUTO_TEST_CASE(small_lu_matches_eigen_bit_for_bit) {
  for (int n = 1; n <= 20; ++n)
    for (int trial = 0; trial < 8; ++trial) {
      Eigen::MatrixXd S = wide(n, n);
      if (trial == 1 && n > 2) S.row(2) = -S.row(0);        // a tie for the pivot: the first wins
      if (trial == 2 && n > 3) S.col(1).setZero();          // a zero pivot column
      if (trial == 3) S = Eigen::MatrixXd::Identity(n, n);  // no swaps
      Eigen::PartialPivLU<Eigen::MatrixXd> ref(S);
      SmallLU got(n);
      got.factor(wide(n, n));  // a previous factorization must not leak into the next
      got.factor(S);
      BOOST_TEST(sameBits(ref.matrixLU(), got.matrixLU()), "LU n=" << n << " trial=" << trial);
      BOOST_TEST((ref.permutationP().indices() == got.permutationP().indices()), "P n=" << n);
      BOOST_TEST(ref.determinant() == got.determinant());
      const Eigen::MatrixXd b = wide(n, 1);
      if (trial != 2) BOOST_TEST(sameBits(ref.solve(b), got.solve(b)), "solve n=" << n << " trial=" << trial);
    }
}
