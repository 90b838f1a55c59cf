#pragma once
/// @file
/// Convergence in the number of series terms: run with N, 2N, 4N and compare.

#include <Eigen/Dense>

#include <functional>

namespace flextrack::validation::series {

/// Result of a three-level study.
struct ConvergenceReport {
  int n_base = 0;                ///< N
  double diff_coarse = 0.0;      ///< max_ij |r_2N - r_N|
  double diff_fine = 0.0;        ///< max_ij |r_4N - r_2N|
  double observed_order = 0.0;   ///< log2(diff_coarse / diff_fine): p if the error falls like N^-p
                                 ///< (infinity when diff_fine == 0)
  Eigen::MatrixXd finest;        ///< r_4N
};

/// Runs `run(N)`, `run(2N)`, `run(4N)` (each must return matrices of one shape) and reports the
/// max-norm differences. diff_fine estimates the error of r_2N, and of r_4N when the order is > 0.
/// @throws std::invalid_argument if n_base < 1 or the shapes differ
ConvergenceReport convergenceStudy(const std::function<Eigen::MatrixXd(int)>& run, int n_base);

}  // namespace flextrack::validation::series
