#include "react/planning/terms.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace react::planning {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require(bool condition, const char* term, const char* what) {
  if (!condition) throw std::invalid_argument(std::string(term) + ": " + what);
}

bool finite_weight(double weight) { return std::isfinite(weight) && weight >= 0.0; }
bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

// The paper's cubic penalty max(thr^2 - x^2, 0)^3 (eq. equ-p-obs) with the violation taken
// relative to the threshold: s = (thr^2 - x^2) / |thr^2|. That is the paper's g^3 times the
// constant |thr^2|^-3, which lambda absorbs; it makes a 10 % violation weigh the same whether
// x is a distance in metres, a speed or a curvature in 1/m, so one set of weights suits all
// terms and thresholds (with absolute g, an 8 cm penetration of a 0.4 m threshold costs 1e-4 of
// what a 20 % curvature excess does). Beyond s = 1 (only limits can get there: a speed of
// 1.41 times its maximum, or a curvature at a near stop) the penalty continues linearly, C^1 at
// s = 1, so that a wild initial guess does not give the solver costs of 1e15 to climb down
// from. Returns the penalty and sets `slope` = its derivative with respect to x^2; 0 (and
// slope 0) when inactive. Speed-like limits pass negated squares (s = (x^2 - max^2) / max^2).
double cubic_hinge(double threshold_sq, double distance_sq, double& slope) {
  const double scale = 1.0 / std::abs(threshold_sq);
  const double s = (threshold_sq - distance_sq) * scale;
  if (!(s > 0.0)) {
    slope = 0.0;
    return 0.0;
  }
  if (s > 1.0) {
    slope = -3.0 * scale;
    return 3.0 * s - 2.0;
  }
  slope = -3.0 * s * s * scale;
  return s * s * s;
}

}  // namespace

// ----------------------------------------------------------------------------- ObstacleTerm

ObstacleTerm::ObstacleTerm(const ObstacleTermOptions& options)
    : options_(options), threshold_sq_(options.d_thr_obs * options.d_thr_obs) {
  require(finite_weight(options.weight), "ObstacleTerm", "weight must be finite and >= 0");
  require(finite_positive(options.d_thr_obs), "ObstacleTerm", "d_thr_obs must be finite and > 0");
}

std::size_t ObstacleTerm::set_static_points(std::span<const Eigen::Vector2d> points) {
  static_points_.clear();
  for (const Eigen::Vector2d& point : points) {
    if (point.allFinite()) static_points_.push_back(point);
  }
  return static_points_.size();
}

std::size_t ObstacleTerm::set_dynamic_obstacles(std::span<const TrackedObstacle> obstacles,
                                                double time_offset_s) {
  dynamic_.clear();
  if (!std::isfinite(time_offset_s)) return 0;
  for (const TrackedObstacle& obstacle : obstacles) {
    if (!obstacle.position.allFinite() || !obstacle.velocity.allFinite() ||
        !std::isfinite(obstacle.radius) || obstacle.radius < 0.0) {
      continue;
    }
    const Eigen::Vector2d origin = obstacle.position + obstacle.velocity * time_offset_s;
    const double threshold = options_.d_thr_obs + obstacle.radius;
    if (!origin.allFinite() || !std::isfinite(threshold * threshold)) continue;
    dynamic_.push_back({origin, obstacle.velocity, threshold * threshold});
  }
  return dynamic_.size();
}

std::size_t ObstacleTerm::set_dynamic_obstacles(const TrackedObstacles& obstacles,
                                                TimeNs trajectory_start) {
  return set_dynamic_obstacles(obstacles.obstacles, to_seconds(trajectory_start - obstacles.stamp));
}

void ObstacleTerm::clear() {
  static_points_.clear();
  dynamic_.clear();
}

double ObstacleTerm::evaluate(const SampleState& state, SampleGradient& gradient) const {
  const Eigen::Vector2d& p = state.p;
  if (!p.allFinite() || !std::isfinite(state.tau)) return kNaN;
  double value = 0.0;
  Eigen::Vector2d d_p = Eigen::Vector2d::Zero();
  double d_tau = 0.0;

  for (const Dynamic& obstacle : dynamic_) {
    const Eigen::Vector2d delta = p - (obstacle.origin + obstacle.velocity * state.tau);
    double slope = 0.0;
    value += cubic_hinge(obstacle.threshold_sq, delta.squaredNorm(), slope);
    if (slope != 0.0) {
      // d|Delta|^2/dp = 2 Delta, d|Delta|^2/dtau = -2 Delta . velocity
      d_p += 2.0 * slope * delta;
      d_tau -= 2.0 * slope * delta.dot(obstacle.velocity);
    }
  }

  if (!static_points_.empty()) {
    double nearest_sq = std::numeric_limits<double>::infinity();
    Eigen::Vector2d nearest_delta = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& point : static_points_) {
      const Eigen::Vector2d delta = p - point;
      const double distance_sq = delta.squaredNorm();
      if (distance_sq < nearest_sq) {
        nearest_sq = distance_sq;
        nearest_delta = delta;
      }
    }
    double slope = 0.0;
    value += cubic_hinge(threshold_sq_, nearest_sq, slope);
    if (slope != 0.0) d_p += 2.0 * slope * nearest_delta;
  }

  gradient.p += options_.weight * d_p;
  gradient.tau += options_.weight * d_tau;
  return options_.weight * value;
}

