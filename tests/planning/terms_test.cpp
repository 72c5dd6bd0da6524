// The sampled penalty terms (terms.hpp). Heap allocations are counted by
// react_allocation_counter (tests/support), to check that evaluate() does not allocate.

#include "react/planning/terms.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <vector>

#include "allocation_counter.hpp"

namespace react::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr TimeNs kEgoStart = 1'700'000'000'000'000'000;  // an absolute time in ns

long allocations() { return test::heap_allocations(); }

// Component k of the state / gradient: 0-1 p, 2-3 v, 4-5 a, 6-7 j, 8 tau.
constexpr int kComponents = 9;
const char* const kNames[kComponents] = {"p.x", "p.y", "v.x", "v.y", "a.x",
                                         "a.y", "j.x", "j.y", "tau"};

double& component(SampleState& s, int k) {
  switch (k / 2) {
    case 0:
      return s.p[k % 2];
    case 1:
      return s.v[k % 2];
    case 2:
      return s.a[k % 2];
    case 3:
      return s.j[k % 2];
    default:
      return s.tau;
  }
}

double component(const SampleGradient& g, int k) {
  switch (k / 2) {
    case 0:
      return g.p[k % 2];
    case 1:
      return g.v[k % 2];
    case 2:
      return g.a[k % 2];
    case 3:
      return g.j[k % 2];
    default:
      return g.tau;
  }
}

// Central differences of g against the analytic partials. The relative error is measured
// against max(|analytic|, 1e-3 * the largest partial), so that components that are (nearly)
// zero are compared absolutely at that scale. Expects the penalty to be active (g > 0).
void expect_partials(const SampledTerm& term, const SampleState& state, double step = 1e-6,
                     double tolerance = 1e-5) {
  SampleGradient analytic;
  const double value = term.evaluate(state, analytic);
  ASSERT_TRUE(std::isfinite(value));
  ASSERT_GT(value, 0.0) << "pick a state where the penalty is active";
  double largest = 0.0;
  for (int k = 0; k < kComponents; ++k)
    largest = std::max(largest, std::abs(component(analytic, k)));
  ASSERT_GT(largest, 0.0);
  for (int k = 0; k < kComponents; ++k) {
    SampleState plus = state, minus = state;
    component(plus, k) += step;
    component(minus, k) -= step;
    SampleGradient unused;
    const double numeric =
        (term.evaluate(plus, unused) - term.evaluate(minus, unused)) / (2 * step);
    const double exact = component(analytic, k);
    const double scale = std::max(std::abs(exact), 1e-3 * largest);
    EXPECT_LE(std::abs(numeric - exact), tolerance * scale)
        << kNames[k] << ": numeric " << numeric << " analytic " << exact;
  }
}

void expect_zero(const SampleGradient& g) {
  for (int k = 0; k < kComponents; ++k) EXPECT_EQ(component(g, k), 0.0) << kNames[k];
}

SampleState make_state(Eigen::Vector2d p, double tau) {
  SampleState s;
  s.p = p;
  s.v = Eigen::Vector2d(0.4, 0.1);
  s.a = Eigen::Vector2d(0.2, -0.3);
  s.j = Eigen::Vector2d(1.0, 0.5);
  s.tau = tau;
  return s;
}

// A two-piece trajectory starting `offset_s` after the ego start, its position at local time
// `at_s` moved to `target` (the pieces need not join: the terms only evaluate them).
PlannedTrajectory make_trajectory(double offset_s, double at_s, const Eigen::Vector2d& target,
                                  double total_scale = 1.0) {
  PlannedTrajectory trajectory;
  trajectory.robot_id = 7;
  trajectory.start_time = kEgoStart + from_seconds(offset_s);
  QuinticPiece first;
  first.duration = 0.8 * total_scale;
  first.coefficients << 0.0, 0.5, 0.1, 0.02, -0.01, 0.001,  //
      0.1, 0.2, -0.05, 0.03, 0.004, -0.002;
  QuinticPiece second;
  second.duration = 1.5 * total_scale;
  second.coefficients << 0.42, 0.55, -0.08, 0.01, 0.002, -0.0005,  //
      0.24, 0.1, 0.06, -0.02, 0.003, 0.0001;
  trajectory.pieces = {first, second};
  const Eigen::Vector2d here = trajectory.position_at(trajectory.start_time + from_seconds(at_s));
  for (QuinticPiece& piece : trajectory.pieces) piece.coefficients.col(0) += target - here;
  return trajectory;
}

// --------------------------------------------------------------------------- TimedTrajectory

TEST(TimedTrajectory, MatchesPlannedTrajectory) {
  const PlannedTrajectory trajectory = make_trajectory(-0.3, 0.5, Eigen::Vector2d(1.0, 2.0));
  TimedTrajectory timed;
  ASSERT_TRUE(timed.assign(trajectory, kEgoStart));
  for (const double tau : {-1.0, -0.3, -0.1, 0.0, 0.2, 0.45, 0.5, 0.51, 1.3, 1.99, 2.1, 5.0}) {
    Eigen::Vector2d position, velocity;
    timed.evaluate(tau, position, velocity);
    const TimeNs t = kEgoStart + from_seconds(tau);
    EXPECT_LT((position - trajectory.position_at(t)).norm(), 1e-8) << tau;
    EXPECT_LT((velocity - trajectory.velocity_at(t)).norm(), 1e-8) << tau;
  }
}

