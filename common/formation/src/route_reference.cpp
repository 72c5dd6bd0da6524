#include "react/formation/route_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "react/core/formation.hpp"

namespace react::formation {

react::Result<RouteReference> RouteReference::create(std::vector<Eigen::Vector2d> points,
                                                     double speed, TimeNs start_time) {
  if (points.size() < 2) {
    return react::Error{"route: the route needs at least 2 points, got " +
                        std::to_string(points.size())};
  }
  if (points.size() > Formation::kMaxReferencePoints) {
    return react::Error{"route: the route has " + std::to_string(points.size()) +
                        " points, more than " + std::to_string(Formation::kMaxReferencePoints)};
  }
  if (!std::isfinite(speed) || speed <= 0.0) {
    return react::Error{"route: the route speed must be finite and > 0, got " +
                        std::to_string(speed)};
  }
  RouteReference route;
  route.cumulative_.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      return react::Error{"route: route point " + std::to_string(i) + " is not finite"};
    }
    if (i == 0) {
      route.cumulative_.push_back(0.0);
      continue;
    }
    const double segment = (points[i] - points[i - 1]).norm();
    if (!(segment > 0.0)) {
      return react::Error{"route: route points " + std::to_string(i - 1) + " and " +
                          std::to_string(i) + " are equal"};
    }
    route.cumulative_.push_back(route.cumulative_.back() + segment);
  }
  route.points_ = std::move(points);
  route.speed_ = speed;
  route.start_time_ = start_time;
  return route;
}

react::Result<RouteReference> RouteReference::from_formation(const Formation& formation) {
  const double speed = formation.reference_speed;
  if (!(std::isfinite(speed) && speed > 0.0)) {
    return react::Error{"route: formation " + std::to_string(formation.id) +
                        " has reference speed " + std::to_string(speed) + ", must be > 0"};
  }
  // Start at time 0 first to learn the length, then shift so that s(reference_time) is right.
  react::Result<RouteReference> route = create(formation.reference_path, speed, 0);
  if (!route.ok()) return route;
  const double s = formation.reference_arc_length;
  if (!(std::isfinite(s) && s >= 0.0 && s <= route->length() + 1e-9)) {
    return react::Error{"route: formation " + std::to_string(formation.id) +
                        " has reference arc length " + std::to_string(s) + " outside [0, " +
                        std::to_string(route->length()) + "]"};
  }
  RouteReference shifted = std::move(route).value();
  shifted.start_time_ = formation.reference_time - from_seconds(s / speed);
  return shifted;
}

TimeNs RouteReference::end_time() const { return start_time_ + from_seconds(length() / speed_); }

double RouteReference::arc_length_at(TimeNs t) const {
  const double s = to_seconds(t - start_time_) * speed_;
  return std::clamp(s, 0.0, length());
}

Pose2 RouteReference::pose_at(TimeNs t) const {
  const double s = arc_length_at(t);
  Pose2 pose;
  pose.position = point_at(s);
  pose.heading = heading_at(s);
  return pose;
}

Eigen::Vector2d RouteReference::velocity_at(TimeNs t) const {
  if (t < start_time_ || t >= end_time()) return Eigen::Vector2d::Zero();
  const double s = arc_length_at(t);
  if (s >= length()) return Eigen::Vector2d::Zero();
  return speed_ * tangent_at(s);
}

std::size_t RouteReference::segment_of(double s) const {
  // The last point whose arc length is <= s, as a segment start (never the last point).
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const std::size_t after = static_cast<std::size_t>(it - cumulative_.begin());
  return std::min(after == 0 ? 0 : after - 1, points_.size() - 2);
}

Eigen::Vector2d RouteReference::point_at(double s) const {
  return point_extended(std::clamp(s, 0.0, length()));
}

Eigen::Vector2d RouteReference::point_extended(double s) const {
  const std::size_t i = segment_of(std::clamp(s, 0.0, length()));
  const Eigen::Vector2d direction = (points_[i + 1] - points_[i]).normalized();
  return points_[i] + (s - cumulative_[i]) * direction;
}

Eigen::Vector2d RouteReference::tangent_at(double s) const {
  const std::size_t i = segment_of(std::clamp(s, 0.0, length()));
  return (points_[i + 1] - points_[i]).normalized();
}

double RouteReference::heading_at(double s) const {
  const Eigen::Vector2d t = tangent_at(s);
  return std::atan2(t.y(), t.x());
}

double RouteReference::closest_arc_length(const Eigen::Vector2d& p) const {
  double best_distance = std::numeric_limits<double>::infinity();
  double best_s = 0.0;
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    const Eigen::Vector2d d = points_[i + 1] - points_[i];
    const double segment = cumulative_[i + 1] - cumulative_[i];
    const double u = std::clamp((p - points_[i]).dot(d) / (segment * segment), 0.0, 1.0);
    const double distance = (points_[i] + u * d - p).squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best_s = cumulative_[i] + u * segment;
    }
  }
  return best_s;
}

}  // namespace react::formation
