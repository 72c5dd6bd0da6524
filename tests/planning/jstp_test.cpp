#include "react/planning/jstp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace react::planning {
namespace {

// A test term that depends on position, velocity and time: it pulls the trajectory towards a
// point moving with constant velocity (g = lambda |p - (c + u tau)|^2) and damps speed
// (mu |v|^2). Smooth everywhere, so finite differences are exact up to rounding.
class MovingAttractor final : public SampledTerm {
 public:
  MovingAttractor(Eigen::Vector2d start, Eigen::Vector2d velocity, double lambda, double mu)
      : start_(start), velocity_(velocity), lambda_(lambda), mu_(mu) {}

  double evaluate(const SampleState& s, SampleGradient& gradient) const override {
    const Eigen::Vector2d d = s.p - (start_ + velocity_ * s.tau);
    gradient.p += 2.0 * lambda_ * d;
    gradient.tau += -2.0 * lambda_ * d.dot(velocity_);
    gradient.v += 2.0 * mu_ * s.v;
    return lambda_ * d.squaredNorm() + mu_ * s.v.squaredNorm();
  }

 private:
  Eigen::Vector2d start_;
  Eigen::Vector2d velocity_;
  double lambda_;
  double mu_;
};

JstpProblem make_problem(int pieces, const MovingAttractor* term, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  JstpProblem problem;
  problem.head.setZero();
  problem.head.col(1) = Eigen::Vector2d(0.5, 0.0);
  problem.tail.setZero();
  problem.tail.col(0) = Eigen::Vector2d(2.0 * pieces, 0.5);
  problem.initial_points.resize(2, pieces - 1);
  for (int k = 0; k < pieces - 1; ++k) {
    problem.initial_points.col(k) = Eigen::Vector2d(2.0 * (k + 1) + jitter(rng), jitter(rng));
  }
  problem.initial_durations = Eigen::VectorXd::Constant(pieces, 1.0);
  for (int i = 0; i < pieces; ++i) problem.initial_durations(i) += jitter(rng);
  problem.terms = {term};
  return problem;
}

void expect_gradient_matches_finite_differences(const JstpOptions& options) {
  const MovingAttractor term({0.0, 0.3}, {1.8, 0.1}, 2.0, 0.3);
  const JstpProblem problem = make_problem(5, &term, 11);
  const JstpObjective objective(problem, options);
  const Eigen::VectorXd x = objective.initial_parameters();
  double cost = 0.0;
  Eigen::VectorXd gradient(x.size());
  ASSERT_TRUE(objective.evaluate(x.data(), &cost, gradient.data()));
  for (int k = 0; k < x.size(); ++k) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(k)));
    Eigen::VectorXd plus = x;
    Eigen::VectorXd minus = x;
    plus(k) += h;
    minus(k) -= h;
    double cost_plus = 0.0;
    double cost_minus = 0.0;
    ASSERT_TRUE(objective.evaluate(plus.data(), &cost_plus, nullptr));
    ASSERT_TRUE(objective.evaluate(minus.data(), &cost_minus, nullptr));
    const double numeric = (cost_plus - cost_minus) / (2.0 * h);
    EXPECT_NEAR(gradient(k), numeric, 1e-5 * std::max(1.0, std::abs(numeric)))
        << "parameter " << k << " of " << x.size();
  }
}

// The total gradient with respect to q and tau, through MINCO, the sampled term (including the
// dependence of tau_j on every earlier duration), the jerk energy and the total time.
TEST(JstpObjective, GradientMatchesFiniteDifferences) {
  expect_gradient_matches_finite_differences(JstpOptions{});
}

TEST(JstpObjective, SpatialGradientMatchesFiniteDifferences) {
  JstpOptions options;
  options.optimize_durations = false;
  expect_gradient_matches_finite_differences(options);
}

// Optimising durations too can only help: from the same start, JSTP reaches a cost no higher
// than JSTP-Spatial, and both improve on the initial guess.
TEST(JstpSolver, JointOptimisationBeatsSpatialOnly) {
  const MovingAttractor term({0.0, 0.3}, {1.2, 0.0}, 5.0, 0.1);
  const JstpProblem problem = make_problem(6, &term, 3);
  JstpOptions joint;
  joint.time_cap_s = 10.0;  // deterministic: iterations and tolerances end the solve
  joint.max_iterations = 200;
  JstpOptions spatial = joint;
  spatial.optimize_durations = false;
  const Result<JstpResult> joint_result = JstpSolver(joint).solve(problem);
  const Result<JstpResult> spatial_result = JstpSolver(spatial).solve(problem);
  ASSERT_TRUE(joint_result.ok()) << joint_result.error().message;
  ASSERT_TRUE(spatial_result.ok()) << spatial_result.error().message;
  EXPECT_LT(joint_result->cost, joint_result->initial_cost);
  EXPECT_LT(spatial_result->cost, spatial_result->initial_cost);
  EXPECT_LT(joint_result->cost, spatial_result->cost);
  EXPECT_TRUE((joint_result->durations.array() > 0.0).all());
  EXPECT_EQ(spatial_result->durations, problem.initial_durations);
}

TEST(JstpSolver, RefusesBadProblems) {
  const MovingAttractor term({0.0, 0.0}, {1.0, 0.0}, 1.0, 0.0);
  JstpProblem problem = make_problem(3, &term, 1);
  JstpSolver solver;
  JstpProblem no_pieces = problem;
  no_pieces.initial_durations.resize(0);
  no_pieces.initial_points.resize(2, 0);
  EXPECT_EQ(solver.solve(no_pieces).error().message, "JSTP needs at least one piece");
  JstpProblem mismatch = problem;
  mismatch.initial_points.resize(2, 5);
  EXPECT_FALSE(solver.solve(mismatch).ok());
  JstpProblem negative = problem;
  negative.initial_durations(1) = -1.0;
  EXPECT_EQ(solver.solve(negative).error().message, "JSTP: duration 1 must be finite and > 0");
  JstpProblem not_finite = problem;
  not_finite.initial_points(0, 0) = std::nan("");
  EXPECT_FALSE(solver.solve(not_finite).ok());
  JstpProblem no_terms = problem;
  no_terms.terms.clear();
  EXPECT_TRUE(solver.solve(no_terms).ok()) << "no obstacles at all is a valid problem";
}

}  // namespace
}  // namespace react::planning