TEST(TimedTrajectory, RejectsInvalidTrajectories) {
  TimedTrajectory timed;
  PlannedTrajectory empty;
  EXPECT_FALSE(timed.assign(empty, kEgoStart));
  PlannedTrajectory bad = make_trajectory(0.0, 0.0, Eigen::Vector2d::Zero());
  bad.pieces[1].coefficients(1, 3) = kNaN;
  EXPECT_FALSE(timed.assign(bad, kEgoStart));
  bad = make_trajectory(0.0, 0.0, Eigen::Vector2d::Zero());
  bad.pieces[0].duration = -1.0;
  EXPECT_FALSE(timed.assign(bad, kEgoStart));
  bad.pieces[0].duration = kInf;
  EXPECT_FALSE(timed.assign(bad, kEgoStart));
  bad.pieces.assign(PlannedTrajectory::kMaxPieces + 1, bad.pieces[1]);
  EXPECT_FALSE(timed.assign(bad, kEgoStart));
  EXPECT_FALSE(timed.valid());
}

TEST(TimedTrajectory, BoundsHoldEveryPosition) {
  const PlannedTrajectory trajectory = make_trajectory(-0.3, 0.5, Eigen::Vector2d(1.0, 2.0), 1.7);
  TimedTrajectory timed;
  ASSERT_TRUE(timed.assign(trajectory, kEgoStart));
  Eigen::Vector2d lowest = Eigen::Vector2d::Constant(kInf);
  Eigen::Vector2d highest = Eigen::Vector2d::Constant(-kInf);
  for (double tau = -1.0; tau <= 5.0; tau += 0.001) {
    Eigen::Vector2d position, velocity;
    timed.evaluate(tau, position, velocity);
    EXPECT_TRUE((position.array() >= timed.lower_bound().array()).all()) << tau;
    EXPECT_TRUE((position.array() <= timed.upper_bound().array()).all()) << tau;
    lowest = lowest.cwiseMin(position);
    highest = highest.cwiseMax(position);
  }
  // Not much larger than the curve's own extent (the control points of a smooth curve).
  EXPECT_LT((lowest - timed.lower_bound()).maxCoeff(), 0.25 * (highest - lowest).maxCoeff());
  EXPECT_LT((timed.upper_bound() - highest).maxCoeff(), 0.25 * (highest - lowest).maxCoeff());
}

// ------------------------------------------------------------------------------ ObstacleTerm

TEST(ObstacleTerm, PartialsMatchFiniteDifferences) {
  ObstacleTerm term({.weight = 10000.0, .d_thr_obs = 0.3});
  const double tau = 0.7, t0 = 0.25;
  const Eigen::Vector2d p(1.0, 2.0);
  // Two moving obstacles whose predictions at tau are near p, one far away, one static.
  std::vector<TrackedObstacle> obstacles(3);
  obstacles[0].velocity = Eigen::Vector2d(0.6, -0.2);
  obstacles[0].position = p + Eigen::Vector2d(0.15, 0.1) - obstacles[0].velocity * (t0 + tau);
  obstacles[0].radius = 0.1;
  obstacles[1].velocity = Eigen::Vector2d(-0.3, 0.5);
  obstacles[1].position = p + Eigen::Vector2d(-0.1, -0.2) - obstacles[1].velocity * (t0 + tau);
  obstacles[1].radius = 0.0;
  obstacles[2].position = Eigen::Vector2d(10.0, 10.0);
  obstacles[2].velocity = Eigen::Vector2d(1.0, 1.0);
  EXPECT_EQ(term.set_dynamic_obstacles(obstacles, t0), 3U);
  const std::vector<Eigen::Vector2d> points = {
      p + Eigen::Vector2d(0.2, -0.05), p + Eigen::Vector2d(0.25, 0.1), Eigen::Vector2d(-3.0, 0.0)};
  EXPECT_EQ(term.set_static_points(points), 3U);
  expect_partials(term, make_state(p, tau));

  SampleGradient gradient;
  EXPECT_GT(term.evaluate(make_state(p, tau), gradient), 0.0);
  EXPECT_NE(gradient.tau, 0.0);
  // Dynamic obstacles only, static only.
  term.set_static_points({});
  expect_partials(term, make_state(p, tau));
  term.set_dynamic_obstacles({}, 0.0);
  term.set_static_points(points);
  expect_partials(term, make_state(p, tau));
}

