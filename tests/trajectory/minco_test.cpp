#include "react/trajectory/minco.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

namespace react::trajectory {
namespace {

struct Problem {
  BoundaryState head;
  BoundaryState tail;
  Eigen::Matrix2Xd q;
  Eigen::VectorXd durations;
};

Problem random_problem(int pieces, unsigned seed, double t_min = 0.2, double t_max = 3.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-5.0, 5.0);
  std::uniform_real_distribution<double> duration(t_min, t_max);
  Problem problem;
  problem.head = BoundaryState::NullaryExpr([&] { return uniform(rng); });
  problem.tail = BoundaryState::NullaryExpr([&] { return uniform(rng); });
  problem.q = Eigen::Matrix2Xd::NullaryExpr(2, pieces - 1, [&] { return uniform(rng); });
  problem.durations = Eigen::VectorXd::NullaryExpr(pieces, [&] { return duration(rng); });
  return problem;
}

MincoS3 generated(const Problem& problem) {
  MincoS3 minco;
  const Result<bool> reset =
      minco.reset(problem.head, problem.tail, static_cast<int>(problem.durations.size()));
  EXPECT_TRUE(reset.ok()) << (reset.ok() ? "" : reset.error().message);
  const Result<bool> result = minco.generate(problem.q, problem.durations);
  EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
  return minco;
}

void expect_near(const Eigen::Vector2d& actual, const Eigen::Vector2d& expected, double rel,
                 const std::string& what) {
  EXPECT_LE((actual - expected).norm(), rel * (1.0 + expected.norm()))
      << what << ": " << actual.transpose() << " vs " << expected.transpose();
}

// Boundary states, interior points and C^4 continuity at every junction.
void check_conditions(const MincoS3& minco, const Problem& problem, double rel) {
  const int m = minco.pieces();
  for (int k = 0; k < 3; ++k) {
    expect_near(minco.evaluate(0.0, k), problem.head.col(k), rel, "head " + std::to_string(k));
    expect_near(minco.evaluate(minco.total_duration(), k), problem.tail.col(k), rel,
                "tail " + std::to_string(k));
    expect_near(minco.evaluate_piece(m - 1, problem.durations(m - 1), k), problem.tail.col(k), rel,
                "tail piece " + std::to_string(k));
  }
  for (int j = 0; j + 1 < m; ++j) {
    const double t = problem.durations(j);
    expect_near(minco.evaluate_piece(j, t, 0), problem.q.col(j), rel,
                "interior point " + std::to_string(j));
    for (int k = 0; k <= 4; ++k) {
      expect_near(minco.evaluate_piece(j, t, k), minco.evaluate_piece(j + 1, 0.0, k), rel,
                  "junction " + std::to_string(j) + " derivative " + std::to_string(k));
    }
  }
}

TEST(MincoS3, MeetsBoundaryConditionsInteriorPointsAndContinuity) {
  for (int m = 1; m <= 20; ++m) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      SCOPED_TRACE("M = " + std::to_string(m) + " seed " + std::to_string(seed));
      const Problem problem = random_problem(m, 100 * static_cast<unsigned>(m) + seed);
      const MincoS3 minco = generated(problem);
      ASSERT_TRUE(minco.has_trajectory());
      EXPECT_NEAR(minco.total_duration(), problem.durations.sum(), 1e-12);
      check_conditions(minco, problem, 1e-9);
    }
  }
}

TEST(MincoS3, AccurateForShortAndLongPieces) {
  for (const auto& [t_min, t_max] :
       {std::pair{0.01, 0.05}, std::pair{10.0, 100.0}, std::pair{0.05, 5.0}}) {
    SCOPED_TRACE(std::to_string(t_min) + ".." + std::to_string(t_max));
    const Problem problem = random_problem(12, 3, t_min, t_max);
    const MincoS3 minco = generated(problem);
    ASSERT_TRUE(minco.has_trajectory());
    // Scale-aware check: high derivatives of short pieces are large, compare relatively.
    check_conditions(minco, problem, 1e-7);
  }
}

TEST(MincoS3, OnePieceIsTheQuinticBetweenHeadAndTail) {
  Problem problem = random_problem(1, 9);
  const MincoS3 minco = generated(problem);
  check_conditions(minco, problem, 1e-12);
  EXPECT_EQ(minco.coefficients().rows(), 6);
}

