#include "samples.hpp"

#include <cmath>
#include <limits>

namespace react::test {

Formation make_formation(std::uint32_t id) {
  Formation f;
  f.id = id;
  f.stamp = 1'000'000'000LL * id;
  f.columns = 3;
  const double lateral = 0.5;
  for (RobotId robot = 1; robot <= 7; ++robot) {
    const int column = static_cast<int>(robot - 1) % 3 - 1;
    const int row = static_cast<int>(robot - 1) / 3;
    // Interlaced: the middle column is shifted back by half a row.
    const double x = -0.6 * row - (column == 0 ? 0.3 : 0.0);
    f.slots.push_back({robot, Eigen::Vector2d(x, lateral * column)});
  }
  f.reference_path = {{0.5, 2.5}, {4.5, 2.5 + 0.01 * id}, {8.5, 2.5}};
  f.reference_speed = 0.3;
  f.reference_time = f.stamp;
  f.reference_arc_length = 0.1 * id;
  f.seed_step = 0.25;
  for (RobotId robot = 1; robot <= 7; ++robot) {
    SeedPath seed{robot, {}};
    for (int k = 0; k < 5; ++k) seed.waypoints.emplace_back(0.1 * k + robot, 0.2 * robot);
    f.seed_paths.push_back(seed);
  }
  return f;
}

PlannedTrajectory make_trajectory(RobotId robot, std::uint64_t seq) {
  PlannedTrajectory t;
  t.robot_id = robot;
  t.seq = seq;
  t.stamp = static_cast<TimeNs>(seq) * 50'000'000LL;
  t.start_time = t.stamp + 1'000'000;
  t.formation_id = 2;
  for (int i = 0; i < 8; ++i) {
    QuinticPiece piece;
    piece.duration = 0.4 + 0.01 * i;
    for (int k = 0; k < 6; ++k) {
      piece.coefficients(0, k) = robot + 0.1 * i + 0.01 * k + 1e-3 * static_cast<double>(seq);
      piece.coefficients(1, k) = -0.5 * robot + 0.02 * k - 0.1 * i;
    }
    t.pieces.push_back(piece);
  }
  return t;
}

RobotState make_robot_state(RobotId robot, std::uint64_t seq) {
  RobotState s;
  s.robot_id = robot;
  s.seq = seq;
  s.stamp = static_cast<TimeNs>(seq) * 20'000'000LL;
  s.pose = Pose2{{1.0 * robot + 0.01 * static_cast<double>(seq), 0.5 * robot}, 0.1 * robot};
  s.speed = 0.3;
  s.acceleration = -0.05 * robot;
  s.steering = 0.02 * robot;
  return s;
}

LaserScan make_scan(RobotId robot, std::uint64_t seq) {
  LaserScan scan;
  scan.robot_id = robot;
  scan.seq = seq;
  scan.stamp = static_cast<TimeNs>(seq) * 100'000'000LL;
  scan.sensor_pose = Pose2{{robot * 1.0, 2.0}, 0.25};
  scan.angle_min = static_cast<float>(-M_PI);
  scan.angle_increment = static_cast<float>(2.0 * M_PI / 360.0);
  scan.range_min = 0.05F;
  scan.range_max = 8.0F;
  for (int i = 0; i < 360; ++i) {
    scan.ranges.push_back(i % 7 == 0 ? std::numeric_limits<float>::infinity()
                                     : 1.0F + 0.01F * static_cast<float>(i + robot));
  }
  return scan;
}

TrackedObstacles make_obstacles(std::uint64_t seq) {
  TrackedObstacles obstacles;
  obstacles.seq = seq;
  obstacles.stamp = static_cast<TimeNs>(seq) * 20'000'000LL;
  for (std::uint32_t id = 1; id <= 3; ++id) {
    obstacles.obstacles.push_back(
        {id, Eigen::Vector2d(2.0 * id, 1.0 + 0.001 * static_cast<double>(seq)),
         Eigen::Vector2d(0.2, 0.0), 0.11});
  }
  return obstacles;
}

OccupancyGrid make_map(TimeNs stamp) {
  OccupancyGrid map;
  map.map_id = 1;
  map.stamp = stamp;
  map.resolution = 0.05;
  map.origin = Pose2{{0.0, 0.0}, 0.0};
  map.width = 180;  // the paper's 9 m x 5 m arena
  map.height = 100;
  map.cells.assign(std::size_t{map.width} * map.height, 0);
  for (std::uint32_t y = 0; y < map.height; ++y) {
    for (std::uint32_t x = 0; x < map.width; ++x) {
      const bool wall = x == 0 || y == 0 || x + 1 == map.width || y + 1 == map.height;
      if (wall) map.cells[x + y * map.width] = OccupancyGrid::kOccupied;
    }
  }
  map.cells[1 + 1 * map.width] = OccupancyGrid::kUnknown;
  return map;
}

OccupancyGrid make_large_map() {
  OccupancyGrid map;
  map.map_id = 7;
  map.stamp = 42;
  map.resolution = 0.02;
  map.origin = Pose2{{-20.48, -20.48}, 0.0};
  map.width = 2048;
  map.height = 2048;
  map.cells.resize(OccupancyGrid::kMaxCells);
  for (std::size_t i = 0; i < map.cells.size(); ++i) {
    map.cells[i] = static_cast<std::uint8_t>((i * 7919) % 101);  // every value 0..100
  }
  return map;
}

AgentStatus make_agent_status(RobotId robot, std::uint64_t seq) {
  AgentStatus status;
  status.robot_id = robot;
  status.seq = seq;
  status.stamp = static_cast<TimeNs>(seq) * 100'000'000LL;
  status.mode = AgentMode::kFollowing;
  status.faults = seq % 2 == 0 ? 0U : static_cast<std::uint32_t>(kFaultStateStale);
  status.formation_id = 2;
  status.trajectory_seq = seq * 2;
  status.plan_time_ms = 1.25;
  status.iterations = 17;
  status.aeb_active = seq % 3 == 0;
  status.planning_cycles = 20 * seq;
  status.safety_fallbacks = seq;
  status.detail = "robot " + std::to_string(robot) + " following";
  return status;
}

}  // namespace react::test
