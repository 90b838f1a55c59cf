#include "series/convergence.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace flextrack::validation::series {

ConvergenceReport convergenceStudy(const std::function<Eigen::MatrixXd(int)>& run, int n_base) {
  if (n_base < 1) throw std::invalid_argument("convergenceStudy: expected n_base >= 1, got " + std::to_string(n_base));
  const Eigen::MatrixXd r1 = run(n_base);
  const Eigen::MatrixXd r2 = run(2 * n_base);
  Eigen::MatrixXd r4 = run(4 * n_base);
  if (r1.rows() != r2.rows() || r1.cols() != r2.cols() || r1.rows() != r4.rows() || r1.cols() != r4.cols())
    throw std::invalid_argument("convergenceStudy: expected run(N) to return one shape for every N, got " +
                                std::to_string(r1.rows()) + "x" + std::to_string(r1.cols()) + ", " +
                                std::to_string(r2.rows()) + "x" + std::to_string(r2.cols()) + ", " +
                                std::to_string(r4.rows()) + "x" + std::to_string(r4.cols()));
  ConvergenceReport rep;
  rep.n_base = n_base;
  rep.diff_coarse = (r2 - r1).lpNorm<Eigen::Infinity>();
  rep.diff_fine = (r4 - r2).lpNorm<Eigen::Infinity>();
  rep.observed_order = rep.diff_fine > 0 ? std::log2(rep.diff_coarse / rep.diff_fine)
                                         : std::numeric_limits<double>::infinity();
  rep.finest = std::move(r4);
  return rep;
}

}  // namespace flextrack::validation::series