TEST(ObstacleTerm, ValueFollowsTheFormula) {
  const ObstacleTermOptions options{.weight = 2.0, .d_thr_obs = 0.3};
  ObstacleTerm term(options);
  const Eigen::Vector2d p(0.0, 0.0);
  // A static point at 0.2 and a farther one inside the threshold: only the nearest counts.
  const std::vector<Eigen::Vector2d> points = {Eigen::Vector2d(0.2, 0.0),
                                               Eigen::Vector2d(0.0, 0.25)};
  term.set_static_points(points);
  SampleGradient gradient;
  // weight * ((d_thr^2 - d^2) / d_thr^2)^3: the paper's cubic penalty, relative to the threshold.
  const double static_value = 2.0 * std::pow((0.09 - 0.04) / 0.09, 3);
  EXPECT_NEAR(term.evaluate(make_state(p, 0.0), gradient), static_value, 1e-15);

  // A dynamic obstacle of radius 0.1 at 0.35 (outside d_thr, inside d_thr + radius) at tau.
  TrackedObstacles tracked;
  tracked.stamp = kEgoStart - from_seconds(0.5);  // t0 = 0.5 s
  TrackedObstacle obstacle;
  obstacle.velocity = Eigen::Vector2d(0.0, 1.0);
  obstacle.position = Eigen::Vector2d(-0.35, -1.5);  // at y = 0 when t0 + tau = 1.5
  obstacle.radius = 0.1;
  tracked.obstacles = {obstacle};
  EXPECT_EQ(term.set_dynamic_obstacles(tracked, kEgoStart), 1U);
  term.set_static_points({});
  const double dynamic_value = 2.0 * std::pow((0.4 * 0.4 - 0.35 * 0.35) / (0.4 * 0.4), 3);
  EXPECT_NEAR(term.evaluate(make_state(p, 1.0), gradient), dynamic_value, 1e-15);
}

TEST(ObstacleTerm, ZeroWhenFarOrEmpty) {
  ObstacleTerm term;
  SampleGradient gradient;
  EXPECT_EQ(term.evaluate(make_state(Eigen::Vector2d(1.0, 1.0), 0.3), gradient), 0.0);
  expect_zero(gradient);
  const std::vector<Eigen::Vector2d> points = {Eigen::Vector2d(5.0, 5.0)};
  term.set_static_points(points);
  std::vector<TrackedObstacle> obstacles(1);
  obstacles[0].position = Eigen::Vector2d(-5.0, 1.0);
  obstacles[0].velocity = Eigen::Vector2d(0.0, 0.1);
  obstacles[0].radius = 0.2;
  term.set_dynamic_obstacles(obstacles, 0.1);
  EXPECT_EQ(term.evaluate(make_state(Eigen::Vector2d(1.0, 1.0), 0.3), gradient), 0.0);
  expect_zero(gradient);
  term.clear();
  EXPECT_EQ(term.num_static_points() + term.num_dynamic_obstacles(), 0U);
}

TEST(ObstacleTerm, NonFiniteInput) {
  ObstacleTerm term;
  std::vector<Eigen::Vector2d> points = {Eigen::Vector2d(kNaN, 0.0), Eigen::Vector2d(0.1, 0.0),
                                         Eigen::Vector2d(0.0, kInf)};
  EXPECT_EQ(term.set_static_points(points), 1U);
  std::vector<TrackedObstacle> obstacles(4);
  obstacles[0].position = Eigen::Vector2d(kNaN, 0.0);
  obstacles[1].velocity = Eigen::Vector2d(0.0, kInf);
  obstacles[2].radius = -0.1;
  obstacles[3].radius = kNaN;
  EXPECT_EQ(term.set_dynamic_obstacles(obstacles, 0.0), 0U);
  EXPECT_EQ(term.set_dynamic_obstacles(std::span<const TrackedObstacle>(obstacles.data(), 1), kNaN),
            0U);
  SampleGradient gradient;
  EXPECT_TRUE(std::isnan(term.evaluate(make_state(Eigen::Vector2d(kNaN, 0.0), 0.0), gradient)));
  EXPECT_TRUE(std::isnan(term.evaluate(make_state(Eigen::Vector2d::Zero(), kInf), gradient)));
  expect_zero(gradient);
  EXPECT_TRUE(std::isfinite(term.evaluate(make_state(Eigen::Vector2d::Zero(), 0.0), gradient)));
  EXPECT_THROW(ObstacleTerm({.weight = -1.0}), std::invalid_argument);
  EXPECT_THROW(ObstacleTerm({.d_thr_obs = 0.0}), std::invalid_argument);
  EXPECT_THROW(ObstacleTerm({.d_thr_obs = kNaN}), std::invalid_argument);
}

// ---------------------------------------------------------------------------- InterRobotTerm

