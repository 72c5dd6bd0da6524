#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "react/assignment/tcf_r2t.hpp"
#include "react/core/formation.hpp"
#include "react/core/ids.hpp"
#include "react/core/obstacles.hpp"
#include "react/core/occupancy_grid.hpp"
#include "react/core/result.hpp"
#include "react/core/time.hpp"
#include "react/formation/column_selector.hpp"
#include "react/formation/interlaced.hpp"
#include "react/formation/route_reference.hpp"
#include "react/manager/navigable_width.hpp"

// The manager's logic (issue 6, react_manager), pure: no DDS, threads or clock; the caller
// passes time in. Each update() measures the navigable width along the route around and ahead
// of the formation, decides the column count with hysteresis (paper Sec. II-B,
// formation::ColumnSelector), and when it changes generates the interlaced structure and solves
// the trajectory-conflict-free robot-to-target assignment TCF-R2T (paper Sec. III) from the
// robots' current positions.
//
// Frames and choices:
//  - The targets are the slot offsets about the virtual centre at `now`. TCF-R2T is solved in
//    the route-aligned frame at the virtual centre (robots rotated about it into x forward,
//    y left), i.e. in the frame moving with the formation, where the targets stand still.
//  - Seed path waypoint k (at time now + k * seed_step) is that grid path point mapped to the
//    world through the virtual centre's pose at that time; the longitudinal alignment shift of
//    make_grid_problem (targets moved to the robots' minimum x) is removed linearly over the
//    makespan, so waypoint 0 is the robot's (grid-rounded) position and the last waypoint its
//    target. Every step moves all waypoints by one common rigid motion, so the paths stay
//    conflict-free.
//  - seed_step defaults to the time the formation needs to travel one longitudinal cell,
//    cell_x / reference speed.
//  - The profile given to the selector starts beside the formation (from its back, relative
//    s = -length) and ends `lookahead` ahead of its front, so widening waits until the whole
//    formation has left a narrow part.
namespace react::manager {

struct ManagerOptions {
  double lateral_spacing = 0.6;       // between columns [m], > 0; default 0.6 (scenario)
  double longitudinal_spacing = 0.3;  // between interlaced rows [m], > 0; default 0.3
  double safety_margin = 0.1;         // on each side when fitting columns [m], >= 0; default 0.1
  // The robot's size across the route [m], > 0. Default 0.29: the diagonal of the 0.22 m x
  // 0.19 m footprint (vehicle.yaml), what a robot covers across the route at any heading
  // during a transition. With it three columns need 1.69 m, so the transition scenario's 1.6 m
  // passage takes two.
  double robot_size = 0.29;
  // Cap on the column count, >= 1. Default none: initial_columns, so the formation narrows
  // and widens back but never grows beyond what it started with (paper Fig. exp-transition:
  // three, two, three; a 2.4 m corridor would otherwise hold four columns).
  std::optional<int> max_columns;
  int initial_columns = 3;      // the first formation's columns, clamped to [1, min(N, max)]; 3
  double lookahead = 2.5;       // profile length ahead of the front [m]; default 2.5 (at least
                                //   the widening window: longest formation + 0.5 m)
  double sampling_step = 0.1;   // profile sample spacing [m], > 0; default 0.1
  double widening_band = 0.05;  // ColumnSelectorOptions::widening_band [m]; default 0.05
  // TCF-R2T grid cells [m], > 0; default none: one interlaced row along x
  // (longitudinal_spacing), one column along y (lateral_spacing).
  std::optional<double> cell_x;
  std::optional<double> cell_y;
  int grid_margin = 1;  // free cells around the robots' and targets' box, >= 0; default 1
  // When two robots round to one grid cell, the cells are halved and the problem rebuilt up
  // to this many times, >= 0; default 2.
  int max_grid_refinements = 2;
  // Time per seed waypoint [s], > 0; default none: cell_x / reference speed.
  std::optional<double> seed_step;
  // Deadlocks: while a robot farther than reassign_distance from its slot has not come 5 cm
  // closer for reassign_after_s, TCF-R2T is solved again from where the robots are (same
  // columns), and published if it shortens the robots' summed way to their slots, or the longest
  // one, by more than reassign_distance: a robot pushed into the wrong column by an obstacle,
  // two that block each other's way, or one left behind the others of its column, get slots
  // they can reach; robots trailing their slots keep theirs.
  // Defaults 0.3 m (one interlaced row) and 5 s (half the Monte Carlo's stuck time, 10 s);
  // formation_manager_test RobotsHeldOffTheirSlots..., ARobotLeftBehindInItsColumn...
  double reassign_distance = 0.3;  // [m], > 0
  double reassign_after_s = 5.0;   // [s], > 0
  // The columns spread across the free interval, which a static obstacle on or beside the route, or
  // one driving along it, moves off it (paper Sec. II-B; formation::lateral_shift_ranges): a new
  // formation is shifted across the route as little as the width profile of what lasts there (the
  // static structure, robots left out, obstacles driving along the route) allows with shift_band to
  // spare each side (or to the middle of a range narrower than that), the current one again once it
  // no longer fits, once it could stand more than shift_band nearer the route, or back on it once
  // that fits with shift_band to spare; but the current one while it fits where less of the route
  // is left than the larger of the lookahead and the move across (arriving at the goal). Where an
  // obstacle on the route leaves room each side, the formation stays on the side it is on, with
  // fewer columns if need be, and takes the other only where no column count fits its own
  // (AnObstacleOnTheRouteIsPassedOnTheSide..., AFormationKeepsItsSideOfAnObstacle...). Where no
  // shift fits (a chicane: the free intervals, each wide enough, do not line up; an obstacle
  // driving along a passage with room for fewer columns beside it) the formation narrows to the
  // most columns some shift fits, and widens once more fit with widening_band to spare. false:
  // centred on the route, the columns from the widths alone.
  // formation_manager_test AnObstacleOnTheRouteShiftsTheColumnsBesideIt,
  // AChicaneNarrowsTheFormationToColumnsThatLineUp,
  // AnObstacleDrivingAlongTheRouteShiftsTheFormationOneCrossingItDoesNot.
  bool lateral_shift = true;
  double shift_band = 0.15;     // [m], >= 0; default 0.15, a quarter of lateral_spacing
  NavigableWidthOptions width;  // how the width is measured
  assignment::TcfR2tOptions tcf;
};

// Error naming the first bad option, or nothing.
std::optional<Error> validate(const ManagerOptions& options);

// The formation::ColumnSelector (and InterlacedGenerator) options these manager options mean.
formation::ColumnSelectorOptions selector_options(const ManagerOptions& options);

// The navigable width's disc for a robot left out of the formation has this id plus the robot's.
inline constexpr std::uint32_t kRobotObstacleId = 1'000'000;

// What one update() decided.
struct ManagerDecision {
  bool publish = false;  // a new formation: publish `formation` on react/formation
  Formation formation;   // the new one if publish, else the current one
  // The selector's decision, fewer columns where no shift fits the lasting width profile
  // (aligned_columns); kKeep on the first call.
  formation::ColumnDecision columns;
  double min_width = 0.0;  // narrowest width of the profile [m]
  // Of the new formation's assignment (only when publish):
  int makespan = 0;
  int column_changes = 0;
  int grid_refinements = 0;
  bool reassigned = false;  // robots held off their slots got a new assignment (same columns)
  double shift = 0.0;       // the formation's lateral shift off the route, positive left [m]
  bool shifted = false;     // a new formation for a new shift alone (same columns and robots)
};

class FormationManager {
 public:
  // robots: the fleet's ids, non-empty, unique, at most kMaxRobots. Errors: those and bad
  // options.
  static Result<FormationManager> create(const ManagerOptions& options, RouteReference route,
                                         std::vector<RobotId> robots);

