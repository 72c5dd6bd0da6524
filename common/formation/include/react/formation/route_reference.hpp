#pragma once

#include <Eigen/Core>
#include <vector>

#include "react/core/formation.hpp"
#include "react/core/geometry.hpp"
#include "react/core/result.hpp"
#include "react/core/time.hpp"

// The formation reference (paper Sec. II): the virtual centre of the formation moves along a
// polyline route at a constant speed from a start time. Before the start it waits at the first
// point, after the end it stops at the last one. Pure and exact for polylines: positions are
// linear interpolations along the segments, the heading is the tangent of the segment.
namespace react::formation {

class RouteReference {
 public:
  // Errors: fewer than 2 points, more than Formation::kMaxReferencePoints, a non-finite point,
  // two consecutive points equal, speed not finite and > 0.
  static react::Result<RouteReference> create(std::vector<Eigen::Vector2d> points, double speed,
                                              TimeNs start_time);

  // The reference a react/formation message describes: its reference_path travelled at
  // reference_speed, at arc length reference_arc_length at reference_time. Errors: those of
  // create(), reference_speed not > 0, reference_arc_length outside [0, path length].
  static react::Result<RouteReference> from_formation(const Formation& formation);

  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  double speed() const { return speed_; }  // [m/s]
  TimeNs start_time() const { return start_time_; }
  double length() const { return cumulative_.back(); }  // total arc length [m]
  // When the virtual centre reaches the end and stops.
  TimeNs end_time() const;

  // Arc length of the virtual centre at time t, in [0, length()].
  double arc_length_at(TimeNs t) const;
  // Virtual-centre pose (position and tangent heading) at time t.
  Pose2 pose_at(TimeNs t) const;
  // Virtual-centre velocity at time t: speed * tangent while moving (start_time <= t <
  // end_time()), zero before and after.
  Eigen::Vector2d velocity_at(TimeNs t) const;

  // Point at arc length s, s clamped to [0, length()].
  Eigen::Vector2d point_at(double s) const;
  // The point at s, extrapolated along the first (s < 0) or last (s > length()) segment.
  Eigen::Vector2d point_extended(double s) const;
  // Unit tangent at s (clamped). At an inner vertex it is the tangent of the segment that
  // starts there; at the end that of the last segment.
  Eigen::Vector2d tangent_at(double s) const;
  // Heading of tangent_at(s) [rad], counter-clockwise from the x axis.
  double heading_at(double s) const;

  // The arc length of the route point closest to p (exact projection on every segment; the
  // smallest arc length among equally close points).
  double closest_arc_length(const Eigen::Vector2d& p) const;

 private:
  RouteReference() = default;
  // Segment index holding arc length s (already clamped).
  std::size_t segment_of(double s) const;

  std::vector<Eigen::Vector2d> points_;
  std::vector<double> cumulative_;  // arc length at each point
  double speed_ = 0.0;
  TimeNs start_time_ = 0;
};

}  // namespace react::formation
