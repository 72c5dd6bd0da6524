#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "react/config/scenario.hpp"
#include "react/core/ids.hpp"
#include "react/core/obstacles.hpp"
#include "react/core/occupancy_grid.hpp"
#include "react/core/result.hpp"
#include "react/core/robot_state.hpp"
#include "react/core/time.hpp"
#include "react/formation/formation_error.hpp"
#include "react/sim/free_space.hpp"
#include "react/vehicle/footprint.hpp"
#include "react/vehicle/options.hpp"

// The simulator's ground-truth metrics of a run (issue 6's JSON keys), accumulated step by step
// from the true robot poses and obstacles. Pure: the caller passes each step's stamp and state.
namespace react::sim {

struct MetricsOptions {
  // The robots' body boxes (footprint_at): default the paper's 0.22 m x 0.19 m robot.
  vehicle::VehicleOptions vehicle;
  // The formation error f_e (normalised Laplacian by default, as the paper's Sec. V-B).
  formation::FormationErrorOptions formation;
  // Occupied cells are searched this far [m] around each body, >= 0; default 2.0. A clearance
  // beyond it is reported as this value (a run never that far from every wall loses nothing).
  double clearance_search_radius = 2.0;
  // A cell is an obstacle when known and >= this; default kOccupied.
  std::uint8_t occupied_threshold = OccupancyGrid::kOccupied;
};

// One contact as it began: who touched what, when and where (the robot's reference point).
struct CollisionEvent {
  enum class With { kRobot, kMap, kStaticObstacle, kDynamicObstacle };
  TimeNs stamp = 0;
  RobotId robot = 0;
  With with = With::kRobot;
  // The other party: the other robot's id (the larger of the pair), the static obstacle's index
  // in the scenario, the dynamic obstacle's id; 0 for the map.
  std::uint32_t other = 0;
  // Where: the robot's reference point (rear-axle centre); between two robots, their midpoint.
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
};

// "robot 5 and dynamic obstacle 1", "robot 2 and the map", ...
std::string describe(const CollisionEvent& event);

struct MetricsSummary {
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  // At most this many collision events are kept (the count goes on); a run with more has
  // failed long before.
  static constexpr std::size_t kMaxCollisionEvents = 32;

  std::size_t steps = 0;
  std::size_t formation_steps = 0;             // steps with a desired formation and all its robots
  double max_formation_error = 0.0;            // max f_e over formation_steps (0 if none)
  double mean_formation_error = 0.0;           // mean f_e over formation_steps (0 if none)
  std::optional<double> last_formation_error;  // f_e of the last step, if it was measured
  // Smallest distance between two robots' reference points (rear-axle centres, the positions of
  // react/robot_state) [m]; kNone with fewer than two robots.
  double min_robot_distance = kNone;
  TimeNs min_robot_distance_stamp = 0;  // the step where it was attained (first such)
  // Smallest gap between two body boxes [m], negative when they overlap; kNone as above.
  double min_robot_gap = kNone;
  // Smallest distance from a body box to an obstacle [m]: occupied cells (as squares), the
  // static obstacles given exactly and the dynamic discs; negative when they overlap; capped at
  // clearance_search_radius for the grid (kNone with no obstacle at all).
  double min_obstacle_clearance = kNone;
  TimeNs min_obstacle_clearance_stamp = 0;
  // The same split: to the map and the static obstacles, and to the moving (dynamic) ones.
  double min_static_clearance = kNone;
  double min_moving_clearance = kNone;
  // Smallest distance of a reference point (what the planner's d_thr_obs bounds) to a moving
  // obstacle's disc [m]; kNone without moving obstacles.
  double min_moving_obstacle_distance = kNone;
  // Contacts (overlap, distance < 0) counted as events: a pair that touches over consecutive
  // steps counts once, and again if it separates and touches anew.
  int collisions = 0;
  int robot_collisions = 0;                      // robot-robot pairs
  int obstacle_collisions = 0;                   // robot-obstacle pairs (grid, static, dynamic)
  std::vector<CollisionEvent> collision_events;  // the first kMaxCollisionEvents, in order
};

class GroundTruthMetrics {
 public:
  // `grid` may be null (open space); if not, it must outlive this object. The static obstacles
  // are used exactly (whether or not they are also burned into the grid).
  GroundTruthMetrics(const MetricsOptions& options, const OccupancyGrid* grid,
                     std::vector<config::StaticObstacle> static_obstacles = {});

  // The formation whose error is measured from now on: `offsets` column k is the desired
  // position (e.g. the slot offset) of robot ids[k]. Errors: sizes differ, no robots, duplicate
  // ids, non-finite offsets.
  Result<bool> set_desired_formation(const std::vector<RobotId>& ids,
                                     const Eigen::Matrix2Xd& offsets);
  void clear_desired_formation();

  // One step: every robot's true state and the obstacles at `stamp`.
  void add_step(TimeNs stamp, std::span<const RobotState> robots,
                const TrackedObstacles& obstacles);

  const MetricsSummary& summary() const { return summary_; }

 private:
  // A contact: what the robot touched (CollisionEvent::With), the robot's id and the other's.
  using Contact = std::tuple<CollisionEvent::With, std::uint32_t, std::uint32_t>;

  // Smallest distance from `body` to the grid's occupied cells (capped), and whether it touches.
  double grid_clearance(const vehicle::OrientedBox& body) const;
  void note_contact(const Contact& contact, TimeNs stamp, const Eigen::Vector2d& position,
                    std::set<Contact>& now);

  MetricsOptions options_;
  const OccupancyGrid* grid_ = nullptr;
  std::optional<GridFreeSpace> free_space_;  // of grid_, when there is one
  std::vector<config::StaticObstacle> static_obstacles_;
  std::vector<RobotId> formation_ids_;
  std::optional<formation::FormationError> formation_;
  Eigen::Matrix2Xd positions_;  // workspace for the formation error
  double formation_error_sum_ = 0.0;
  std::set<Contact> contacts_;  // those of the previous step
  MetricsSummary summary_;
};

}  // namespace react::sim
