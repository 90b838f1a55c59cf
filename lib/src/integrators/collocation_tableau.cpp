// The Gauss-Legendre and Radau IIA tableaux from their definition (collocation_tableau.hpp).

#include "integrators/collocation_tableau.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flextrack::detail {

namespace {

using Poly = std::vector<long double>;  // monomial coefficients, lowest degree first

long double binomial(int n, int k) {
  long double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

// P_n(2x - 1) = sum_k (-1)^(n+k) C(n,k) C(n+k,k) x^k (the shifted Legendre polynomial).
Poly shiftedLegendre(int n) {
  Poly p(n + 1);
  for (int k = 0; k <= n; ++k) p[k] = ((n + k) % 2 == 0 ? 1 : -1) * binomial(n, k) * binomial(n + k, k);
  return p;
}

long double value(const Poly& p, long double x) {
  long double y = 0;
  for (std::size_t k = p.size(); k-- > 0;) y = y * x + p[k];
  return y;
}

// The simple roots of p in (0, 1): sign changes on a grid fine enough for the node spacing
// of s <= 5 (the closest nodes are 0.047 apart), each bisected to the last bit of long double.
std::vector<long double> rootsInUnitInterval(const Poly& p) {
  std::vector<long double> roots;
  const int grid = 4000;
  long double x0 = 0, y0 = value(p, 0);
  for (int i = 1; i < grid; ++i) {  // (0, 1): Radau's root at 1 is added by the caller
    const long double x1 = static_cast<long double>(i) / grid, y1 = value(p, x1);
    if ((y0 < 0) != (y1 < 0)) {
      long double lo = x0, hi = x1, ylo = y0;
      for (int it = 0; it < 200 && lo < hi; ++it) {
        const long double mid = (lo + hi) / 2;
        if (mid <= lo || mid >= hi) break;
        const long double ym = value(p, mid);
        if ((ym < 0) == (ylo < 0)) lo = mid, ylo = ym;
        else hi = mid;
      }
      roots.push_back((lo + hi) / 2);
    }
    x0 = x1, y0 = y1;
  }
  return roots;
}

// The integral from 0 to y of the Lagrange basis polynomial l_j of the nodes.
long double lagrangeIntegral(const std::vector<long double>& c, int j, long double y) {
  Poly l{1};
  for (std::size_t m = 0; m < c.size(); ++m) {
    if (static_cast<int>(m) == j) continue;
    const long double den = c[j] - c[m];
    Poly next(l.size() + 1, 0);  // l * (x - c_m) / (c_j - c_m)
    for (std::size_t k = 0; k < l.size(); ++k) {
      next[k + 1] += l[k] / den;
      next[k] -= l[k] * c[m] / den;
    }
    l = next;
  }
  long double r = 0, yk = y;
  for (std::size_t k = 0; k < l.size(); ++k, yk *= y) r += l[k] * yk / (k + 1);
  return r;
}

}  // namespace

CollocationTableau makeCollocationTableau(CollocationFamily family, int s) {
  if (s < 1 || s > 5)
    throw std::invalid_argument("collocation: stages = " + std::to_string(s) + ", expected 1..5");
  Poly p = shiftedLegendre(s);
  if (family == CollocationFamily::Radau) {
    const Poly q = shiftedLegendre(s - 1);
    for (std::size_t k = 0; k < q.size(); ++k) p[k] -= q[k];
  }
  std::vector<long double> c = rootsInUnitInterval(p);
  if (family == CollocationFamily::Radau) c.push_back(1.0L);
  if (static_cast<int>(c.size()) != s)
    throw std::logic_error("collocation: found " + std::to_string(c.size()) + " nodes, expected " + std::to_string(s));

  CollocationTableau t;
  t.family = family;
  t.s = s;
  t.c.resize(s);
  t.b.resize(s);
  t.a.resize(s, s);
  for (int i = 0; i < s; ++i) {
    t.c[i] = static_cast<double>(c[i]);
    t.b[i] = static_cast<double>(lagrangeIntegral(c, i, 1.0L));
    for (int j = 0; j < s; ++j) t.a(i, j) = static_cast<double>(lagrangeIntegral(c, j, c[i]));
  }
  t.a2 = t.a * t.a;
  t.ba = t.a.transpose() * t.b;

  // a = T diag(lambda) T^-1 (a has no real repeated eigenvalues for these families: its
  // eigenvalues are the reciprocals of the roots of the Pade denominator, all distinct).
  Eigen::EigenSolver<Eigen::MatrixXd> es(t.a);
  if (es.info() != Eigen::Success) throw std::logic_error("collocation: eigen-decomposition of a failed");
  t.lambda = es.eigenvalues();
  t.T = es.eigenvectors();
  t.partner.assign(s, -1);
  for (int k = 0; k < s; ++k) {
    if (std::abs(t.lambda[k].imag()) <= 1e-12 * std::abs(t.lambda[k])) {
      t.lambda[k] = t.lambda[k].real();
      Eigen::VectorXd v = t.T.col(k).real();
      if (v.norm() == 0) v = t.T.col(k).imag();
      t.T.col(k) = (v / v.norm()).cast<std::complex<double>>();
      t.partner[k] = k;
      t.solved.push_back(k);
    }
  }
  for (int k = 0; k < s; ++k) {
    if (t.partner[k] >= 0 || t.lambda[k].imag() < 0) continue;
    int best = -1;
    for (int m = 0; m < s; ++m)
      if (t.partner[m] < 0 && m != k && t.lambda[m].imag() < 0 &&
          (best < 0 || std::abs(t.lambda[m] - std::conj(t.lambda[k])) < std::abs(t.lambda[best] - std::conj(t.lambda[k]))))
        best = m;
    if (best < 0) throw std::logic_error("collocation: an eigenvalue of a without its conjugate");
    t.lambda[best] = std::conj(t.lambda[k]);
    t.T.col(best) = t.T.col(k).conjugate();
    t.partner[k] = best;
    t.partner[best] = k;
    t.solved.push_back(k);
  }
  t.Tinv = t.T.inverse();
  return t;
}

}  // namespace flextrack::detail
