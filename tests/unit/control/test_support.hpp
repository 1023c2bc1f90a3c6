#pragma once
// Helpers shared by the control tests: random inputs with a fixed seed and a
// relative comparison of matrices.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>

namespace smcpc::test {

inline Eigen::MatrixXd random_matrix(std::mt19937& rng, Eigen::Index rows, Eigen::Index cols,
                                     double scale = 1.0) {
  std::uniform_real_distribution<double> d(-scale, scale);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = d(rng);
  return m;
}

/// |a - b| <= tol * max(1, |b|) elementwise-in-norm.
inline ::testing::AssertionResult near_relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                                double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure()
           << "size " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x" << b.cols();
  }
  const double err = (a - b).norm();
  const double scale = std::max(1.0, b.norm());
  if (err <= tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "relative error " << err / scale << " > " << tol;
}

}  // namespace smcpc::test
