#include "react/formation/laplacian.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <stdexcept>

#include "random_positions.hpp"

namespace react::formation {
namespace {

Positions random_positions(int n, std::mt19937& rng, double half_extent = 2.0) {
  return testing::random_positions(n, rng, half_extent);
}

// p1 = (0, 0), p2 = (1, 0), p3 = (0, 1), a = 2: w12 = 4, w13 = 1, w23 = 4 + 1 = 5.
Positions three_robots() {
  Positions p(2, 3);
  p << 0.0, 1.0, 0.0,  //
      0.0, 0.0, 1.0;
  return p;
}

TEST(Laplacian, EdgeWeightIsWeightedSquaredDistance) {
  EXPECT_DOUBLE_EQ(edge_weight({1.0, 2.0}, {4.0, -2.0}, 1.0), 25.0);
  EXPECT_DOUBLE_EQ(edge_weight({1.0, 2.0}, {4.0, -2.0}, 2.0), 36.0 + 16.0);
  EXPECT_DOUBLE_EQ(edge_weight({1.0, 2.0}, {4.0, -2.0}, 0.5), 2.25 + 16.0);
}

TEST(Laplacian, HandCheckedThreeRobots) {
  Eigen::MatrixXd expected_a(3, 3);
  expected_a << 0, 4, 1,  //
      4, 0, 5,            //
      1, 5, 0;
  Eigen::MatrixXd expected_l(3, 3);
  expected_l << 5, -4, -1,  //
      -4, 9, -5,            //
      -1, -5, 6;
  EXPECT_TRUE(adjacency(three_robots(), 2.0).isApprox(expected_a, 1e-15));
  EXPECT_TRUE(laplacian(three_robots(), 2.0).isApprox(expected_l, 1e-15));
  EXPECT_TRUE(laplacian(three_robots(), 2.0, LaplacianKind::kPlain).isApprox(expected_l, 1e-15));

  // D = diag(5, 9, 6): L_sym,uv = -w_uv / sqrt(d_u d_v).
  Eigen::MatrixXd expected_sym(3, 3);
  expected_sym << 1, -4 / std::sqrt(45.0), -1 / std::sqrt(30.0),  //
      -4 / std::sqrt(45.0), 1, -5 / std::sqrt(54.0),              //
      -1 / std::sqrt(30.0), -5 / std::sqrt(54.0), 1;
  EXPECT_TRUE(normalized_laplacian(three_robots(), 2.0).isApprox(expected_sym, 1e-14));
  EXPECT_TRUE(
      laplacian(three_robots(), 2.0, LaplacianKind::kNormalized).isApprox(expected_sym, 1e-14));
}

TEST(Laplacian, PlainIsSymmetricWithZeroRowSums) {
  std::mt19937 rng(11);
  for (int n = 1; n <= 30; ++n) {
    const Positions p = random_positions(n, rng);
    const Eigen::MatrixXd l = laplacian(p, 1.7);
    EXPECT_TRUE(l.isApprox(l.transpose(), 0.0)) << n;
    EXPECT_LE(l.rowwise().sum().cwiseAbs().maxCoeff(), 1e-12 * (1.0 + l.cwiseAbs().maxCoeff()));
    EXPECT_TRUE((l.diagonal().array() >= 0.0).all());
  }
}

TEST(Laplacian, NormalizedIsSymmetricWithUnitDiagonalAndSpectrumInZeroTwo) {
  std::mt19937 rng(12);
  for (int n = 1; n <= 30; ++n) {
    for (const double a : {1.0, 0.3, 2.5}) {
      const Positions p = random_positions(n, rng);
      const Eigen::MatrixXd l = normalized_laplacian(p, a);
      ASSERT_TRUE(l.allFinite());
      EXPECT_TRUE(l.isApprox(l.transpose(), 0.0));
      EXPECT_TRUE((l.diagonal().array() == 1.0).all());
      const Eigen::VectorXd eigenvalues =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(l).eigenvalues();
      EXPECT_GE(eigenvalues.minCoeff(), -1e-12) << n;
      EXPECT_LE(eigenvalues.maxCoeff(), 2.0 + 1e-12) << n;
      if (n >= 2) {
        // D^{1/2} 1 is in the kernel: the smallest eigenvalue is 0.
        EXPECT_NEAR(eigenvalues.minCoeff(), 0.0, 1e-12);
      }
    }
  }
}

TEST(Laplacian, DependsOnRelativePositionsOnly) {
  std::mt19937 rng(13);
  for (int n = 1; n <= 12; ++n) {
    const Positions p = random_positions(n, rng);
    const Positions shifted = p.colwise() + Eigen::Vector2d(12.5, -7.25);
    EXPECT_TRUE(laplacian(shifted, 1.3).isApprox(laplacian(p, 1.3), 1e-12));
    EXPECT_TRUE(normalized_laplacian(shifted, 1.3).isApprox(normalized_laplacian(p, 1.3), 1e-12));
  }
}

TEST(Laplacian, IsPermutationEquivariant) {
  std::mt19937 rng(14);
  const Positions p = random_positions(9, rng);
  Eigen::PermutationMatrix<Eigen::Dynamic> permutation(9);
  permutation.setIdentity();
  std::shuffle(permutation.indices().data(), permutation.indices().data() + 9, rng);
  const Positions permuted = p * permutation;
  for (const LaplacianKind kind : {LaplacianKind::kPlain, LaplacianKind::kNormalized}) {
    const Eigen::MatrixXd expected =
        permutation.transpose() * laplacian(p, 0.8, kind) * permutation;
    EXPECT_TRUE(laplacian(permuted, 0.8, kind).isApprox(expected, 1e-12));
  }
}

TEST(Laplacian, NormalizedIsScaleInvariant) {
  std::mt19937 rng(15);
  for (int n = 2; n <= 12; ++n) {
    const Positions p = random_positions(n, rng);
    const Eigen::MatrixXd reference = normalized_laplacian(p, 1.5);
    for (const double scale : {1e-150, 1e-6, 0.3, 7.0, 1e6, 1e150}) {
      const Eigen::MatrixXd scaled = normalized_laplacian(scale * p, 1.5);
      ASSERT_TRUE(scaled.allFinite()) << scale;
      EXPECT_TRUE(scaled.isApprox(reference, 1e-12)) << scale;
    }
    // The plain one scales with the square of the scale.
    EXPECT_TRUE(laplacian(3.0 * p, 1.5).isApprox(9.0 * laplacian(p, 1.5), 1e-12));
  }
}

TEST(Laplacian, ZeroDegreesGiveIdentityNotNaN) {
  // All robots at one point: A = D = 0, L = 0, L_sym = I by the pseudo-inverse convention.
  Positions p = Positions::Constant(2, 5, 0.0);
  p.row(0).setConstant(3.0);
  p.row(1).setConstant(-1.0);
  EXPECT_TRUE(laplacian(p, 1.0).isZero(0.0));
  EXPECT_TRUE(normalized_laplacian(p, 1.0).isIdentity(0.0));
  // One robot.
  EXPECT_TRUE(laplacian(Positions::Zero(2, 1), 1.0).isZero(0.0));
  EXPECT_TRUE(normalized_laplacian(Positions::Zero(2, 1), 1.0).isIdentity(0.0));
  // Two robots that only just differ: still the two-robot L_sym [[1, -1], [-1, 1]].
  Positions two = Positions::Zero(2, 2);
  two(1, 1) = 1e-300;
  Eigen::Matrix2d expected;
  expected << 1, -1, -1, 1;
  EXPECT_TRUE(normalized_laplacian(two, 1.0).isApprox(expected, 1e-15));
  // No robots.
  EXPECT_EQ(laplacian(Positions(2, 0), 1.0).size(), 0);
  EXPECT_EQ(normalized_laplacian(Positions(2, 0), 1.0).size(), 0);
}

TEST(Laplacian, RejectsBadA) {
  const Positions p = three_robots();
  for (const double a : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    EXPECT_THROW(laplacian(p, a), std::invalid_argument) << a;
    EXPECT_THROW(normalized_laplacian(p, a), std::invalid_argument) << a;
    EXPECT_THROW(adjacency(p, a), std::invalid_argument) << a;
  }
}

TEST(Laplacian, KindNames) {
  EXPECT_EQ(to_string(LaplacianKind::kNormalized), "normalized");
  EXPECT_EQ(to_string(LaplacianKind::kPlain), "plain");
}

TEST(Laplacian, WeightedExtent) {
  EXPECT_DOUBLE_EQ(weighted_extent(three_robots(), 2.0), 2.0);
  EXPECT_DOUBLE_EQ(weighted_extent(three_robots(), 0.5), 1.0);
  EXPECT_EQ(weighted_extent(Positions::Zero(2, 1), 1.0), 0.0);
  Positions bad = three_robots();
  bad(1, 2) = std::nan("");
  EXPECT_TRUE(std::isnan(weighted_extent(bad, 1.0)));
}

}  // namespace
}  // namespace react::formation