// --------------------------------------------------------------------------- InterRobotTerm

InterRobotTerm::InterRobotTerm(const InterRobotTermOptions& options)
    : options_(options), e_sq_(1.0, options.inter_robot_b * options.inter_robot_b) {
  require(finite_weight(options.weight), "InterRobotTerm", "weight must be finite and >= 0");
  require(finite_positive(options.d_thr_wmr), "InterRobotTerm", "d_thr_wmr must be finite and > 0");
  require(options.inter_robot_b > 0.0 && options.inter_robot_b <= 1.0, "InterRobotTerm",
          "inter_robot_b must be in (0, 1]");
}

void InterRobotTerm::reset(TimeNs trajectory_start) {
  trajectory_start_ = trajectory_start;
  count_ = 0;
}

bool InterRobotTerm::add_robot(const PlannedTrajectory& trajectory, double room) {
  if (!(std::isfinite(room) && room >= 0.0)) return false;
  if (count_ == others_.size()) {
    others_.emplace_back();
    thresholds_.emplace_back();
  }
  if (!others_[count_].assign(trajectory, trajectory_start_)) return false;
  thresholds_[count_] = options_.d_thr_wmr + room;
  ++count_;
  return true;
}

std::size_t InterRobotTerm::set_robots(TimeNs trajectory_start,
                                       std::span<const PlannedTrajectory> others) {
  reset(trajectory_start);
  for (const PlannedTrajectory& trajectory : others) add_robot(trajectory);
  return count_;
}

double InterRobotTerm::evaluate(const SampleState& state, SampleGradient& gradient) const {
  const Eigen::Vector2d& p = state.p;
  if (!p.allFinite() || !std::isfinite(state.tau)) return kNaN;
  double value = 0.0;
  Eigen::Vector2d d_p = Eigen::Vector2d::Zero();
  double d_tau = 0.0;
  for (std::size_t l = 0; l < count_; ++l) {
    const TimedTrajectory& other = others_[l];
    // |E Delta| < d_thr needs |Delta_x| < d_thr and |Delta_y| < d_thr / b: a robot whose whole
    // trajectory box is farther adds nothing and is not evaluated.
    const double threshold = thresholds_[l];
    const Eigen::Vector2d reach(threshold, threshold / options_.inter_robot_b);
    if (((p - other.upper_bound()).array() > reach.array()).any() ||
        ((other.lower_bound() - p).array() > reach.array()).any()) {
      continue;
    }
    Eigen::Vector2d position, velocity;
    other.evaluate(state.tau, position, velocity);
    const Eigen::Vector2d delta = p - position;
    const Eigen::Vector2d e_sq_delta = e_sq_.cwiseProduct(delta);  // E^T E Delta
    double slope = 0.0;
    value += cubic_hinge(threshold * threshold, delta.dot(e_sq_delta), slope);
    if (slope != 0.0) {
      // d|E Delta|^2/dp = 2 E^2 Delta, d|E Delta|^2/dtau = -2 (E^2 Delta) . p_l'(tau)
      d_p += 2.0 * slope * e_sq_delta;
      d_tau -= 2.0 * slope * e_sq_delta.dot(velocity);
    }
  }
  gradient.p += options_.weight * d_p;
  gradient.tau += options_.weight * d_tau;
  return options_.weight * value;
}

// ----------------------------------------------------------------------------- DynamicsTerm

DynamicsTerm::DynamicsTerm(const DynamicsTermOptions& options) : options_(options) {
  require(finite_weight(options.weight), "DynamicsTerm", "weight must be finite and >= 0");
  require(finite_positive(options.max_speed), "DynamicsTerm", "max_speed must be finite and > 0");
  require(finite_positive(options.max_acceleration), "DynamicsTerm",
          "max_acceleration must be finite and > 0");
  require(finite_positive(options.max_curvature), "DynamicsTerm",
          "max_curvature must be finite and > 0");
  require(std::isfinite(options.curvature_speed_epsilon) && options.curvature_speed_epsilon >= 0.0,
          "DynamicsTerm", "curvature_speed_epsilon must be finite and >= 0");
}

