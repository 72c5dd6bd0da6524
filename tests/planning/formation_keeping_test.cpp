// Formation maintenance on free road (paper Sec. IV, Fig. formation maintenance): seven robots
// in the interlaced three-column formation, each running its own RobotPlanner against the
// others' latest trajectories (distributed, as on the robots), start a little out of formation
// and keep f_e small while the formation drives on.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "react/formation/formation_error.hpp"
#include "react/formation/interlaced.hpp"
#include "react/planning/planner.hpp"

namespace react::planning {
namespace {

constexpr TimeNs kCycle = 50'000'000;   // 20 Hz
constexpr TimeNs kSample = 10'000'000;  // executed-path sampling step
constexpr double kSpeed = 0.3;          // formation speed along +x [m/s]
constexpr int kRobots = 7;
constexpr int kCycles = 100;  // 5 s

struct FreeRoadRun {
  double initial_error = 0.0;
  double final_error = 0.0;  // mean over the last second
  double max_error_after_two_seconds = 0.0;
  double min_robot_distance = 1e9;
  int fallbacks = 0;
  int planned = 0;
};

FreeRoadRun run_free_road() {
  const formation::InterlacedGenerator generator{formation::InterlacedOptions{}};
  const auto layout = generator.layout(kRobots, 3);
  EXPECT_TRUE(layout.ok());
  const Eigen::Matrix2Xd offsets = layout->offsets();
  const formation::FormationError error(offsets);
  const auto centre = [](TimeNs t) { return Eigen::Vector2d(kSpeed * to_seconds(t), 0.0); };

  RobotPlannerOptions options;
  options.solver.time_cap_s = 1.0;  // iterations end the solve, not a loaded machine's clock
  std::vector<RobotPlanner> planners;
  std::vector<PlannedTrajectory> latest(kRobots);
  std::vector<Eigen::Vector2d> p(kRobots), v(kRobots, Eigen::Vector2d(kSpeed, 0.0)),
      a(kRobots, Eigen::Vector2d::Zero());
  Eigen::Matrix2Xd positions(2, kRobots);
  for (int i = 0; i < kRobots; ++i) {
    options.robot_id = static_cast<RobotId>(i + 1);
    planners.emplace_back(options);
    // Out of formation by up to 8 cm, a different direction per robot.
    const double angle = 2.0 * M_PI * i / kRobots;
    p[i] = centre(0) + offsets.col(i) + 0.08 * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    positions.col(i) = p[i];
    QuinticPiece piece;  // the plan broadcast before the first cycle: straight on
    piece.duration = options.horizon_s;
    piece.coefficients.col(0) = p[i];
    piece.coefficients.col(1) = v[i];
    latest[i].robot_id = options.robot_id;
    latest[i].pieces = {piece};
  }

  FreeRoadRun run;
  run.initial_error = error.value(positions);
  double last_second_sum = 0.0;
  int last_second_count = 0;
  std::vector<PlannedTrajectory> next(kRobots), others;
  std::vector<const PlannedTrajectory*> by_column(kRobots);
  for (int cycle = 0; cycle < kCycles; ++cycle) {
    const TimeNs now = cycle * kCycle;
    for (int i = 0; i < kRobots; ++i) {
      others.clear();
      for (int u = 0; u < kRobots; ++u) {
        if (u != i) others.push_back(latest[u]);
        by_column[u] = u == i ? nullptr : &latest[u];
      }
      PlannerInput input;
      input.now = now;
      input.position = p[i];
      input.velocity = v[i];
      input.acceleration = a[i];
      input.goal_position = centre(now + from_seconds(options.horizon_s)) + offsets.col(i);
      input.goal_velocity = Eigen::Vector2d(kSpeed, 0.0);
      input.others = &others;
      input.formation_offsets = &offsets;
      input.formation_index = i;
      input.formation_trajectories = by_column;
      const Result<PlannerOutput> out = planners[i].plan(input);
      EXPECT_TRUE(out.ok()) << out.error().message;
      if (!out.ok()) return run;
      ++run.planned;
      if (out->plan.outcome != PlanOutcome::kOptimized) ++run.fallbacks;
      next[i] = out->plan.trajectory;
    }
    for (TimeNs t = now; t <= now + kCycle; t += kSample) {
      for (int i = 0; i < kRobots; ++i) positions.col(i) = next[i].position_at(t);
      for (int i = 0; i < kRobots; ++i) {
        for (int u = i + 1; u < kRobots; ++u) {
          run.min_robot_distance =
              std::min(run.min_robot_distance, (positions.col(i) - positions.col(u)).norm());
        }
      }
    }
    for (int i = 0; i < kRobots; ++i) {
      p[i] = next[i].position_at(now + kCycle);
      v[i] = next[i].velocity_at(now + kCycle);
      a[i] = next[i].acceleration_at(now + kCycle);
      positions.col(i) = p[i];
    }
    const double fe = error.value(positions);
    if (cycle >= 40)
      run.max_error_after_two_seconds = std::max(run.max_error_after_two_seconds, fe);
    if (cycle >= kCycles - 20) {
      last_second_sum += fe;
      ++last_second_count;
    }
    latest.swap(next);
  }
  run.final_error = last_second_sum / last_second_count;
  return run;
}

TEST(FormationKeeping, SevenRobotsKeepTheFormationErrorSmallOnFreeRoad) {
  const FreeRoadRun run = run_free_road();
  ASSERT_EQ(run.planned, kRobots * kCycles);
  RecordProperty("initial_error", std::to_string(run.initial_error));
  RecordProperty("final_error", std::to_string(run.final_error));
  // The robots converge into the formation and stay there.
  EXPECT_GT(run.initial_error, 0.01);
  EXPECT_LT(run.final_error, 0.1 * run.initial_error)
      << "f_e " << run.initial_error << " -> " << run.final_error;
  EXPECT_LT(run.max_error_after_two_seconds, 0.25 * run.initial_error);
  // Without ever coming closer than d_thr_wmr, and (free road) with the optimised plans used.
  EXPECT_GE(run.min_robot_distance, RobotPlannerOptions{}.d_thr_wmr);
  EXPECT_LE(run.fallbacks, run.planned / 20) << run.fallbacks << " safety fallbacks";
}

}  // namespace
}  // namespace react::planning