  // The manager a restarted react_manager goes on with: `last` is the formation its previous
  // life published last (ManagerNodeOptions::state_file), its reference moving as it did, its
  // robots the members; the next formation is last.id + 1 (formation_manager_test Resume...).
  // Errors: those of create(), and `last` following another route or speed than `route` at
  // `speed`, or holding a robot not in `robots`.
  static Result<FormationManager> resume(const ManagerOptions& options,
                                         const std::vector<Eigen::Vector2d>& route, double speed,
                                         std::vector<RobotId> robots, const Formation& last);

  // One decision at time `now` from every robot's current world position (exactly the robots of
  // create()). The first call publishes the initial formation; later ones publish when the
  // column count changes or the robots in the formation do. `out`: robots left out (their
  // agent gone or in fault, Membership); the formation is formed among the others, TCF-R2T from
  // their positions, and each robot left out stands where `positions` says, a disc of
  // robot_size in the navigable width. grid and obstacles may be null. Errors (state
  // unchanged): unknown or missing robot ids, non-finite positions, no robot left, a too
  // narrow passage, TCF-R2T failure.
  Result<ManagerDecision> update(TimeNs now, const std::map<RobotId, Eigen::Vector2d>& positions,
                                 const OccupancyGrid* grid, const TrackedObstacles* obstacles,
                                 const std::set<RobotId>& out = {});

