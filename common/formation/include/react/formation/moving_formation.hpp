#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>

#include "react/core/formation.hpp"
#include "react/core/ids.hpp"
#include "react/core/result.hpp"
#include "react/core/time.hpp"
#include "react/formation/route_reference.hpp"

// A react/formation message made usable: the virtual centre's motion (RouteReference) and each
// robot's slot, so that anyone holding the message (each agent, the simulator's ground truth,
// the in-process harness) computes the same desired positions at any time.
namespace react::formation {

class MovingFormation {
 public:
  // Errors: the reference of RouteReference::from_formation, no slots, a slot with a non-finite
  // offset, a robot in two slots.
  static react::Result<MovingFormation> create(Formation formation);

  const Formation& formation() const { return formation_; }
  std::uint32_t id() const { return formation_.id; }
  const RouteReference& route() const { return route_; }

  // The slot offsets, one column per slot in slot order (the desired formation of f_e).
  const Eigen::Matrix2Xd& offsets() const { return offsets_; }
  // Index of `robot`'s slot, if it has one.
  std::optional<std::size_t> slot_index(RobotId robot) const;

  // World position of slot `index` at time t: the centre's pose at t applied to the offset.
  Eigen::Vector2d slot_position(std::size_t index, TimeNs t) const;
  // The velocity of that point at t (the centre's; the formation does not rotate on straight
  // segments, and the route's corners are instants).
  Eigen::Vector2d slot_velocity(TimeNs t) const { return route_.velocity_at(t); }

  // Whether the centre is within `tolerance` of `goal` and every robot of `positions` that has
  // a slot within `tolerance` of its slot at t (the scenarios' goal condition). Robots without a
  // position fail it.
  bool at_goal(TimeNs t, const std::map<RobotId, Eigen::Vector2d>& positions,
               const Eigen::Vector2d& goal, double tolerance) const;

 private:
  MovingFormation(Formation formation, RouteReference route)
      : formation_(std::move(formation)), route_(std::move(route)) {}

  Formation formation_;
  RouteReference route_;
  Eigen::Matrix2Xd offsets_;
  std::map<RobotId, std::size_t> slot_of_;
};

// Conflicts between the seed paths of a formation as published (world frame), checked from the
// message alone, independently of the solver: a vertex conflict is two robots' waypoints of one
// time step closer than `tolerance`; a swap conflict is two robots exchanging positions (each
// within `tolerance` of the other's previous waypoint) from one step to the next. TCF-R2T's
// paths are on grid vertices at least one cell apart, so any tolerance below a cell works.
struct SeedPathConflicts {
  int vertex = 0;
  int swap = 0;
  int total() const { return vertex + swap; }
};
SeedPathConflicts seed_path_conflicts(const Formation& formation, double tolerance = 0.05);

}  // namespace react::formation