TEST(MincoS3, StraightLineRestToRestIsSymmetric) {
  // From rest at 0 to rest at (1, 0) through (0.5, 0) with equal durations: the midpoint is hit
  // with the symmetric profile's peak velocity 15/8 (minimum-jerk: 30 s^2 (1-s)^2 / T at s=1/2).
  Problem problem;
  problem.head = BoundaryState::Zero();
  problem.tail = BoundaryState::Zero();
  problem.tail(0, 0) = 1.0;
  problem.q = Eigen::Matrix2Xd(2, 1);
  problem.q << 0.5, 0.0;
  problem.durations = Eigen::Vector2d(0.5, 0.5);
  const MincoS3 minco = generated(problem);
  EXPECT_NEAR(minco.evaluate(0.5, 1).x(), 1.875, 1e-12);
  EXPECT_NEAR(minco.evaluate(0.25, 0).x(), 0.103515625, 1e-12);  // 10s^3 - 15s^4 + 6s^5
  EXPECT_NEAR(minco.evaluate(0.3, 0).y(), 0.0, 1e-14);
}

TEST(MincoS3, EvaluationClampsAndFollowsPieces) {
  const Problem problem = random_problem(4, 21);
  const MincoS3 minco = generated(problem);
  const double total = minco.total_duration();
  expect_near(minco.evaluate(-3.0, 0), problem.head.col(0), 1e-12, "before start");
  expect_near(minco.evaluate(total + 5.0, 0), problem.tail.col(0), 1e-9, "after end");
  expect_near(minco.evaluate(total + 5.0, 1), problem.tail.col(1), 1e-9, "after end velocity");
  const double t = problem.durations(0) + 0.3 * problem.durations(1);
  EXPECT_EQ(minco.evaluate(t, 2), minco.evaluate_piece(1, t - problem.durations(0), 2));
  EXPECT_EQ(minco.evaluate(t, 6), Eigen::Vector2d::Zero());
  EXPECT_TRUE(minco.evaluate(t, -1).hasNaN());
  EXPECT_TRUE(minco.evaluate(std::numeric_limits<double>::quiet_NaN(), 0).hasNaN());
  EXPECT_TRUE(minco.evaluate_piece(4, 0.0, 0).hasNaN());
  // Velocity is the derivative of position.
  const double h = 1e-6;
  expect_near((minco.evaluate(t + h, 0) - minco.evaluate(t - h, 0)) / (2 * h), minco.evaluate(t, 1),
              1e-7, "velocity");
  expect_near((minco.evaluate(t + h, 2) - minco.evaluate(t - h, 2)) / (2 * h), minco.evaluate(t, 3),
              1e-6, "jerk");
}

TEST(MincoS3, ConvertsToPlannedTrajectoryPieces) {
  const Problem problem = random_problem(5, 33);
  const MincoS3 minco = generated(problem);
  const std::vector<QuinticPiece> pieces = minco.to_pieces();
  ASSERT_EQ(pieces.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    const QuinticPiece& piece = pieces[static_cast<std::size_t>(i)];
    EXPECT_EQ(piece.duration, problem.durations(i));
    for (const double s : {0.0, 0.4, 1.0}) {
      const double t = s * piece.duration;
      Eigen::Vector2d p = Eigen::Vector2d::Zero();
      for (int k = 5; k >= 0; --k) p = p * t + piece.coefficients.col(k);  // row d = c0..c5
      expect_near(p, minco.evaluate_piece(i, t, 0), 1e-12, "piece " + std::to_string(i));
    }
  }
}

// The broadcast form evaluates like the optimiser's: PlannedTrajectory::position_at at absolute
// times matches MincoS3::evaluate at the same times after the start.
TEST(MincoS3, PlannedTrajectoryEvaluatesLikeTheOptimiser) {
  const Problem problem = random_problem(6, 41);
  const MincoS3 minco = generated(problem);
  PlannedTrajectory planned;
  planned.start_time = from_seconds(100.0);
  planned.pieces = minco.to_pieces();
  for (double s = 0.0; s <= 1.0; s += 0.05) {
    const double t = s * minco.total_duration();
    expect_near(planned.position_at(planned.start_time + from_seconds(t)), minco.evaluate(t, 0),
                1e-6, "t = " + std::to_string(t));
  }
}

// Simpson's rule on each piece, n (even) sub-intervals.
double simpson_energy(const MincoS3& minco, int n) {
  double sum = 0.0;
  for (int i = 0; i < minco.pieces(); ++i) {
    const double t = minco.durations()(i);
    const double h = t / n;
    double piece = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double w = (k == 0 || k == n) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
      piece += w * minco.evaluate_piece(i, k * h, 3).squaredNorm();
    }
    sum += piece * h / 3.0;
  }
  return sum;
}

