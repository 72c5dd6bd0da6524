#include "react/formation/formation_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "random_positions.hpp"

namespace react::formation {
namespace {

constexpr LaplacianKind kKinds[] = {LaplacianKind::kPlain, LaplacianKind::kNormalized};

Positions random_positions(int n, std::mt19937& rng, double half_extent = 1.5) {
  return testing::random_positions(n, rng, half_extent);
}

std::string describe(LaplacianKind kind, double a, int n) {
  return std::string(to_string(kind)) + " a=" + std::to_string(a) + " N=" + std::to_string(n);
}

// Central differences of f_e, one coordinate at a time.
Positions numerical_gradient(const FormationError& error, const Positions& p, double step) {
  Positions gradient(2, p.cols());
  Positions probe = p;
  for (Eigen::Index u = 0; u < p.cols(); ++u) {
    for (int k = 0; k < 2; ++k) {
      probe(k, u) = p(k, u) + step;
      const double plus = error.value(probe);
      probe(k, u) = p(k, u) - step;
      const double minus = error.value(probe);
      probe(k, u) = p(k, u);
      gradient(k, u) = (plus - minus) / (2.0 * step);
    }
  }
  return gradient;
}

// Norm-wise; a gradient that vanishes (the normalised f_e of two robots is constant) is compared
// absolutely, to 1e-14.
double relative_error(const Positions& actual, const Positions& expected) {
  return (actual - expected).norm() / std::max(expected.norm(), 1e-8);
}

TEST(FormationError, HandCheckedValues) {
  // Two robots 1 m apart desired, 2 m apart now (a = 1): L* = [[1, -1], [-1, 1]],
  // L = [[4, -4], [-4, 4]], f_e = 4 * 3^2 = 36. The normalised Laplacian of two distinct robots is
  // always [[1, -1], [-1, 1]], so there f_e = 0.
  Positions desired(2, 2);
  desired << 0, 1, 0, 0;
  Positions current(2, 2);
  current << 0, 0, 0, 2;
  EXPECT_DOUBLE_EQ(FormationError(desired, {LaplacianKind::kPlain, 1.0}).value(current), 36.0);
  EXPECT_DOUBLE_EQ(FormationError(desired, {LaplacianKind::kNormalized, 1.0}).value(current), 0.0);
  // a = 2 weights x: L* has w = 4, L has w = 4 (the current pair is along y): f_e = 0.
  EXPECT_DOUBLE_EQ(FormationError(desired, {LaplacianKind::kPlain, 2.0}).value(current), 0.0);

  // Three robots: desired an equilateral-free right triangle, current a line.
  Positions triangle(2, 3);
  triangle << 0, 1, 0,  //
      0, 0, 1;
  Positions line(2, 3);
  line << 0, 1, 2,  //
      0, 0, 0;
  // Plain, a = 1: L* from w = (1, 1, 2), L from w = (1, 4, 1) (pairs 12, 13, 23).
  // Off-diagonal differences: 0, 3, -1 (twice each); degrees: L* (2, 3, 3), L (5, 2, 5):
  // diagonal differences 3, -1, 2. f_e = 2 (0 + 9 + 1) + 9 + 1 + 4 = 34.
  EXPECT_DOUBLE_EQ(FormationError(triangle, {LaplacianKind::kPlain, 1.0}).value(line), 34.0);
  // Normalised: S*_uv = w*_uv / sqrt(d*_u d*_v), S_uv likewise; f_e = 2 sum_{u<v} (S - S*)^2.
  const double s12 = 1 / std::sqrt(10.0), s13 = 4 / 5.0, s23 = 1 / std::sqrt(10.0);
  const double t12 = 1 / std::sqrt(6.0), t13 = 1 / std::sqrt(6.0), t23 = 2 / 3.0;
  const double expected =
      2 * (std::pow(s12 - t12, 2) + std::pow(s13 - t13, 2) + std::pow(s23 - t23, 2));
  EXPECT_NEAR(FormationError(triangle, {LaplacianKind::kNormalized, 1.0}).value(line), expected,
              1e-15);
}

TEST(FormationError, ZeroAtTheDesiredFormationAndPositiveElsewhere) {
  std::mt19937 rng(21);
  for (const LaplacianKind kind : kKinds) {
    for (int n = 1; n <= 30; ++n) {
      const Positions desired = random_positions(n, rng);
      const FormationError error(desired, {kind, 1.4});
      EXPECT_NEAR(error.value(desired), 0.0, 1e-20) << describe(kind, 1.4, n);
      Positions gradient(2, n);
      EXPECT_NEAR(error.value_and_gradient(desired, gradient), 0.0, 1e-20);
      EXPECT_LE(gradient.norm(), 1e-9) << describe(kind, 1.4, n);
      if (n >= 3) {
        EXPECT_GT(error.value(random_positions(n, rng)), 0.0);
      }
    }
  }
}

TEST(FormationError, IsTranslationInvariant) {
  std::mt19937 rng(22);
  for (const LaplacianKind kind : kKinds) {
    for (int n = 1; n <= 15; ++n) {
      const FormationError error(random_positions(n, rng), {kind, 0.7});
      const Positions p = random_positions(n, rng);
      const Positions shifted = p.colwise() + Eigen::Vector2d(-40.0, 25.5);
      const double f = error.value(p);
      EXPECT_NEAR(error.value(shifted), f, 1e-9 * (1.0 + f)) << describe(kind, 0.7, n);
      // Hence the gradient sums to zero over the robots, and is the same after the shift.
      Positions gradient(2, n), shifted_gradient(2, n);
      error.value_and_gradient(p, gradient);
      error.value_and_gradient(shifted, shifted_gradient);
      EXPECT_LE(gradient.rowwise().sum().norm(), 1e-10 * (1.0 + gradient.norm()));
      EXPECT_LE((shifted_gradient - gradient).norm(), 1e-7 * (1.0 + gradient.norm()));
    }
  }
}

TEST(FormationError, NormalizedIsScaleInvariant) {
  std::mt19937 rng(23);
  for (int n = 2; n <= 15; ++n) {
    const Positions desired = random_positions(n, rng);
    const FormationError error(desired, {LaplacianKind::kNormalized, 1.8});
    // Zero at every scaled copy of the desired formation.
    EXPECT_NEAR(error.value(5.0 * desired), 0.0, 1e-20);
    const Positions p = random_positions(n, rng);
    const double f = error.value(p);
    Positions gradient(2, n);
    error.value_and_gradient(p, gradient);
    for (const double scale : {1e-100, 1e-3, 0.5, 4.0, 1e3, 1e100}) {
      Positions scaled_gradient(2, n);
      const double scaled_f = error.value_and_gradient(scale * p, scaled_gradient);
      EXPECT_NEAR(scaled_f, f, 1e-12 * (1.0 + f)) << scale;
      // d/dp f(lambda p) = lambda f'(lambda p) = f'(p): the gradient scales as 1 / lambda.
      EXPECT_LE((scale * scaled_gradient - gradient).norm(), 1e-10 * (1.0 + gradient.norm()))
          << scale;
    }
  }
}

TEST(FormationError, GradientMatchesCentralDifferences) {
  std::mt19937 rng(24);
  for (const LaplacianKind kind : kKinds) {
    for (const double a : {1.0, 0.6, 2.5}) {
      for (int n = 1; n <= 30; ++n) {
        for (int trial = 0; trial < 3; ++trial) {
          const FormationError error(random_positions(n, rng), {kind, a});
          const Positions p = random_positions(n, rng);
          Positions gradient = Positions::Constant(2, n, 123.0);  // overwritten
          const double f = error.value_and_gradient(p, gradient);
          EXPECT_DOUBLE_EQ(f, error.value(p));
          const Positions expected = numerical_gradient(error, p, 1e-5);
          if (n == 1) {
            EXPECT_TRUE(gradient.isZero(0.0));
            continue;
          }
          EXPECT_LE(relative_error(gradient, expected), 1e-6) << describe(kind, a, n);
        }
      }
    }
  }
}

TEST(FormationError, GradientMatchesCentralDifferencesNearTheDesiredFormation) {
  // Small, structured deviations from a formation (the regime in which JSTP works).
  std::mt19937 rng(25);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (const LaplacianKind kind : kKinds) {
    for (const double a : {1.0, 3.0}) {
      for (int n = 2; n <= 12; ++n) {
        Positions desired(2, n);
        for (int u = 0; u < n; ++u) {
          desired.col(u) << -0.3 * u, 0.5 * ((u % 3) - 1);
        }
        const FormationError error(desired, {kind, a});
        Positions p = desired;
        for (int u = 0; u < n; ++u) {
          p(0, u) += noise(rng) + 4.0;
          p(1, u) += noise(rng) - 1.0;
        }
        Positions gradient(2, n);
        error.value_and_gradient(p, gradient);
        EXPECT_LE(relative_error(gradient, numerical_gradient(error, p, 1e-6)), 1e-6)
            << describe(kind, a, n);
      }
    }
  }
}

TEST(FormationError, FromLaplacianEqualsFromPositions) {
  std::mt19937 rng(26);
  for (const LaplacianKind kind : kKinds) {
    const Positions desired = random_positions(6, rng);
    const FormationError from_positions(desired, {kind, 1.2});
    const FormationError from_matrix =
        FormationError::from_laplacian(laplacian(desired, 1.2, kind), {kind, 1.2});
    EXPECT_EQ(from_matrix.num_robots(), 6);
    EXPECT_TRUE(from_matrix.desired_laplacian().isApprox(from_positions.desired_laplacian()));
    const Positions p = random_positions(6, rng);
    EXPECT_NEAR(from_matrix.value(p), from_positions.value(p), 1e-12);
  }
}

TEST(FormationError, IsTheSquaredFrobeniusDistanceOfTheLaplacians) {
  std::mt19937 rng(27);
  for (const LaplacianKind kind : kKinds) {
    for (int n = 1; n <= 10; ++n) {
      const Positions desired = random_positions(n, rng);
      const Positions p = random_positions(n, rng);
      const double expected =
          (laplacian(p, 0.9, kind) - laplacian(desired, 0.9, kind)).squaredNorm();
      EXPECT_NEAR(FormationError(desired, {kind, 0.9}).value(p), expected, 1e-10 * (1 + expected));
    }
  }
}

TEST(FormationError, AllRobotsAtOnePointGiveFiniteValueAndZeroGradient) {
  std::mt19937 rng(28);
  const Positions desired = random_positions(5, rng);
  const Positions together = Positions::Constant(2, 5, 0.25);
  for (const LaplacianKind kind : kKinds) {
    const FormationError error(desired, {kind, 1.0});
    Positions gradient(2, 5);
    const double f = error.value_and_gradient(together, gradient);
    EXPECT_TRUE(std::isfinite(f));
    EXPECT_TRUE(gradient.isZero(0.0));
    // = ||L(together) - L*||^2 with L = 0 (plain) or I (normalised).
    Eigen::MatrixXd l_together = Eigen::MatrixXd::Zero(5, 5);
    if (kind == LaplacianKind::kNormalized) {
      l_together.setIdentity();
    }
    EXPECT_NEAR(f, (l_together - error.desired_laplacian()).squaredNorm(), 1e-12);
  }
  // A desired formation of coincident robots is allowed too.
  const FormationError error(together, {LaplacianKind::kNormalized, 1.0});
  EXPECT_TRUE(error.desired_laplacian().isIdentity(0.0));
  EXPECT_TRUE(std::isfinite(error.value(desired)));
}

TEST(FormationError, NonFinitePositionsGiveNaN) {
  const FormationError error(Positions::Random(2, 4));
  Positions p = Positions::Random(2, 4);
  p(1, 2) = std::numeric_limits<double>::infinity();
  Positions gradient(2, 4);
  EXPECT_TRUE(std::isnan(error.value(p)));
  EXPECT_TRUE(std::isnan(error.value_and_gradient(p, gradient)));
  EXPECT_TRUE(gradient.array().isNaN().all());
  p(1, 2) = std::nan("");
  EXPECT_TRUE(
      std::isnan(FormationError(Positions::Random(2, 4), {LaplacianKind::kPlain, 1.0}).value(p)));
}

TEST(FormationError, RejectsBadConstructionAndSizes) {
  const Positions desired = Positions::Random(2, 3);
  EXPECT_THROW(FormationError(Positions(2, 0)), std::invalid_argument);
  EXPECT_THROW(FormationError(desired, {LaplacianKind::kNormalized, 0.0}), std::invalid_argument);
  EXPECT_THROW(FormationError(desired, {LaplacianKind::kPlain, -2.0}), std::invalid_argument);
  EXPECT_THROW(FormationError(desired, {LaplacianKind::kPlain, std::nan("")}),
               std::invalid_argument);
  Positions bad = desired;
  bad(0, 0) = std::nan("");
  EXPECT_THROW(FormationError{bad}, std::invalid_argument);

  EXPECT_THROW(FormationError::from_laplacian(Eigen::MatrixXd(0, 0)), std::invalid_argument);
  EXPECT_THROW(FormationError::from_laplacian(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  Eigen::MatrixXd asymmetric = Eigen::MatrixXd::Identity(3, 3);
  asymmetric(0, 1) = 0.5;
  EXPECT_THROW(FormationError::from_laplacian(asymmetric), std::invalid_argument);
  Eigen::MatrixXd not_finite = Eigen::MatrixXd::Identity(3, 3);
  not_finite(2, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(FormationError::from_laplacian(not_finite), std::invalid_argument);

  const FormationError error(desired);
  Positions gradient(2, 3);
  EXPECT_THROW(error.value(Positions::Zero(2, 4)), std::invalid_argument);
  EXPECT_THROW(error.value_and_gradient(Positions::Zero(2, 2), gradient), std::invalid_argument);
  Positions wrong_gradient(2, 5);
  EXPECT_THROW(error.value_and_gradient(desired, wrong_gradient), std::invalid_argument);
}

TEST(FormationError, AcceptsViewsOfABuffer) {
  // JSTP keeps positions in its own buffer: a Map works as it is, without a copy.
  std::mt19937 rng(29);
  const Positions desired = random_positions(4, rng);
  const Positions p = random_positions(4, rng);
  double buffer[8];
  Eigen::Map<Positions>(buffer, 2, 4) = p;
  double gradient_buffer[8];
  Eigen::Map<Positions> gradient(gradient_buffer, 2, 4);
  const FormationError error(desired);
  EXPECT_DOUBLE_EQ(error.value_and_gradient(Eigen::Map<const Positions>(buffer, 2, 4), gradient),
                   error.value(p));
  Positions expected(2, 4);
  error.value_and_gradient(p, expected);
  EXPECT_TRUE(Positions(gradient) == expected);
}

}  // namespace
}  // namespace react::formation