double DynamicsTerm::evaluate(const SampleState& state, SampleGradient& gradient) const {
  const Eigen::Vector2d& v = state.v;
  const Eigen::Vector2d& a = state.a;
  if (!v.allFinite() || !a.allFinite()) return kNaN;
  double value = 0.0;
  Eigen::Vector2d d_v = Eigen::Vector2d::Zero();
  Eigen::Vector2d d_a = Eigen::Vector2d::Zero();
  double slope = 0.0;

  // Speed and acceleration: max(|x|^2 - x_max^2, 0)^3; cubic_hinge gives -3 s^2 for s = -(...).
  const double speed_sq = v.squaredNorm();
  value += cubic_hinge(-options_.max_speed * options_.max_speed, -speed_sq, slope);
  d_v += -2.0 * slope * v;  // d(s^3)/dv = 3 s^2 * 2 v
  const double acceleration_sq = a.squaredNorm();
  value +=
      cubic_hinge(-options_.max_acceleration * options_.max_acceleration, -acceleration_sq, slope);
  d_a += -2.0 * slope * a;

  // Curvature: kappa^2 = c^2 / D^3, c = v x a, D = |v|^2 + eps^2.
  const double eps = options_.curvature_speed_epsilon;
  const double denominator = speed_sq + eps * eps;
  if (denominator > 0.0) {
    const double c = v.x() * a.y() - v.y() * a.x();
    const double inv_d = 1.0 / denominator;
    const double inv_d3 = inv_d * inv_d * inv_d;
    const double kappa_sq = c * c * inv_d3;
    const double kappa_max_sq = options_.max_curvature * options_.max_curvature;
    value += cubic_hinge(-kappa_max_sq, -kappa_sq, slope);
    if (slope != 0.0) {
      const double outer = -slope;  // d(s^3)/d(kappa^2) = 3 s^2
      const Eigen::Vector2d dc_dv(a.y(), -a.x());
      const Eigen::Vector2d dc_da(-v.y(), v.x());
      d_v += outer * (2.0 * c * inv_d3 * dc_dv - 6.0 * c * c * inv_d3 * inv_d * v);
      d_a += outer * (2.0 * c * inv_d3 * dc_da);
    }
  }

  gradient.v += options_.weight * d_v;
  gradient.a += options_.weight * d_a;
  return options_.weight * value;
}

// ---------------------------------------------------------------------------- FormationTerm

namespace {

formation::FormationError make_error(const formation::PositionsRef& desired, int ego,
                                     const FormationTermOptions& options) {
  require(finite_weight(options.weight), "FormationTerm", "weight must be finite and >= 0");
  require(options.f_max > 0.0, "FormationTerm", "f_max must be > 0 (may be +inf)");
  require(ego >= 0 && ego < desired.cols(), "FormationTerm", "ego_index must be in [0, N)");
  return formation::FormationError(desired, options.formation);
}

}  // namespace

FormationTerm::FormationTerm(const formation::PositionsRef& desired_positions, int ego_index,
                             const FormationTermOptions& options)
    : options_(options),
      error_(make_error(desired_positions, ego_index, options)),
      ego_(ego_index),
      robots_(static_cast<std::size_t>(error_.num_robots())),
      set_(static_cast<std::size_t>(error_.num_robots()), false),
      positions_(formation::Positions::Zero(2, error_.num_robots())),
      velocities_(formation::Positions::Zero(2, error_.num_robots())),
      gradient_(formation::Positions::Zero(2, error_.num_robots())) {}

void FormationTerm::reset(TimeNs trajectory_start) {
  trajectory_start_ = trajectory_start;
  for (std::size_t u = 0; u < set_.size(); ++u) set_[u] = false;
}

bool FormationTerm::set_robot(int column, const PlannedTrajectory& trajectory) {
  if (column < 0 || column >= num_robots() || column == ego_) return false;
  const auto u = static_cast<std::size_t>(column);
  set_[u] = robots_[u].assign(trajectory, trajectory_start_);
  return set_[u];
}

bool FormationTerm::ready() const {
  for (std::size_t u = 0; u < set_.size(); ++u) {
    if (static_cast<int>(u) != ego_ && !set_[u]) return false;
  }
  return true;
}

double FormationTerm::evaluate(const SampleState& state, SampleGradient& gradient) const {
  if (!state.p.allFinite() || !std::isfinite(state.tau)) return kNaN;
  if (!ready()) return 0.0;
  const int n = num_robots();
  for (int u = 0; u < n; ++u) {
    if (u == ego_) {
      positions_.col(u) = state.p;
      velocities_.col(u).setZero();
      continue;
    }
    Eigen::Vector2d position, velocity;
    robots_[static_cast<std::size_t>(u)].evaluate(state.tau, position, velocity);
    positions_.col(u) = position;
    velocities_.col(u) = velocity;
  }
  const double f = error_.value_and_gradient(positions_, gradient_);
  if (!std::isfinite(f)) return kNaN;
  // phi(f) = f / (1 + f / f_max), phi'(f) = 1 / (1 + f / f_max)^2 (f >= 0).
  const double ratio = 1.0 + f / options_.f_max;
  const double value = f / ratio;
  const double scale = options_.weight / (ratio * ratio);
  double d_tau = 0.0;
  for (int u = 0; u < n; ++u) {
    if (u != ego_) d_tau += gradient_.col(u).dot(velocities_.col(u));
  }
  gradient.p += scale * gradient_.col(ego_);
  gradient.tau += scale * d_tau;
  return options_.weight * value;
}

}  // namespace react::planning