TEST(MincoS3, EnergyMatchesNumericalIntegration) {
  for (const int m : {1, 2, 3, 7, 15}) {
    const Problem problem = random_problem(m, 500 + static_cast<unsigned>(m));
    const MincoS3 minco = generated(problem);
    const double closed = minco.energy();
    const double numeric = simpson_energy(minco, 2000);
    EXPECT_GT(closed, 0.0);
    EXPECT_NEAR(closed, numeric, 1e-8 * numeric) << "M = " << m;
  }
}

// Central-difference gradient of cost(q, T) (regenerating the trajectory each time), compared
// with the analytic one.
void check_gradient(const Problem& problem, const std::function<double(const MincoS3&)>& cost,
                    const Eigen::Matrix2Xd& grad_q, const Eigen::VectorXd& grad_T,
                    const BoundaryState* grad_tail) {
  const int m = static_cast<int>(problem.durations.size());
  auto evaluate = [&](const Problem& p) {
    MincoS3 minco;
    EXPECT_TRUE(minco.reset(p.head, p.tail, m).ok());
    EXPECT_TRUE(minco.generate(p.q, p.durations).ok());
    return cost(minco);
  };
  const double scale = grad_q.norm() + grad_T.norm();
  auto compare = [&](double analytic, double numeric, const std::string& what) {
    EXPECT_LE(std::abs(analytic - numeric), 1e-5 * std::max(std::abs(numeric), 1e-3 * scale))
        << what << ": analytic " << analytic << " numeric " << numeric;
  };
  const double h = 1e-6;
  for (int j = 0; j < m - 1; ++j) {
    for (int d = 0; d < 2; ++d) {
      Problem plus = problem, minus = problem;
      plus.q(d, j) += h;
      minus.q(d, j) -= h;
      compare(grad_q(d, j), (evaluate(plus) - evaluate(minus)) / (2 * h),
              "dq(" + std::to_string(d) + "," + std::to_string(j) + ")");
    }
  }
  for (int i = 0; i < m; ++i) {
    Problem plus = problem, minus = problem;
    const double ht = h * problem.durations(i);
    plus.durations(i) += ht;
    minus.durations(i) -= ht;
    compare(grad_T(i), (evaluate(plus) - evaluate(minus)) / (2 * ht), "dT" + std::to_string(i));
  }
  if (grad_tail != nullptr) {
    for (int k = 0; k < 3; ++k) {
      for (int d = 0; d < 2; ++d) {
        Problem plus = problem, minus = problem;
        plus.tail(d, k) += h;
        minus.tail(d, k) -= h;
        compare((*grad_tail)(d, k), (evaluate(plus) - evaluate(minus)) / (2 * h),
                "dtail(" + std::to_string(d) + "," + std::to_string(k) + ")");
      }
    }
  }
}

TEST(MincoS3, EnergyGradientMatchesFiniteDifferences) {
  for (const int m : {1, 2, 3, 6, 11}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE("M = " + std::to_string(m) + " seed " + std::to_string(seed));
      const Problem problem =
          random_problem(m, 700 + 10 * static_cast<unsigned>(m) + seed, 0.5, 2.0);
      MincoS3 minco = generated(problem);
      Eigen::MatrixX2d g_c;
      Eigen::VectorXd g_t;
      minco.energy_gradient_c(g_c);
      minco.energy_gradient_T(g_t);
      Eigen::Matrix2Xd grad_q;
      Eigen::VectorXd grad_T;
      BoundaryState grad_tail;
      ASSERT_TRUE(minco.propagate_gradient(g_c, g_t, grad_q, grad_T, &grad_tail).ok());
      ASSERT_EQ(grad_q.cols(), m - 1);
      ASSERT_EQ(grad_T.size(), m);
      check_gradient(
          problem, [](const MincoS3& t) { return t.energy(); }, grad_q, grad_T, &grad_tail);
    }
  }
}