TEST(InterRobotTerm, PartialsMatchFiniteDifferences) {
  InterRobotTerm term({.weight = 10000.0, .d_thr_wmr = 0.35, .inter_robot_b = 0.5});
  const double tau = 0.7;
  const Eigen::Vector2d p(1.0, 2.0);
  // Robot A started 0.3 s before the ego (local time 1.0: second piece), robot B starts 0.2 s
  // after it (local time 0.5: first piece); both moving and near p at tau. C is far away.
  const std::vector<PlannedTrajectory> others = {
      make_trajectory(-0.3, tau + 0.3, p + Eigen::Vector2d(0.1, 0.12)),
      make_trajectory(0.2, tau - 0.2, p + Eigen::Vector2d(-0.15, 0.05)),
      make_trajectory(0.0, tau, p + Eigen::Vector2d(3.0, 0.0))};
  EXPECT_EQ(term.set_robots(kEgoStart, others), 3U);
  expect_partials(term, make_state(p, tau));
  SampleGradient gradient;
  term.evaluate(make_state(p, tau), gradient);
  EXPECT_NE(gradient.tau, 0.0);
  for (const double b : {0.2, 1.0}) {
    InterRobotTerm other({.weight = 3.0, .d_thr_wmr = 0.4, .inter_robot_b = b});
    other.set_robots(kEgoStart, others);
    expect_partials(other, make_state(p, tau));
  }
}

TEST(InterRobotTerm, WorldFrameAnisotropicDistance) {
  InterRobotTerm term({.weight = 1.0, .d_thr_wmr = 0.35, .inter_robot_b = 0.5});
  const PlannedTrajectory other = make_trajectory(0.0, 0.5, Eigen::Vector2d::Zero());
  term.reset(kEgoStart);
  ASSERT_TRUE(term.add_robot(other));
  SampleGradient gradient;
  // 0.3 m along y counts as 0.15 m; 0.3 m along x as 0.3 m.
  EXPECT_NEAR(term.evaluate(make_state(Eigen::Vector2d(0.0, 0.3), 0.5), gradient),
              std::pow((0.35 * 0.35 - 0.15 * 0.15) / (0.35 * 0.35), 3), 1e-12);
  EXPECT_NEAR(term.evaluate(make_state(Eigen::Vector2d(0.3, 0.0), 0.5), gradient),
              std::pow((0.35 * 0.35 - 0.3 * 0.3) / (0.35 * 0.35), 3), 1e-12);
  // 0.5 m along y counts as 0.25 m: still active; 0.5 m along x is not.
  EXPECT_GT(term.evaluate(make_state(Eigen::Vector2d(0.0, 0.5), 0.5), gradient), 0.0);
  gradient.set_zero();
  EXPECT_EQ(term.evaluate(make_state(Eigen::Vector2d(0.5, 0.0), 0.5), gradient), 0.0);
  expect_zero(gradient);
}

// A robot added with room r is kept d_thr_wmr + r away: 0.5 m along x is beyond 0.35 m but
// within 0.35 + 0.25 m, with the same cubic hinge at the larger threshold.
TEST(InterRobotTerm, ARobotGivenRoomIsKeptFarther) {
  InterRobotTerm term({.weight = 1.0, .d_thr_wmr = 0.35, .inter_robot_b = 0.5});
  const PlannedTrajectory other = make_trajectory(0.0, 0.5, Eigen::Vector2d::Zero());
  term.reset(kEgoStart);
  ASSERT_TRUE(term.add_robot(other, 0.25));
  SampleGradient gradient;
  EXPECT_NEAR(term.evaluate(make_state(Eigen::Vector2d(0.5, 0.0), 0.5), gradient),
              std::pow((0.6 * 0.6 - 0.5 * 0.5) / (0.6 * 0.6), 3), 1e-12);
  EXPECT_LT(gradient.p.x(), 0.0);  // the cost falls farther away
  expect_partials(term, make_state(Eigen::Vector2d(0.45, 0.1), 0.5));
  EXPECT_FALSE(term.add_robot(other, -0.1));
  EXPECT_FALSE(term.add_robot(other, std::nan("")));
  EXPECT_EQ(term.num_robots(), 1U);
}

TEST(InterRobotTerm, EndedTrajectoryHoldsItsLastPoint) {
  InterRobotTerm term({.weight = 5.0, .d_thr_wmr = 0.35, .inter_robot_b = 0.5});
  // Started 5 s before the ego trajectory and 2.3 s long: ended.
  const PlannedTrajectory ended = make_trajectory(-5.0, 1.0, Eigen::Vector2d(2.0, 1.0));
  term.reset(kEgoStart);
  ASSERT_TRUE(term.add_robot(ended));
  const Eigen::Vector2d last = ended.position_at(ended.end_time() + 1);
  EXPECT_EQ(ended.velocity_at(ended.end_time() + 1), Eigen::Vector2d::Zero());
  const Eigen::Vector2d p = last + Eigen::Vector2d(0.1, -0.2);
  const double expected = 5.0 * std::pow((0.35 * 0.35 - (0.01 + 0.25 * 0.04)) / (0.35 * 0.35), 3);
  for (const double tau : {0.0, 0.4, 3.0}) {
    SampleGradient gradient;
    EXPECT_NEAR(term.evaluate(make_state(p, tau), gradient), expected, 1e-12);
    EXPECT_EQ(gradient.tau, 0.0);
    EXPECT_NE(gradient.p.norm(), 0.0);
  }
}

