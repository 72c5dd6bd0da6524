#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "react/core/ids.hpp"
#include "react/core/obstacles.hpp"
#include "react/core/occupancy_grid.hpp"
#include "react/core/time.hpp"

// What a run leaves for the pictures (issue 6: out/demo.mp4, demo.png, formation_error.png):
// the world and, at a fixed rate, what every robot did. Filled by the sim_bridge from its ground
// truth and the topics it reads, and by the in-process harness from its own state; drawn by
// render.hpp. Plain data, world frame, SI units.
namespace react::render {

struct RobotSnapshot {
  RobotId id = 0;
  // The body's outline (rear-left, rear-right, front-right, front-left), world frame [m].
  std::array<Eigen::Vector2d, 4> corners{};
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // reference point (rear axle) [m]
  double heading = 0.0;                                // [rad]
  // The robot's planned trajectory sampled from the snapshot's time on (empty: none).
  std::vector<Eigen::Vector2d> plan;
  bool has_slot = false;  // whether `slot` is set (the robot is in the current formation)
  Eigen::Vector2d slot = Eigen::Vector2d::Zero();  // its formation slot in the world [m]
  bool aeb = false;                                // the robot's AEB was braking
  bool fault = false;                              // the robot's agent reported a fault
};

struct Snapshot {
  TimeNs time = 0;  // since the run's start [ns]
  std::vector<RobotSnapshot> robots;
  std::vector<TrackedObstacle> obstacles;  // moving obstacles at `time`
  double formation_error = 0.0;            // f_e at `time` (normalised Laplacian)
  std::uint32_t formation_id = 0;          // 0: no formation yet
  int columns = 0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // the virtual centre [m]
};

struct FormationErrorSample {
  double time_s = 0.0;  // since the run's start
  double value = 0.0;   // f_e
};

struct RunRecord {
  std::string scenario;  // name, for titles
  // The map with the static obstacles burned in (occupied cells drawn dark).
  OccupancyGrid grid;
  std::vector<Eigen::Vector2d> route;  // the reference path (world frame)
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  double goal_tolerance = 0.0;
  double snapshot_period_s = 0.1;                     // time between snapshots
  std::vector<Snapshot> snapshots;                    // in time order, every snapshot_period_s
  std::vector<FormationErrorSample> formation_error;  // every metrics step, in time order
  std::vector<double> formation_change_times_s;       // when a new formation was published
};

}  // namespace react::render
