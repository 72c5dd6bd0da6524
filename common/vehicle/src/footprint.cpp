#include "react/vehicle/footprint.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace react::vehicle {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

Eigen::Vector2d axis(double heading) { return {std::cos(heading), std::sin(heading)}; }

std::array<Eigen::Vector2d, 4> corners(const OrientedBox& box) {
  const Eigen::Vector2d u = axis(box.heading) * box.half_length;
  const Eigen::Vector2d n =
      Eigen::Vector2d(-std::sin(box.heading), std::cos(box.heading)) * box.half_width;
  return {box.center + u + n, box.center + u - n, box.center - u - n, box.center - u + n};
}

// Half the extent of `box` projected on the unit direction `d`.
double projected_radius(const OrientedBox& box, const Eigen::Vector2d& d) {
  const Eigen::Vector2d u = axis(box.heading);
  const Eigen::Vector2d n(-u.y(), u.x());
  return box.half_length * std::abs(u.dot(d)) + box.half_width * std::abs(n.dot(d));
}

}  // namespace

OrientedBox footprint_at(const Pose2& pose, const VehicleOptions& options, double margin) {
  OrientedBox box;
  box.heading = pose.heading;
  box.half_length = 0.5 * options.length + margin;
  box.half_width = 0.5 * options.width + margin;
  // The box centre lies (length / 2 - rear_overhang) ahead of the rear axle.
  box.center = pose.position + axis(pose.heading) * (0.5 * options.length - options.rear_overhang);
  return box;
}

double signed_distance(const OrientedBox& box, const Eigen::Vector2d& point) {
  const Eigen::Vector2d u = axis(box.heading);
  const Eigen::Vector2d d = point - box.center;
  // Excess over the half extents in the box frame: positive components are outside.
  const double ex = std::abs(u.dot(d)) - box.half_length;
  const double ey = std::abs(u.x() * d.y() - u.y() * d.x()) - box.half_width;
  if (ex <= 0.0 && ey <= 0.0) return std::max(ex, ey);
  return std::hypot(std::max(ex, 0.0), std::max(ey, 0.0));
}

double signed_distance(const OrientedBox& a, const OrientedBox& b) {
  // Separating-axis test on the four face normals: two convex boxes overlap iff their
  // projections overlap on all of them.
  const std::array<Eigen::Vector2d, 4> axes = {axis(a.heading), axis(a.heading + kHalfPi),
                                               axis(b.heading), axis(b.heading + kHalfPi)};
  double min_overlap = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& d : axes) {
    const double gap = std::abs(d.dot(b.center - a.center));
    const double overlap = projected_radius(a, d) + projected_radius(b, d) - gap;
    min_overlap = std::min(min_overlap, overlap);
  }
  if (min_overlap > 0.0) return -min_overlap;
  // Disjoint: the closest pair of points includes a corner of one box.
  double distance = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& corner : corners(a)) {
    distance = std::min(distance, signed_distance(b, corner));
  }
  for (const Eigen::Vector2d& corner : corners(b)) {
    distance = std::min(distance, signed_distance(a, corner));
  }
  return std::max(distance, 0.0);
}

}  // namespace react::vehicle
