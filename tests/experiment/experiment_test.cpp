// The in-process harness on the paper's convergence scenario (Sec. V-C 1): seven robots from
// scattered starts converge into the interlaced three-column formation and reach the goal, with
// the same libraries as the processes, in simulated time.

#include "react/experiment/experiment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "shipped_options.hpp"

namespace react::experiment {
namespace {

using test::kConfig;
using test::shipped_options;

// At the goal, conflict-free, nobody touching anybody (0.3 m between robots) or anything.
void expect_clean_run(const ExperimentResult& r) {
  EXPECT_TRUE(r.goal_reached);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.assignment_conflicts, 0);
  EXPECT_GT(r.min_robot_distance, 0.3);
  EXPECT_GT(r.min_obstacle_clearance, 0.0);
}

TEST(Experiment, ConvergenceReachesTheGoalInFormationWithoutCollisions) {
  const config::ScenarioConfig scenario =
      config::load_scenario(kConfig / "scenarios" / "convergence.yaml");
  const Result<ExperimentResult> first = run_experiment(scenario, shipped_options());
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
  const Result<ExperimentResult> second = run_experiment(scenario, shipped_options());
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
  const Result<ExperimentResult> result = run_experiment(scenario, shipped_options());
  ASSERT_TRUE(result.ok()) << result.error().message;
  expect_clean_run(*result);
  EXPECT_EQ(result->formation_changes, 2);
  EXPECT_EQ(result->column_changes, 2);
}

// transition's formation at its goal, every robot at its slot but robot 4, which stands
// between the two robots of the middle column (0.31 and 0.33 m from them, inside d_thr_wmr) with
// its slot 0.72 m to the side: where a run as processes left it after a re-formation
// (SystemFaults.APausedSimBridge...). Whichever way it drives it comes closer to one of them,
// and its plans are refused until they make room (planner.yaml give_way). The headings are
// those from which, without giving way, it stood there for the run (30 deg) or took 20-38 s;
// pointing it at the middle robot (160 deg round to -120 deg) its body overlaps that robot's
// from the start.
TEST(Experiment, ARobotBoxedInAmongSettledOnesReachesItsSlot) {
  config::ScenarioConfig scenario =
      config::load_scenario(kConfig / "scenarios" / "transition.yaml");
  scenario.duration_s = 40.0;
  scenario.dynamic_obstacles.clear();
  scenario.route.waypoints = {{7.5, 2.5}, {7.6, 2.5}};
  const std::vector<Eigen::Vector2d> at_slots = {{7.9, 3.1}, {8.2, 2.5}, {7.6, 2.5}, {7.91, 2.62},
                                                 {7.0, 2.5}, {7.3, 1.9}, {7.3, 3.1}};
  ASSERT_EQ(scenario.robots.size(), at_slots.size());
  for (std::size_t i = 0; i < at_slots.size(); ++i) scenario.robots[i].pose = {at_slots[i], 0.0};
  for (const int degrees : {0, 30, 45, -60}) {
    SCOPED_TRACE("robot 4 heading " + std::to_string(degrees) + " deg");
    scenario.robots[3].pose.heading = degrees * M_PI / 180.0;
    const Result<ExperimentResult> result = run_experiment(scenario, shipped_options());
    ASSERT_TRUE(result.ok()) << result.error().message;
    EXPECT_TRUE(result->goal_reached);
    EXPECT_LT(result->time_to_goal_s, 15.0);  // simulated
    EXPECT_EQ(result->collisions, 0);
  }
}

// Sec. V-C 2: five robots through the dense obstacle field, seen only by their LiDARs. Robots
// whose straight way is blocked get round along the guide path instead of stopping beside an
// obstacle, and the formation reaches the goal without touching anything.
TEST(Experiment, ObstacleRichReachesTheGoalWithoutCollisions) {
  const config::ScenarioConfig scenario =
      config::load_scenario(kConfig / "scenarios" / "obstacle_rich.yaml");
  const Result<ExperimentResult> result = run_experiment(scenario, shipped_options());
  ASSERT_TRUE(result.ok()) << result.error().message;
  expect_clean_run(*result);
}

// Sec. V-C 3 from starts a few centimetres off the scenario's, as the multi-process runs never
// start exactly where it says: two sets of start poses (drawn with a sigma of 3 cm and 0.03 rad)
// that went wrong on the way to the changes of 2026-12-18 (c34eeb8, 8a32ab1):
//  - the first, with the AEB and ranking changes below but not yet the guide round moving
//    obstacles: robot 4, right behind the obstacle, trailed it for 20 s, as it did in 2 of 11
//    multi-process runs before any change. Its straight-line guess and warm start run through the
//    obstacle, whose P_obs gradient pushes to neither side; the guide path went round static
//    points only. Now it also goes round each tracked obstacle's sweep over the horizon;
//  - the second, before any change: robot 1 stopped in front of the obstacle (its candidates
//    5 % over the curvature limit), which then hit it: the AEB braked for it coming from behind,
//    and the safety check ranked braking, whose clearance broke later than the candidate's
//    curvature, above getting away. Now the AEB leaves out what braking cannot escape, braking
//    is checked standing after the stop, and with nothing safe the least severe clearance
//    violation is taken.
// Both overtake and reach the goal as from the scenario's own starts (19.3 s).
TEST(Experiment, DynamicObstacleFromPerturbedStartsOvertakesAndReachesTheGoal) {
  const config::ScenarioConfig scenario =
      config::load_scenario(kConfig / "scenarios" / "dynamic_obstacle.yaml");
  const std::vector<std::vector<Pose2>> starts = {{{{2.165, 2.467}, 0.010},
                                                   {{1.792, 1.874}, -0.017},
                                                   {{1.784, 3.097}, 0.012},
                                                   {{1.530, 2.506}, 0.033},
                                                   {{1.213, 1.902}, -0.008},
                                                   {{1.170, 3.051}, -0.004},
                                                   {{0.893, 2.508}, 0.008}},
                                                  {{{2.072, 2.507}, 0.039},
                                                   {{1.846, 1.935}, 0.001},
                                                   {{1.810, 3.093}, -0.039},
                                                   {{1.486, 2.528}, 0.007},
                                                   {{1.191, 1.868}, -0.003},
                                                   {{1.183, 3.101}, 0.015},
                                                   {{0.832, 2.497}, -0.044}}};
  for (const std::vector<Pose2>& poses : starts) {
    config::ScenarioConfig perturbed = scenario;
    ASSERT_EQ(perturbed.robots.size(), poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) perturbed.robots[i].pose = poses[i];
    const Result<ExperimentResult> result = run_experiment(perturbed, shipped_options());
    ASSERT_TRUE(result.ok()) << result.error().message;
    SCOPED_TRACE("robot 4 starting at " + std::to_string(poses[3].position.x()) + ", " +
                 std::to_string(poses[3].position.y()));
    expect_clean_run(*result);
    EXPECT_LT(result->time_to_goal_s, 25.0);
  }
}

// Sec. V-C 2 from starts up to 0.2 m and 0.17 rad off the scenario's (`react_experiment run
// config/scenarios/obstacle_rich.yaml --start-sigma 0.15 --heading-sigma 0.1 --seed 108`, the
// one of 40 such seeds that jammed, 2026-12-22). Two robots stood for the rest of the run,
// without a collision:
//  - robot 3, at rest 2.2 mm inside the clearance of an obstacle: every candidate came 22 nm
//    closer to its nearest point in the first 0.02 s and was refused (the safety check now lets
//    a trajectory come closer to the static points than it starts by up to 1 mm, measuring
//    them as a whole, so that a robot may drive along an obstacle it stands beside);
//  - robots 3 and 4, 3.5 to 5.5 m behind their slots: from a guess of the horizon's 4 s the
//    candidates ended at 1.05-1.06 m/s (acceleration 2.1 m/s^2), refused for the limits cycle
//    after cycle (the guess now takes as long as the goal's distance needs at the guess speed).
TEST(Experiment, ObstacleRichFromPerturbedStartsReachesTheGoal) {
  const config::ScenarioConfig scenario =
      config::load_scenario(kConfig / "scenarios" / "obstacle_rich.yaml");
  // The starts themselves: rounded to the millimetre the run changes and did not jam before.
  const Result<config::ScenarioConfig> perturbed = perturb_starts(scenario, {108, 0.15, 0.1});
  ASSERT_TRUE(perturbed.ok()) << perturbed.error().message;
  const Result<ExperimentResult> result = run_experiment(*perturbed, shipped_options());
  ASSERT_TRUE(result.ok()) << result.error().message;
  expect_clean_run(*result);
}

TEST(Experiment, StartPerturbationIsDeterministicAndChecked) {
  const config::ScenarioConfig scenario =
      config::load_scenario(kConfig / "scenarios" / "convergence.yaml");
  EXPECT_EQ(*perturb_starts(scenario, {}), scenario);  // sigmas 0: unchanged
  const StartPerturbation p{7, 0.03, 0.05};
  const config::ScenarioConfig a = *perturb_starts(scenario, p);
  EXPECT_EQ(*perturb_starts(scenario, p), a);
  EXPECT_NE(*perturb_starts(scenario, {8, 0.03, 0.05}), a);
  double largest = 0.0;
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    EXPECT_EQ(a.robots[i].id, scenario.robots[i].id);
    const double moved = (a.robots[i].pose.position - scenario.robots[i].pose.position).norm();
    EXPECT_GT(moved, 0.0);
    largest = std::max(largest, moved);
  }
  EXPECT_LT(largest, 0.03 * 6.0);  // six sigma of two offsets
  const Result<config::ScenarioConfig> bad = perturb_starts(scenario, {0, -0.1, 0.0});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("sigma"), std::string::npos) << bad.error().message;
  EXPECT_FALSE(perturb_starts(scenario, {0, 0.0, std::nan("")}).ok());
}

TEST(Experiment, ABadScenarioIsAnErrorNotACrash) {
  config::ScenarioConfig scenario =
      config::load_scenario(kConfig / "scenarios" / "convergence.yaml");
  scenario.map_file = kConfig / "maps" / "does_not_exist.yaml";
  const Result<ExperimentResult> result = run_experiment(scenario, shipped_options());
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find("does_not_exist"), std::string::npos)
      << result.error().message;
}

}  // namespace
}  // namespace react::experiment