TEST(InterRobotTerm, ZeroWhenFarOrEmpty) {
  InterRobotTerm term;
  SampleGradient gradient;
  term.reset(kEgoStart);
  EXPECT_EQ(term.evaluate(make_state(Eigen::Vector2d(1.0, 1.0), 0.3), gradient), 0.0);
  expect_zero(gradient);
  const std::vector<PlannedTrajectory> far = {
      make_trajectory(0.1, 0.2, Eigen::Vector2d(4.0, 1.0)),
      make_trajectory(-0.1, 0.4, Eigen::Vector2d(1.0, -4.0))};
  EXPECT_EQ(term.set_robots(kEgoStart, far), 2U);
  EXPECT_EQ(term.evaluate(make_state(Eigen::Vector2d(1.0, 1.0), 0.3), gradient), 0.0);
  expect_zero(gradient);
}

TEST(InterRobotTerm, RobotsBeyondReachChangeNothing) {
  // A robot whose whole trajectory is out of reach is skipped without being evaluated: the value
  // and the gradient are bit for bit those without it.
  const InterRobotTermOptions options{.weight = 10000.0, .d_thr_wmr = 0.43, .inter_robot_b = 0.7};
  const Eigen::Vector2d p(1.0, 2.0);
  const double tau = 0.7;
  const PlannedTrajectory near = make_trajectory(-0.3, tau + 0.3, p + Eigen::Vector2d(0.1, 0.12));
  InterRobotTerm alone(options), crowded(options);
  alone.set_robots(kEgoStart, std::vector<PlannedTrajectory>{near});
  std::vector<PlannedTrajectory> others{near};
  for (const Eigen::Vector2d& away : {Eigen::Vector2d(3.0, 0.0), Eigen::Vector2d(0.0, -2.5),
                                      Eigen::Vector2d(-0.9, 0.0), Eigen::Vector2d(0.0, 0.95)}) {
    others.push_back(make_trajectory(0.0, tau, p + away));
  }
  ASSERT_EQ(crowded.set_robots(kEgoStart, others), 5U);
  for (const double dy : {-0.2, 0.0, 0.05, 0.2}) {
    const SampleState state = make_state(p + Eigen::Vector2d(0.0, dy), tau);
    SampleGradient g_alone, g_crowded;
    EXPECT_EQ(alone.evaluate(state, g_alone), crowded.evaluate(state, g_crowded)) << dy;
    EXPECT_EQ(g_alone.p, g_crowded.p) << dy;
    EXPECT_EQ(g_alone.tau, g_crowded.tau) << dy;
  }
  // One whose box covers p counts as before.
  InterRobotTerm close(options);
  close.set_robots(kEgoStart, std::vector<PlannedTrajectory>{
                                  make_trajectory(0.0, tau, p + Eigen::Vector2d(0.2, 0.0))});
  SampleGradient gradient;
  EXPECT_GT(close.evaluate(make_state(p, tau), gradient), 0.0);
}

TEST(InterRobotTerm, NonFiniteInput) {
  InterRobotTerm term;
  term.reset(kEgoStart);
  PlannedTrajectory bad = make_trajectory(0.0, 0.0, Eigen::Vector2d::Zero());
  bad.pieces[0].coefficients(0, 0) = kNaN;
  EXPECT_FALSE(term.add_robot(bad));
  EXPECT_FALSE(term.add_robot(PlannedTrajectory{}));
  EXPECT_TRUE(term.add_robot(make_trajectory(0.0, 0.0, Eigen::Vector2d::Zero())));
  EXPECT_EQ(term.num_robots(), 1U);
  SampleGradient gradient;
  EXPECT_TRUE(std::isnan(term.evaluate(make_state(Eigen::Vector2d(0.0, kNaN), 0.0), gradient)));
  EXPECT_TRUE(std::isnan(term.evaluate(make_state(Eigen::Vector2d::Zero(), kNaN), gradient)));
  expect_zero(gradient);
  EXPECT_THROW(InterRobotTerm({.inter_robot_b = 0.0}), std::invalid_argument);
  EXPECT_THROW(InterRobotTerm({.inter_robot_b = 1.5}), std::invalid_argument);
  EXPECT_THROW(InterRobotTerm({.d_thr_wmr = -0.1}), std::invalid_argument);
  EXPECT_THROW(InterRobotTerm({.weight = kInf}), std::invalid_argument);
}

// ------------------------------------------------------------------------------ DynamicsTerm

SampleState dynamics_state(Eigen::Vector2d v, Eigen::Vector2d a) {
  SampleState s = make_state(Eigen::Vector2d(0.3, -0.2), 0.4);
  s.v = v;
  s.a = a;
  return s;
}

