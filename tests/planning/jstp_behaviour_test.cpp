// JSTP on the real terms: the paper's behaviours, checked by densely sampling the result.

#include <gtest/gtest.h>

#include <cmath>

#include "react/planning/jstp.hpp"
#include "react/planning/terms.hpp"
#include "react/trajectory/minco.hpp"

namespace react::planning {
namespace {

// A straight initial guess from `from` to `to` at `speed`, M pieces, boundary states moving
// along the line at that speed.
JstpProblem straight_problem(Eigen::Vector2d from, Eigen::Vector2d to, double speed, int pieces) {
  JstpProblem problem;
  const Eigen::Vector2d direction = (to - from).normalized();
  problem.head.setZero();
  problem.head.col(0) = from;
  problem.head.col(1) = speed * direction;
  problem.tail.setZero();
  problem.tail.col(0) = to;
  problem.tail.col(1) = speed * direction;
  problem.initial_points.resize(2, pieces - 1);
  for (int k = 1; k < pieces; ++k) {
    problem.initial_points.col(k - 1) = from + (to - from) * (static_cast<double>(k) / pieces);
  }
  const double duration = (to - from).norm() / speed / pieces;
  problem.initial_durations = Eigen::VectorXd::Constant(pieces, duration);
  return problem;
}

// The optimised trajectory, densely sampled: the callback sees (position, velocity, acceleration).
template <class F>
void sample(const JstpProblem& problem, const JstpResult& result, F&& f) {
  trajectory::MincoS3 minco;
  ASSERT_TRUE(minco.reset(problem.head, problem.tail, static_cast<int>(result.durations.size())));
  ASSERT_TRUE(minco.generate(result.points, result.durations));
  const double total = minco.total_duration();
  for (double t = 0.0; t <= total; t += 0.002) {
    f(t, minco.evaluate(t, 0), minco.evaluate(t, 1), minco.evaluate(t, 2));
  }
}

JstpOptions deterministic_options() {
  JstpOptions options;
  options.time_cap_s = 30.0;  // iterations and tolerances end the solve, not the clock
  options.max_iterations = 300;
  return options;
}

// The cubic penalty is soft: it vanishes quadratically at its threshold, so the optimum settles
// a little inside it. Starting the penalty 0.08 m beyond d_thr_obs keeps the result outside
// d_thr_obs (the planner will add this margin; the safety check uses d_thr_obs itself).
constexpr double kPenaltyMargin = 0.08;

TEST(JstpBehaviour, SingleRobotPassesAStaticObstacleWithClearance) {
  JstpProblem problem = straight_problem({0.0, 0.0}, {4.0, 0.0}, 0.5, 8);
  const std::vector<Eigen::Vector2d> points = {{2.0, 0.05}};
  const double d_thr_obs = ObstacleTermOptions{}.d_thr_obs;
  ObstacleTermOptions with_margin;
  with_margin.d_thr_obs = d_thr_obs + kPenaltyMargin;
  ObstacleTerm obstacles(with_margin);
  obstacles.set_static_points(points);
  DynamicsTerm dynamics;
  problem.terms = {&obstacles, &dynamics};
  const Result<JstpResult> result = JstpSolver(deterministic_options()).solve(problem);
  ASSERT_TRUE(result.ok()) << result.error().message;
  double clearance = 1e9;
  sample(problem, *result,
         [&](double, const Eigen::Vector2d& p, const Eigen::Vector2d&, const Eigen::Vector2d&) {
           clearance = std::min(clearance, (p - points[0]).norm());
         });
  EXPECT_GE(clearance, d_thr_obs) << "clearance " << clearance;
}

// Robot B drives across robot A's straight path and reaches the crossing when A does; A plans
// against B's broadcast trajectory (distributed planning, paper Sec. IV-C) and keeps d_thr_wmr.
TEST(JstpBehaviour, TwoRobotsOnCrossingPathsKeepTheirDistance) {
  JstpProblem problem = straight_problem({0.0, 0.0}, {4.0, 0.0}, 0.5, 8);
  QuinticPiece crossing;  // B: from (2, -2) to (2, 2) at 0.5 m/s, at the crossing at t = 4 s
  crossing.duration = 8.0;
  crossing.coefficients.col(0) = Eigen::Vector2d(2.0, -2.0);
  crossing.coefficients.col(1) = Eigen::Vector2d(0.0, 0.5);
  PlannedTrajectory other;
  other.robot_id = 2;
  other.start_time = 0;
  other.pieces = {crossing};
  const std::vector<PlannedTrajectory> others = {other};
  const double d_thr_wmr = InterRobotTermOptions{}.d_thr_wmr;
  InterRobotTermOptions with_margin;
  with_margin.d_thr_wmr = d_thr_wmr + kPenaltyMargin;
  InterRobotTerm inter(with_margin);
  ASSERT_EQ(inter.set_robots(0, others), 1U);
  DynamicsTerm dynamics;
  problem.terms = {&inter, &dynamics};
  const Result<JstpResult> result = JstpSolver(deterministic_options()).solve(problem);
  ASSERT_TRUE(result.ok()) << result.error().message;
  double closest = 1e9;
  sample(problem, *result,
         [&](double t, const Eigen::Vector2d& p, const Eigen::Vector2d&, const Eigen::Vector2d&) {
           closest = std::min(closest, (p - other.position_at(from_seconds(t))).norm());
         });
  EXPECT_GE(closest, d_thr_wmr) << "closest " << closest;
}

TEST(JstpBehaviour, CurvatureStaysWithinItsLimit) {
  // A sharp bend forces curvature; P_dyn keeps it within kappa_max (5 % slack).
  JstpProblem problem = straight_problem({0.0, 0.0}, {2.0, 0.0}, 0.5, 6);
  problem.tail.col(0) = Eigen::Vector2d(2.0, 1.0);
  problem.tail.col(1) = Eigen::Vector2d(0.0, 0.5);
  DynamicsTerm dynamics;
  problem.terms = {&dynamics};
  const Result<JstpResult> result = JstpSolver(deterministic_options()).solve(problem);
  ASSERT_TRUE(result.ok()) << result.error().message;
  const double kappa_max = DynamicsTermOptions{}.max_curvature;
  double worst = 0.0;
  sample(problem, *result,
         [&](double, const Eigen::Vector2d&, const Eigen::Vector2d& v, const Eigen::Vector2d& a) {
           const double speed = v.norm();
           if (speed < 0.1) return;
           worst =
               std::max(worst, std::abs(v.x() * a.y() - v.y() * a.x()) / (speed * speed * speed));
         });
  EXPECT_LE(worst, 1.05 * kappa_max) << "curvature " << worst;
}

TEST(JstpBehaviour, JointBeatsSpatialWithObstacles) {
  JstpProblem problem = straight_problem({0.0, 0.0}, {4.0, 0.0}, 0.5, 8);
  const std::vector<Eigen::Vector2d> points = {{2.0, 0.05}};
  ObstacleTerm obstacles;
  obstacles.set_static_points(points);
  DynamicsTerm dynamics;
  problem.terms = {&obstacles, &dynamics};
  JstpOptions spatial = deterministic_options();
  spatial.optimize_durations = false;
  const Result<JstpResult> joint = JstpSolver(deterministic_options()).solve(problem);
  const Result<JstpResult> fixed = JstpSolver(spatial).solve(problem);
  ASSERT_TRUE(joint.ok() && fixed.ok());
  EXPECT_LT(joint->cost, fixed->cost);
}

}  // namespace
}  // namespace react::planning
