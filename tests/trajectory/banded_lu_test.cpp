#include "react/trajectory/banded_lu.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

namespace react::trajectory {
namespace {

TEST(BandedLu, SolvesLikeADenseSolve) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (const int n : {1, 2, 5, 13, 40}) {
    for (const auto& [lower, upper] : {std::pair{0, 0}, std::pair{1, 2}, std::pair{6, 5}}) {
      BandedLu band;
      band.reset(n, lower, upper);
      Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i) {
        for (int j = std::max(0, i - lower); j <= std::min(n - 1, i + upper); ++j) {
          // Diagonally dominant: safe without pivoting.
          const double value = (i == j) ? 20.0 + uniform(rng) : uniform(rng);
          band(i, j) = value;
          dense(i, j) = value;
        }
      }
      const Eigen::MatrixXd rhs = Eigen::MatrixXd::NullaryExpr(n, 2, [&] { return uniform(rng); });
      ASSERT_TRUE(band.factorize());
      Eigen::MatrixXd x = rhs;
      band.solve(x);
      const Eigen::MatrixXd expected = dense.partialPivLu().solve(rhs);
      EXPECT_LT((x - expected).norm(), 1e-12 * (1.0 + expected.norm())) << n;
      Eigen::MatrixXd y = rhs;
      band.solve_transpose(y);
      const Eigen::MatrixXd expected_t = dense.transpose().partialPivLu().solve(rhs);
      EXPECT_LT((y - expected_t).norm(), 1e-12 * (1.0 + expected_t.norm())) << n;
    }
  }
}

TEST(BandedLu, RefusesAZeroPivot) {
  BandedLu band;
  band.reset(3, 1, 1);
  band(0, 0) = 1.0;
  band(1, 1) = 0.0;
  band(2, 2) = 1.0;
  EXPECT_FALSE(band.factorize());
}

}  // namespace
}  // namespace react::trajectory