TEST(DynamicsTerm, PartialsMatchFiniteDifferences) {
  const DynamicsTermOptions options{.weight = 1000.0,
                                    .max_speed = 1.0,
                                    .max_acceleration = 2.0,
                                    .max_curvature = 3.0,
                                    .curvature_speed_epsilon = 0.05};
  const DynamicsTerm term(options);
  // Speed only (no curvature: a parallel to v).
  expect_partials(term, dynamics_state({1.1, 0.3}, {0.2, 0.06}));
  // Acceleration only (a parallel to v, within speed).
  expect_partials(term, dynamics_state({0.6, 0.2}, {1.9, 0.7}));
  // Curvature only: kappa = 0.5 * 1.2 / (0.25 + 0.0025)^1.5 ~ 4.7 > 3.
  expect_partials(term, dynamics_state({0.5, 0.0}, {0.0, 1.2}));
  // All three, and a curvature of the other sign.
  expect_partials(term, dynamics_state({1.05, -0.2}, {-1.0, -2.0}));
  // Low speed, in the regularised regime.
  expect_partials(term, dynamics_state({0.03, 0.01}, {0.1, 0.4}), 1e-8);
  // Without regularisation.
  DynamicsTermOptions exact = options;
  exact.curvature_speed_epsilon = 0.0;
  const DynamicsTerm exact_term(exact);
  expect_partials(exact_term, dynamics_state({0.5, 0.1}, {-0.3, 0.9}));
  SampleGradient gradient;
  const SampleState s = dynamics_state({0.5, 0.1}, {-0.3, 0.9});
  const double kappa = (0.5 * 0.9 - 0.1 * -0.3) / std::pow(0.26, 1.5);
  EXPECT_NEAR(exact_term.evaluate(s, gradient), 1000.0 * std::pow((kappa * kappa - 9.0) / 9.0, 3),
              1e-9 * exact_term.evaluate(s, gradient));
}

TEST(DynamicsTerm, LinearBeyondTwiceTheSquaredLimit) {
  // Speed 2 m/s against 1 m/s: s = (4 - 1) / 1 = 3 > 1, where the penalty continues as 3 s - 2
  // (C^1 at s = 1), so that a wild guess does not cost 1e15.
  const DynamicsTermOptions options{.weight = 1000.0,
                                    .max_speed = 1.0,
                                    .max_acceleration = 2.0,
                                    .max_curvature = 3.0,
                                    .curvature_speed_epsilon = 0.05};
  const DynamicsTerm term(options);
  SampleGradient gradient;
  EXPECT_NEAR(term.evaluate(dynamics_state({2.0, 0.0}, {0.0, 0.0}), gradient), 1000.0 * 7.0, 1e-9);
  expect_partials(term, dynamics_state({2.0, 0.3}, {0.1, 0.0}));
  // Continuous at s = 1 (speed sqrt(2)): both branches give 1.
  SampleGradient unused;
  const double below = term.evaluate(dynamics_state({std::sqrt(2.0) - 1e-9, 0.0}, {0, 0}), unused);
  const double above = term.evaluate(dynamics_state({std::sqrt(2.0) + 1e-9, 0.0}, {0, 0}), unused);
  EXPECT_NEAR(below, 1000.0, 1e-4);
  EXPECT_NEAR(above, 1000.0, 1e-4);
}

TEST(DynamicsTerm, ZeroWithinLimits) {
  const DynamicsTerm term;
  for (const auto& [v, a] : {std::pair{Eigen::Vector2d(0.9, 0.3), Eigen::Vector2d(1.0, -1.0)},
                             std::pair{Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 0.0)},
                             std::pair{Eigen::Vector2d(-0.5, 0.0), Eigen::Vector2d(0.0, 0.5)}}) {
    SampleGradient gradient;
    EXPECT_EQ(term.evaluate(dynamics_state(v, a), gradient), 0.0);
    expect_zero(gradient);
  }
}

TEST(DynamicsTerm, CurvatureAtNearZeroSpeedIsDefined) {
  for (const double eps : {0.05, 0.0}) {
    DynamicsTermOptions options;
    options.curvature_speed_epsilon = eps;
    const DynamicsTerm term(options);
    for (const double speed : {0.0, 1e-300, 1e-12, 1e-6, 1e-3}) {
      SampleGradient gradient;
      const double value = term.evaluate(dynamics_state({speed, 0.0}, {0.0, 1.0}), gradient);
      if (eps == 0.0 && speed > 0.0) continue;  // the exact curvature diverges (may be inf)
      EXPECT_TRUE(std::isfinite(value)) << eps << " " << speed;
      EXPECT_TRUE(gradient.v.allFinite() && gradient.a.allFinite()) << eps << " " << speed;
      if (speed == 0.0) {
        EXPECT_EQ(value, 0.0);
        expect_zero(gradient);
      }
    }
  }
  // A sideways acceleration at low speed is penalised (with the default eps).
  const DynamicsTerm term;
  SampleGradient gradient;
  EXPECT_GT(term.evaluate(dynamics_state({0.05, 0.0}, {0.0, 1.0}), gradient), 0.0);
}

