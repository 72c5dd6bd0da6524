// The in-process harness on the paper's convergence scenario (Sec. V-C 1): seven robots from
// scattered starts converge into the interlaced three-column formation and reach the goal, with
// the same libraries as the processes, in simulated time.

#include "react/experiment/experiment.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace react::experiment {
namespace {

const std::filesystem::path kConfig = std::filesystem::path(REACT_SOURCE_DIR) / "config";

ExperimentOptions options() {
  ExperimentOptions o;
  o.planner = config::load_planner(kConfig / "planner.yaml");
  o.vehicle = config::load_vehicle(kConfig / "vehicle.yaml");
  return o;
}

TEST(Experiment, ConvergenceReachesTheGoalInFormationWithoutCollisions) {
  const config::ScenarioConfig scenario =
      config::load_scenario(kConfig / "scenarios" / "convergence.yaml");
  const Result<ExperimentResult> first = run_experiment(scenario, options());
  ASSERT_TRUE(first.ok()) << first.error().message;
  const ExperimentResult& r = *first;
  EXPECT_TRUE(r.goal_reached);
  EXPECT_LT(r.time_to_goal_s, scenario.duration_s);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.min_robot_distance, 0.35);  // d_thr_wmr
  EXPECT_GE(r.min_obstacle_clearance, 0.0);
  EXPECT_LT(r.mean_formation_error, 0.05);
  EXPECT_EQ(r.assignment_conflicts, 0);
  EXPECT_GT(r.planning_cycles, 0);

  // Deterministic: the same run gives the same metrics (only the wall-clock plan times differ).
  const Result<ExperimentResult> second = run_experiment(scenario, options());
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(second->time_to_goal_s, r.time_to_goal_s);
  EXPECT_EQ(second->max_formation_error, r.max_formation_error);
  EXPECT_EQ(second->mean_formation_error, r.mean_formation_error);
  EXPECT_EQ(second->min_robot_distance, r.min_robot_distance);
  EXPECT_EQ(second->safety_fallbacks, r.safety_fallbacks);
}

// Sec. V-C 4: three columns to two through the 1.6 m narrowing and back to three, with the
// crossing obstacle. Both transitions happen, conflict-free, nobody touches anybody or anything,
// and the formation reaches the goal (robots that end up ahead of their new slots back up to
// them: the tracking controller reverses along a trajectory that runs behind the robot).
TEST(Experiment, TransitionChangesColumnsTwiceAndReachesTheGoalWithoutCollisions) {
  const config::ScenarioConfig scenario =
      config::load_scenario(kConfig / "scenarios" / "transition.yaml");
  const Result<ExperimentResult> result = run_experiment(scenario, options());
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_TRUE(result->goal_reached);
  EXPECT_EQ(result->formation_changes, 2);
  EXPECT_EQ(result->assignment_conflicts, 0);
  EXPECT_EQ(result->collisions, 0);
  EXPECT_GT(result->min_robot_distance, 0.3);
  EXPECT_GT(result->min_obstacle_clearance, 0.0);
}

// Sec. V-C 2: five robots through the dense obstacle field, seen only by their LiDARs. Robots
// whose straight way is blocked get round along the guide path instead of stopping beside an
// obstacle, and the formation reaches the goal without touching anything.
TEST(Experiment, ObstacleRichReachesTheGoalWithoutCollisions) {
  const config::ScenarioConfig scenario =
      config::load_scenario(kConfig / "scenarios" / "obstacle_rich.yaml");
  const Result<ExperimentResult> result = run_experiment(scenario, options());
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_TRUE(result->goal_reached);
  EXPECT_EQ(result->collisions, 0);
  EXPECT_GT(result->min_robot_distance, 0.3);
  EXPECT_GT(result->min_obstacle_clearance, 0.0);
  EXPECT_EQ(result->assignment_conflicts, 0);
}

TEST(Experiment, ABadScenarioIsAnErrorNotACrash) {
  config::ScenarioConfig scenario =
      config::load_scenario(kConfig / "scenarios" / "convergence.yaml");
  scenario.map_file = kConfig / "maps" / "does_not_exist.yaml";
  const Result<ExperimentResult> result = run_experiment(scenario, options());
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find("does_not_exist"), std::string::npos)
      << result.error().message;
}

}  // namespace
}  // namespace react::experiment