  // The last published formation, if any.
  const std::optional<Formation>& current() const { return current_; }
  const RouteReference& route() const { return route_; }
  const ManagerOptions& options() const { return options_; }
  const std::vector<RobotId>& robots() const { return robots_; }
  // The robots of the current formation (sorted): robots() less those left out.
  const std::vector<RobotId>& members() const { return members_; }

  // The formation of `columns` columns at `now` among members() (does not publish it:
  // current() unchanged).
  Result<ManagerDecision> make_formation(TimeNs now,
                                         const std::map<RobotId, Eigen::Vector2d>& positions,
                                         int columns) const {
    return make_formation(now, positions, columns, members_, shift_);
  }

 private:
  FormationManager(const ManagerOptions& options, RouteReference route,
                   std::vector<RobotId> robots);

  std::optional<Error> check_positions(const std::map<RobotId, Eigen::Vector2d>& positions) const;
  // The slots shifted across the route by `shift` [m].
  Result<ManagerDecision> make_formation(TimeNs now,
                                         const std::map<RobotId, Eigen::Vector2d>& positions,
                                         int columns, const std::vector<RobotId>& members,
                                         double shift) const;

  ManagerOptions options_;
  RouteReference route_;
  std::vector<RobotId> robots_;   // sorted
  std::vector<RobotId> members_;  // sorted, those of current_ (robots_ before the first)
  formation::InterlacedGenerator generator_;
  formation::ColumnSelector selector_;
  NavigableWidth width_;
  // The robots' distances to their slots of `formation` at `now`, summed and the longest [m].
  struct WayToSlots {
    double sum = 0.0;
    double longest = 0.0;
  };
  WayToSlots way_to_slots(const Formation& formation, TimeNs now,
                          const std::map<RobotId, Eigen::Vector2d>& positions) const;
  // Whether tracked obstacle `o` drives along the route, the formation `length` long: while the
  // formation passes it (its length and o's diameter at their speed difference along the route,
  // at most the time it takes to drive the profile's length) it moves along the route by more
  // than shift_band and across it by no more, so a shift away from it still holds beside it (a
  // formation meeting one head-on or overtaking one). formation_manager_test
  // AnObstacleDrivingAlongTheRouteShiftsTheFormationOneCrossingItDoesNot.
  bool drives_along_route(const TrackedObstacle& o, double length) const;
  // The width profile of what lasts across the route while the formation passes (lateral_shift):
  // request's with the robots left out and the tracked obstacles that drive along the route,
  // without the other tracked obstacles; profile, request's with every obstacle, where all count.
  Result<std::vector<formation::WidthSample>> lasting_profile(
      const ProfileRequest& request, const std::vector<formation::WidthSample>& profile,
      const OccupancyGrid* grid, const TrackedObstacles* obstacles) const;
  // At most `columns` and at least 1, the most columns for which some lateral shift fits the
  // lasting `profile` (formation::lateral_shift_ranges; more than current_columns with
  // widening_band to spare) on the current shift's side of every obstacle, else on any side;
  // 1 where none does. FormationManager.AFormationKeepsItsSideOfAnObstacle...
  int aligned_columns(const std::vector<formation::WidthSample>& profile, int columns,
                      int current_columns) const;
  // The lateral shift for a formation of `columns` columns in the lasting `profile`
  // (lateral_shift); same: the current one's columns and robots, else a new formation;
  // route_left: the route ahead of the virtual centre [m].
  double lateral_shift(const std::vector<formation::WidthSample>& profile, int columns, bool same,
                       double route_left) const;
  // Whether robots held off their slots need a new assignment (see reassign_after_s).
  bool held_off_slots(TimeNs now, const std::map<RobotId, Eigen::Vector2d>& positions);

  std::optional<Formation> current_;
  double shift_ = 0.0;  // current_'s lateral shift [m]
  std::uint32_t next_id_ = 1;
  struct OffSlot {
    TimeNs since = 0;       // last progress (or first seen off its slot)
    double distance = 0.0;  // from its slot then [m]
  };
  std::map<RobotId, OffSlot> off_slot_;  // members farther than reassign_distance
};

}  // namespace react::manager