TEST(DynamicsTerm, NonFiniteInput) {
  const DynamicsTerm term;
  SampleGradient gradient;
  EXPECT_TRUE(std::isnan(term.evaluate(dynamics_state({kNaN, 0.0}, {0.0, 0.0}), gradient)));
  EXPECT_TRUE(std::isnan(term.evaluate(dynamics_state({0.0, 0.0}, {0.0, kInf}), gradient)));
  expect_zero(gradient);
  EXPECT_THROW(DynamicsTerm({.max_speed = 0.0}), std::invalid_argument);
  EXPECT_THROW(DynamicsTerm({.max_acceleration = kNaN}), std::invalid_argument);
  EXPECT_THROW(DynamicsTerm({.max_curvature = -1.0}), std::invalid_argument);
  EXPECT_THROW(DynamicsTerm({.curvature_speed_epsilon = -0.1}), std::invalid_argument);
}

// ----------------------------------------------------------------------------- FormationTerm

formation::Positions desired_square() {
  formation::Positions desired(2, 4);
  desired << 0.0, 1.0, 0.0, 1.0,  //
      0.0, 0.0, 1.0, 1.0;
  return desired;
}

// A formation term for the square with the ego in column 1 and the others moving near their
// places at tau (perturbed), their trajectories on different pieces.
FormationTerm square_term(const FormationTermOptions& options, double tau) {
  FormationTerm term(desired_square(), 1, options);
  term.reset(kEgoStart);
  EXPECT_FALSE(term.ready());
  EXPECT_TRUE(term.set_robot(0, make_trajectory(-0.3, tau + 0.3, {0.05, -0.1})));
  EXPECT_FALSE(term.ready());
  EXPECT_TRUE(term.set_robot(2, make_trajectory(0.2, tau - 0.2, {-0.1, 1.15})));
  EXPECT_TRUE(term.set_robot(3, make_trajectory(0.0, tau, {1.2, 0.9})));
  EXPECT_TRUE(term.ready());
  return term;
}

TEST(FormationTerm, PartialsMatchFiniteDifferences) {
  const double tau = 0.7;
  for (const auto kind :
       {formation::LaplacianKind::kNormalized, formation::LaplacianKind::kPlain}) {
    for (const double f_max : {kInf, 1.0, 0.01}) {
      FormationTermOptions options;
      options.weight = 100.0;
      options.formation = {kind, 1.5};
      options.f_max = f_max;
      const FormationTerm term = square_term(options, tau);
      const SampleState s = make_state(Eigen::Vector2d(1.3, 0.2), tau);
      SCOPED_TRACE(testing::Message() << formation::to_string(kind) << " f_max " << f_max);
      expect_partials(term, s);
      SampleGradient gradient;
      term.evaluate(s, gradient);
      EXPECT_NE(gradient.tau, 0.0);
      EXPECT_EQ(gradient.v, Eigen::Vector2d::Zero());
    }
  }
}

TEST(FormationTerm, ValueAndSaturation) {
  const double tau = 0.7;
  FormationTermOptions options;
  options.f_max = kInf;
  const FormationTerm exact = square_term(options, tau);
  options.f_max = 0.5;
  const FormationTerm bounded = square_term(options, tau);
  // Direct f_e at the same positions.
  formation::Positions positions(2, 4);
  positions.col(0) << 0.05, -0.1;
  positions.col(1) << 1.3, 0.2;
  positions.col(2) << -0.1, 1.15;
  positions.col(3) << 1.2, 0.9;
  const formation::FormationError error(desired_square(), options.formation);
  const double f = error.value(positions);
  SampleGradient gradient;
  const SampleState s = make_state(positions.col(1), tau);
  EXPECT_NEAR(exact.evaluate(s, gradient), 100.0 * f, 1e-6 * f);  // targets placed to 1 ns
  EXPECT_NEAR(bounded.evaluate(s, gradient), 100.0 * f / (1.0 + f / 0.5), 1e-6 * f);
  // Far off its place, the bounded term stays below weight * f_max.
  for (const double x : {3.0, 30.0, 3000.0}) {
    SampleGradient g;
    const double value = bounded.evaluate(make_state(Eigen::Vector2d(x, -x), tau), g);
    EXPECT_LT(value, 100.0 * 0.5);
    EXPECT_TRUE(g.p.allFinite());
  }
}

TEST(FormationTerm, ZeroAtTheDesiredFormationAndWhenNotReady) {
  const formation::Positions desired = desired_square();
  FormationTerm term(desired, 2);
  SampleGradient gradient;
  // Not ready: no others.
  term.reset(kEgoStart);
  EXPECT_EQ(term.evaluate(make_state(Eigen::Vector2d(5.0, 5.0), 0.3), gradient), 0.0);
  expect_zero(gradient);
  // Others holding their (translated) desired places: ended trajectories.
  const Eigen::Vector2d shift(2.0, -1.0);
  for (const int u : {0, 1, 3}) {
    EXPECT_TRUE(term.set_robot(u, make_trajectory(-10.0, 10.0, desired.col(u) + shift)));
  }
  EXPECT_FALSE(term.set_robot(2, make_trajectory(0.0, 0.0, Eigen::Vector2d::Zero())));  // ego
  EXPECT_FALSE(term.set_robot(4, make_trajectory(0.0, 0.0, Eigen::Vector2d::Zero())));
  EXPECT_FALSE(term.set_robot(-1, make_trajectory(0.0, 0.0, Eigen::Vector2d::Zero())));
  ASSERT_TRUE(term.ready());
  const double value = term.evaluate(make_state(desired.col(2) + shift, 0.3), gradient);
  EXPECT_NEAR(value, 0.0, 1e-20);
  EXPECT_LT(gradient.p.norm(), 1e-9);
  EXPECT_EQ(gradient.tau, 0.0);  // ended trajectories: velocity zero
  // One robot alone.
  const FormationTerm alone(formation::Positions::Zero(2, 1), 0);
  EXPECT_TRUE(alone.ready());
  gradient.set_zero();
  EXPECT_EQ(alone.evaluate(make_state(Eigen::Vector2d(1.0, 1.0), 0.0), gradient), 0.0);
  expect_zero(gradient);
}