TEST(MincoS3, EnergyPartialsMatchFiniteDifferencesInCAndT) {
  // dJ/dc and dJ/dT at fixed c, checked on the closed form directly: perturb the polynomial.
  const Problem problem = random_problem(3, 77);
  const MincoS3 minco = generated(problem);
  Eigen::MatrixX2d g_c;
  Eigen::VectorXd g_t;
  minco.energy_gradient_c(g_c);
  minco.energy_gradient_T(g_t);
  auto energy_of = [](const Eigen::MatrixX2d& c, const Eigen::VectorXd& durations) {
    double sum = 0.0;
    for (int i = 0; i < durations.size(); ++i) {
      // Gauss-Legendre, 5 points: exact for the degree-4 integrand.
      const double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                           0.9061798459386640};
      const double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                           0.4786286704993665, 0.2369268850561891};
      for (int k = 0; k < 5; ++k) {
        const double t = 0.5 * durations(i) * (x[k] + 1.0);
        const Eigen::Vector2d jerk = 6.0 * c.row(6 * i + 3).transpose() +
                                     24.0 * t * c.row(6 * i + 4).transpose() +
                                     60.0 * t * t * c.row(6 * i + 5).transpose();
        sum += 0.5 * durations(i) * w[k] * jerk.squaredNorm();
      }
    }
    return sum;
  };
  EXPECT_NEAR(energy_of(minco.coefficients(), minco.durations()), minco.energy(),
              1e-10 * minco.energy());
  const double h = 1e-6;
  for (int r = 0; r < g_c.rows(); ++r) {
    for (int d = 0; d < 2; ++d) {
      Eigen::MatrixX2d plus = minco.coefficients(), minus = minco.coefficients();
      plus(r, d) += h;
      minus(r, d) -= h;
      const double fd =
          (energy_of(plus, minco.durations()) - energy_of(minus, minco.durations())) / (2 * h);
      EXPECT_NEAR(g_c(r, d), fd, 1e-5 * std::max(1.0, std::abs(fd))) << r << "," << d;
    }
  }
  for (int i = 0; i < 3; ++i) {
    Eigen::VectorXd plus = minco.durations(), minus = minco.durations();
    plus(i) += h;
    minus(i) -= h;
    const double fd =
        (energy_of(minco.coefficients(), plus) - energy_of(minco.coefficients(), minus)) / (2 * h);
    EXPECT_NEAR(g_t(i), fd, 1e-5 * std::max(1.0, std::abs(fd))) << i;
  }
}

// K = sum_i sum_s ||p_i(s T_i)||^2 at fixed fractions s: depends on c and (through the sample
// times) on T at fixed c.
constexpr double kFractions[] = {0.0, 0.3, 0.65, 1.0};

double sample_cost(const MincoS3& minco) {
  double sum = 0.0;
  for (int i = 0; i < minco.pieces(); ++i) {
    for (const double s : kFractions) {
      sum += minco.evaluate_piece(i, s * minco.durations()(i), 0).squaredNorm();
    }
  }
  return sum;
}

void sample_cost_partials(const MincoS3& minco, Eigen::MatrixX2d& g_c, Eigen::VectorXd& g_t) {
  g_c.setZero(6 * minco.pieces(), 2);
  g_t.setZero(minco.pieces());
  for (int i = 0; i < minco.pieces(); ++i) {
    for (const double s : kFractions) {
      const double t = s * minco.durations()(i);
      const Eigen::Vector2d p = minco.evaluate_piece(i, t, 0);
      const Eigen::Vector2d v = minco.evaluate_piece(i, t, 1);
      double power = 1.0;
      for (int k = 0; k < 6; ++k) {
        g_c.row(6 * i + k) += 2.0 * power * p.transpose();
        power *= t;
      }
      g_t(i) += 2.0 * p.dot(v) * s;
    }
  }
}

TEST(MincoS3, CostOnCoefficientsPropagatesToQAndT) {
  for (const int m : {1, 2, 4, 9}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE("M = " + std::to_string(m) + " seed " + std::to_string(seed));
      const Problem problem =
          random_problem(m, 900 + 10 * static_cast<unsigned>(m) + seed, 0.5, 2.0);
      MincoS3 minco = generated(problem);
      Eigen::MatrixX2d g_c;
      Eigen::VectorXd g_t;
      sample_cost_partials(minco, g_c, g_t);
      Eigen::Matrix2Xd grad_q;
      Eigen::VectorXd grad_T;
      BoundaryState grad_tail;
      ASSERT_TRUE(minco.propagate_gradient(g_c, g_t, grad_q, grad_T, &grad_tail).ok());
      check_gradient(problem, sample_cost, grad_q, grad_T, &grad_tail);
      // In place: the total dK/dT may overwrite the partial.
      Eigen::VectorXd in_place = g_t;
      ASSERT_TRUE(minco.propagate_gradient(g_c, in_place, grad_q, in_place).ok());
      EXPECT_LT((in_place - grad_T).norm(), 1e-12 * (1.0 + grad_T.norm()));
    }
  }
}

