#pragma once

#include <Eigen/Core>

#include "react/core/geometry.hpp"
#include "react/vehicle/options.hpp"

// The robot's body as an oriented box in the world frame, and exact signed distances to points
// and other boxes: what the AEB checks along the predicted path (and a simulator can use to
// detect contact).
namespace react::vehicle {

struct OrientedBox {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // world frame [m]
  double heading = 0.0;                              // direction of the half_length axis [rad]
  double half_length = 0.0;                          // [m], >= 0
  double half_width = 0.0;                           // [m], >= 0
};

// The body box of a robot whose rear-axle centre is at `pose`: length x width, extending
// rear_overhang behind the axle, grown by `margin` on every side (margin >= 0).
OrientedBox footprint_at(const Pose2& pose, const VehicleOptions& options, double margin = 0.0);

// Signed distance from `point` to the box: the Euclidean distance outside, minus the distance
// to the nearest side inside.
double signed_distance(const OrientedBox& box, const Eigen::Vector2d& point);

// Signed distance between two boxes: their separation if they are disjoint (attained at a
// corner of one of them, the boxes being convex), else minus the smallest overlap over the four
// separating-axis candidates (the penetration depth).
double signed_distance(const OrientedBox& a, const OrientedBox& b);

}  // namespace react::vehicle