TEST(FormationTerm, NonFiniteInput) {
  FormationTerm term = square_term({}, 0.7);
  PlannedTrajectory bad = make_trajectory(0.0, 0.0, Eigen::Vector2d::Zero());
  bad.pieces[1].duration = kNaN;
  SampleGradient gradient;
  EXPECT_TRUE(std::isnan(term.evaluate(make_state(Eigen::Vector2d(kInf, 0.0), 0.7), gradient)));
  EXPECT_TRUE(std::isnan(term.evaluate(make_state(Eigen::Vector2d::Zero(), kNaN), gradient)));
  expect_zero(gradient);
  EXPECT_FALSE(term.set_robot(3, bad));
  EXPECT_FALSE(term.ready());
  EXPECT_THROW(FormationTerm(desired_square(), 4), std::invalid_argument);
  EXPECT_THROW(FormationTerm(desired_square(), -1), std::invalid_argument);
  EXPECT_THROW(FormationTerm(desired_square(), 0, {.f_max = 0.0}), std::invalid_argument);
  EXPECT_THROW(FormationTerm(desired_square(), 0, {.weight = -1.0}), std::invalid_argument);
  formation::Positions nan_desired = desired_square();
  nan_desired(0, 0) = kNaN;
  EXPECT_THROW(FormationTerm(nan_desired, 0), std::invalid_argument);
}

// ------------------------------------------------------------------------------- Allocation

TEST(Terms, CountingWorks) {
  const long before = allocations();
  const Eigen::MatrixXd heap = Eigen::MatrixXd::Ones(16, 16);
  EXPECT_GT(allocations(), before);
  EXPECT_EQ(heap.sum(), 256.0);
}

TEST(Terms, EvaluateDoesNotAllocateAndIsDeterministic) {
  const double tau = 0.7;
  ObstacleTerm obstacle_term;
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 100; ++i) points.emplace_back(0.01 * i, 0.5);
  obstacle_term.set_static_points(points);
  std::vector<TrackedObstacle> obstacles(5);
  for (int i = 0; i < 5; ++i) {
    obstacles[static_cast<std::size_t>(i)].position = Eigen::Vector2d(0.2 * i, 0.0);
    obstacles[static_cast<std::size_t>(i)].velocity = Eigen::Vector2d(0.1, 0.1 * i);
  }
  obstacle_term.set_dynamic_obstacles(obstacles, 0.1);
  InterRobotTerm inter_term;
  const std::vector<PlannedTrajectory> others = {make_trajectory(-0.3, 1.0, {0.3, 0.3}),
                                                 make_trajectory(0.2, 0.5, {0.5, 0.4})};
  inter_term.set_robots(kEgoStart, others);
  const DynamicsTerm dynamics_term;
  const FormationTerm formation_term = square_term({}, tau);
  const std::array<const SampledTerm*, 4> terms = {&obstacle_term, &inter_term, &dynamics_term,
                                                   &formation_term};

  std::array<double, 4> first{};
  const long before = allocations();
  for (int round = 0; round < 2; ++round) {
    for (std::size_t t = 0; t < terms.size(); ++t) {
      double sum = 0.0;
      for (int i = 0; i < 200; ++i) {
        SampleState s = make_state(Eigen::Vector2d(0.005 * i, 0.3), 0.01 * i);
        s.v = Eigen::Vector2d(1.2, 0.1 * i);
        SampleGradient gradient;
        sum += terms[t]->evaluate(s, gradient) + gradient.p.sum() + gradient.v.sum() +
               gradient.a.sum() + gradient.tau;
      }
      if (round == 0) {
        first[t] = sum;
      } else {
        EXPECT_EQ(sum, first[t]) << t;  // deterministic
      }
      EXPECT_TRUE(std::isfinite(sum));
    }
  }
  EXPECT_EQ(allocations(), before);
  // Re-setting data of no larger size reuses the storage.
  const long before_reset = allocations();
  inter_term.set_robots(kEgoStart + 1, others);
  obstacle_term.set_dynamic_obstacles(obstacles, 0.2);
  obstacle_term.set_static_points(points);
  EXPECT_EQ(allocations(), before_reset);
}

}  // namespace
}  // namespace react::planning