TEST(MincoS3, ThousandPiecesGenerateAndStayContinuous) {
  const Problem problem = random_problem(1000, 4242);
  const MincoS3 minco = generated(problem);
  ASSERT_TRUE(minco.has_trajectory());
  EXPECT_TRUE(minco.coefficients().allFinite());
  check_conditions(minco, problem, 1e-8);
  EXPECT_TRUE(std::isfinite(minco.energy()));
}

TEST(MincoS3, ReusesTheObjectAcrossGenerations) {
  const Problem a = random_problem(6, 1);
  const Problem b = random_problem(6, 2);
  MincoS3 minco;
  ASSERT_TRUE(minco.reset(a.head, a.tail, 6).ok());
  ASSERT_TRUE(minco.generate(b.q, b.durations).ok());
  ASSERT_TRUE(minco.generate(a.q, a.durations).ok());
  check_conditions(minco, a, 1e-9);
  ASSERT_TRUE(minco.set_tail(b.tail).ok());
  EXPECT_FALSE(minco.has_trajectory());
  ASSERT_TRUE(minco.generate(a.q, a.durations).ok());
  expect_near(minco.evaluate(minco.total_duration(), 0), b.tail.col(0), 1e-9, "new tail");
}

TEST(MincoS3, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Problem problem = random_problem(3, 5);
  MincoS3 minco;
  auto expect_error = [](const Result<bool>& result, const std::string& fragment) {
    ASSERT_FALSE(result.ok()) << fragment;
    EXPECT_NE(result.error().message.find(fragment), std::string::npos) << result.error().message;
  };
  expect_error(minco.generate(problem.q, problem.durations), "before reset");
  expect_error(minco.reset(problem.head, problem.tail, 0), "number of pieces");
  expect_error(minco.reset(problem.head, problem.tail, -2), "number of pieces");
  BoundaryState bad = problem.head;
  bad(1, 2) = nan;
  expect_error(minco.reset(bad, problem.tail, 3), "head");
  expect_error(minco.reset(problem.head, bad, 3), "tail");
  ASSERT_TRUE(minco.reset(problem.head, problem.tail, 3).ok());
  for (const double t : {0.0, -1.0, nan, inf}) {
    Eigen::VectorXd durations = problem.durations;
    durations(1) = t;
    expect_error(minco.generate(problem.q, durations), "durations(1)");
    EXPECT_FALSE(minco.has_trajectory());
    EXPECT_TRUE(minco.evaluate(0.1, 0).hasNaN());
    EXPECT_TRUE(std::isnan(minco.energy()));
  }
  for (const double value : {nan, inf}) {
    Eigen::Matrix2Xd q = problem.q;
    q(0, 1) = value;
    expect_error(minco.generate(q, problem.durations), "q column 1");
  }
  expect_error(minco.generate(Eigen::Matrix2Xd::Zero(2, 1), problem.durations), "columns");
  expect_error(minco.generate(problem.q, Eigen::VectorXd::Ones(2)), "entries");
  Eigen::Matrix2Xd grad_q;
  Eigen::VectorXd grad_T;
  expect_error(minco.propagate_gradient(Eigen::MatrixX2d::Zero(18, 2), Eigen::VectorXd::Zero(3),
                                        grad_q, grad_T),
               "without a trajectory");
  ASSERT_TRUE(minco.generate(problem.q, problem.durations).ok());
  expect_error(minco.propagate_gradient(Eigen::MatrixX2d::Zero(12, 2), Eigen::VectorXd::Zero(3),
                                        grad_q, grad_T),
               "grad_c");
  expect_error(minco.propagate_gradient(Eigen::MatrixX2d::Zero(18, 2), Eigen::VectorXd::Zero(2),
                                        grad_q, grad_T),
               "grad_T");
  // Durations so long that the coefficients overflow: an error, not a crash.
  expect_error(minco.generate(problem.q, Eigen::Vector3d(1e200, 1.0, 1.0)), "not finite");
  EXPECT_FALSE(minco.has_trajectory());
  EXPECT_TRUE(minco.to_pieces().empty());
}

}  // namespace
}  // namespace react::trajectory
