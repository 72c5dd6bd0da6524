#include "react/vehicle/aeb.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "errors.hpp"
#include "react/vehicle/footprint.hpp"

namespace react::vehicle {
namespace {

// "Smaller than now": clearances that do not shrink by more than this are not approaching.
constexpr double kCloserEpsilon = 1e-9;

// Constant speed and curvature from a pose.
struct ArcMotion {
  Pose2 start;
  double speed = 0.0;      // [m/s], signed
  double curvature = 0.0;  // [1/m]

  Pose2 at(double t) const {
    const double distance = speed * t;
    const double phi = curvature * distance;
    // Displacement in the start frame: (sin(phi), 1 - cos(phi)) / kappa, by its series where
    // phi is tiny (no division by a vanishing curvature).
    double forward = 0.0;
    double left = 0.0;
    if (std::abs(phi) < 1e-4) {
      forward = distance * (1.0 - phi * phi / 6.0);
      left = 0.5 * distance * phi * (1.0 - phi * phi / 12.0);
    } else {
      forward = std::sin(phi) / curvature;
      left = (1.0 - std::cos(phi)) / curvature;
    }
    const double c = std::cos(start.heading);
    const double s = std::sin(start.heading);
    Pose2 pose;
    pose.position =
        start.position + Eigen::Vector2d(c * forward - s * left, s * forward + c * left);
    pose.heading = start.heading + phi;
    return pose;
  }
};

bool finite(const Pose2& pose) { return pose.position.allFinite() && std::isfinite(pose.heading); }

// now - stamp [s]; +infinity where the difference overflows int64 (absurd stamps), which reads
// as stale rather than as undefined behaviour.
double age_of(TimeNs now, TimeNs stamp) {
  constexpr TimeNs kMax = std::numeric_limits<TimeNs>::max();
  constexpr TimeNs kMin = std::numeric_limits<TimeNs>::min();
  if ((stamp < 0 && now > kMax + stamp) || (stamp > 0 && now < kMin + stamp)) {
    return std::numeric_limits<double>::infinity();
  }
  return to_seconds(now - stamp);
}

// Distance from the rear axle to the farthest body corner.
double body_reach(const VehicleOptions& vehicle) {
  return std::hypot(std::max(vehicle.length - vehicle.rear_overhang, vehicle.rear_overhang),
                    0.5 * vehicle.width);
}

// Fastest any body point moves: v (1 - kappa y, kappa x) for a point (x, y) of the body frame
// at most `reach` from the rear axle.
double fastest_point(const ArcMotion& motion, double reach) {
  return std::abs(motion.speed) * (1.0 + std::abs(motion.curvature) * reach);
}

// The sampled prediction of the ego robot, computed once per call and shared by every object.
struct EgoSamples {
  std::array<double, AebOptions::kMaxSamples + 1> time{};
  std::array<OrientedBox, AebOptions::kMaxSamples + 1> body{};
  int count = 0;         // samples 0..count
  double step = 0.0;     // time[k] = min(k step, horizon)
  double max_speed = 0;  // fastest point of the body [m/s]
};

// The first time at which the clearance `clearance(k)` (at sample k) becomes a threat under the
// rule in aeb.hpp; +infinity if none before `not_after`. `closing_speed` bounds how fast the
// clearance can shrink (the fastest point of each side: distances between rigid bodies are
// 1-Lipschitz in their points' displacements), so samples where it cannot have reached the
// margin yet are skipped (conservative advancement): far objects cost a few samples, not all.
template <class Clearance>
double first_threat(const EgoSamples& ego, double margin, double closing_speed, double not_after,
                    Clearance clearance) {
  const double now = clearance(0);
  double previous = now;  // clearance at sample k - 1
  int k = 1;
  // From sample `from` with clearance c, moves k past the samples that surely stay outside the
  // margin; false if that is the rest of the horizon.
  const auto advance = [&](int from, double c) {
    if (c <= margin) {
      previous = c;
      k = from + 1;
      return true;
    }
    if (closing_speed <= 0.0) return false;
    const double safe_until = ego.time[from] + (c - margin) / closing_speed;
    // Not finite (an infinite clearance or closing speed from absurd magnitudes): no sample
    // index can be made of it, and a clearance that cannot be bounded is no threat found.
    if (!std::isfinite(safe_until) || safe_until >= ego.time[ego.count]) return false;
    // time[j] = j step <= safe_until < horizon, so j < count.
    const int j = std::max(from, static_cast<int>(std::floor(safe_until / ego.step)));
    previous = j == from ? c : clearance(j);
    k = j + 1;
    return true;
  };
  if (!advance(0, now)) return std::numeric_limits<double>::infinity();
  while (k <= ego.count) {
    if (ego.time[k - 1] >= not_after) break;  // cannot beat the threat already found
    const double c = clearance(k);
    if (c < margin && c < now - kCloserEpsilon) {
      if (previous < margin) return ego.time[k - 1];  // already inside the margin, now closing
      // previous >= margin > c; exact for clearances linear in time.
      const double dt = ego.time[k] - ego.time[k - 1];
      return ego.time[k - 1] + dt * (previous - margin) / (previous - c);
    }
    if (!advance(k, c)) break;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

std::string_view to_string(ThreatKind kind) {
  switch (kind) {
    case ThreatKind::kNone:
      return "none";
    case ThreatKind::kInvalidInput:
      return "invalid input";
    case ThreatKind::kScanPoint:
      return "scan point";
    case ThreatKind::kObstacle:
      return "obstacle";
    case ThreatKind::kRobot:
      return "robot";
  }
  return "unknown";
}

react::Result<bool> validate(const AebOptions& o) {
  using detail::invalid;
  const auto finite_at_least = [](double x, double low) { return std::isfinite(x) && x >= low; };
  if (!std::isfinite(o.brake_ttc_s) || o.brake_ttc_s <= 0.0) {
    return invalid("AebOptions.brake_ttc_s", "must be finite and > 0", o.brake_ttc_s);
  }
  if (!finite_at_least(o.release_ttc_s, o.brake_ttc_s)) {
    return invalid("AebOptions.release_ttc_s", "must be finite and >= brake_ttc_s",
                   o.release_ttc_s);
  }
  if (!finite_at_least(o.min_hold_s, 0.0)) {
    return invalid("AebOptions.min_hold_s", "must be finite and >= 0", o.min_hold_s);
  }
  if (!finite_at_least(o.horizon_s, o.release_ttc_s)) {
    return invalid("AebOptions.horizon_s", "must be finite and >= release_ttc_s", o.horizon_s);
  }
  if (!std::isfinite(o.step_s) || o.step_s <= 0.0 || o.step_s > o.horizon_s ||
      std::ceil(o.horizon_s / o.step_s) > AebOptions::kMaxSamples) {
    return invalid("AebOptions.step_s",
                   "must be in (0, horizon_s] with horizon_s / step_s <= " +
                       std::to_string(AebOptions::kMaxSamples),
                   o.step_s);
  }
  if (!finite_at_least(o.margin, 0.0)) {
    return invalid("AebOptions.margin", "must be finite and >= 0", o.margin);
  }
  if (!finite_at_least(o.mask_margin, 0.0)) {
    return invalid("AebOptions.mask_margin", "must be finite and >= 0", o.mask_margin);
  }
  if (!finite_at_least(o.max_mask_age_s, 0.0)) {
    return invalid("AebOptions.max_mask_age_s", "must be finite and >= 0", o.max_mask_age_s);
  }
  if (!finite_at_least(o.max_state_age_s, o.max_mask_age_s)) {
    return invalid("AebOptions.max_state_age_s", "must be finite and >= max_mask_age_s",
                   o.max_state_age_s);
  }
  if (!finite_at_least(o.stopped_speed, 0.0)) {
    return invalid("AebOptions.stopped_speed", "must be finite and >= 0", o.stopped_speed);
  }
  return true;
}

TimeToCollision time_to_collision(const AebInputs& inputs, const VehicleOptions& vehicle,
                                  const AebOptions& options) {
  TimeToCollision result;
  const VehicleState& ego = inputs.ego;
  if (!validate(vehicle) || !validate(options) || !finite(ego.pose) || !std::isfinite(ego.speed) ||
      !std::isfinite(ego.steering)) {
    result.ttc = 0.0;
    result.kind = ThreatKind::kInvalidInput;
    return result;
  }
  const double max_delta = vehicle.max_steering_angle;
  const auto curvature_of = [&](double steering) {
    return std::tan(std::clamp(steering, -max_delta, max_delta)) / vehicle.wheelbase;
  };

  // The ego's predicted speed: measured or commanded, whichever is larger (see aeb.hpp).
  double speed = std::clamp(ego.speed, -vehicle.max_speed, vehicle.max_speed);
  const VehicleCommand& command = inputs.command;
  if (!command.emergency_stop && std::isfinite(command.speed) &&
      std::abs(command.speed) > std::abs(speed)) {
    speed = std::clamp(command.speed, -vehicle.max_speed, vehicle.max_speed);
  }
  // The two arcs (aeb.hpp): the measured steering's, and the commanded steering's when it is a
  // number and gives another curvature.
  std::array<double, 2> arc_curvatures = {curvature_of(ego.steering), 0.0};
  int arcs = 1;
  if (std::isfinite(command.steering)) {
    arc_curvatures[1] = curvature_of(command.steering);
    if (arc_curvatures[1] != arc_curvatures[0]) arcs = 2;
  }

  const double ego_body_reach = body_reach(vehicle);
  EgoSamples samples;
  samples.count = static_cast<int>(std::ceil(options.horizon_s / options.step_s));
  samples.step = options.step_s;

  // Objects farther than the ego's reach (plus their own travel and size) cannot be hit.
  const double ego_reach = std::abs(speed) * options.horizon_s + ego_body_reach + options.margin;
  const Eigen::Vector2d& here = ego.pose.position;
  const auto is_stale = [&](double age) { return !(std::abs(age) <= options.max_state_age_s); };
  const double age_of_obstacles = age_of(inputs.now, inputs.obstacles_stamp);
  const bool obstacles_stale = is_stale(age_of_obstacles);
  const bool obstacles_fresh = std::abs(age_of_obstacles) <= options.max_mask_age_s;

  const auto consider = [&](double ttc, ThreatKind kind, std::size_t index) {
    if (ttc < result.ttc) {
      result.ttc = ttc;
      result.kind = kind;
      result.index = index;
    }
  };
  // Finite and physical (the velocity bound keeps every product below finite; aeb.hpp).
  const auto valid_obstacle = [](const TrackedObstacle& o) {
    return o.position.allFinite() && o.velocity.allFinite() && std::isfinite(o.radius) &&
           o.radius >= 0.0 && o.velocity.norm() <= kMaxObstacleSpeed;
  };
  const auto valid_robot = [&](const RobotState& r) {
    return finite(r.pose) && std::isfinite(r.speed) && std::isfinite(r.steering);
  };
  const auto is_self = [&](const RobotState& r) {
    return inputs.self_id.has_value() && r.robot_id == *inputs.self_id;
  };
  // A robot's motion from its stamp: along its arc, or static at its last pose when stale.
  const auto robot_motion = [&](const RobotState& r, bool stale) {
    ArcMotion motion;
    motion.start = r.pose;
    motion.speed = stale ? 0.0 : std::clamp(r.speed, -vehicle.max_speed, vehicle.max_speed);
    motion.curvature = curvature_of(r.steering);
    return motion;
  };

  // Validity and staleness are counted once, not per arc.
  for (const TrackedObstacle& o : inputs.obstacles) {
    if (!valid_obstacle(o)) {
      ++result.ignored;
    } else if (obstacles_stale) {
      ++result.stale;
    }
  }
  for (const RobotState& r : inputs.robots) {
    if (is_self(r)) continue;
    if (!valid_robot(r)) {
      ++result.ignored;
    } else if (is_stale(age_of(inputs.now, r.stamp))) {
      ++result.stale;
    }
  }
  for (const Eigen::Vector2d& p : inputs.scan_points) {
    if (!p.allFinite()) ++result.ignored;
  }

  // Scan points, static, unless a fresh obstacle or robot state explains them.
  const auto masked = [&](const Eigen::Vector2d& p) {
    if (obstacles_fresh) {
      for (const TrackedObstacle& o : inputs.obstacles) {
        if (!valid_obstacle(o)) continue;
        const Eigen::Vector2d centre = o.position + o.velocity * age_of_obstacles;
        if ((p - centre).norm() - o.radius <= options.mask_margin) return true;
      }
    }
    for (const RobotState& r : inputs.robots) {
      if (is_self(r) || !valid_robot(r)) continue;
      const double age = age_of(inputs.now, r.stamp);
      if (!(std::abs(age) <= options.max_mask_age_s)) continue;
      // Cheap test first: farther than the robot can be from where it was.
      const double within = ego_body_reach + options.mask_margin + std::abs(r.speed * age);
      if ((p - r.pose.position).norm() > within) continue;
      if (signed_distance(footprint_at(robot_motion(r, false).at(age), vehicle), p) <=
          options.mask_margin) {
        return true;
      }
    }
    return false;
  };

  // The ego at rest where it is: what a moving object does to it if it brakes (aeb.hpp,
  // "Braking must help").
  EgoSamples at_rest;
  at_rest.count = samples.count;
  at_rest.step = samples.step;
  const OrientedBox body_now = footprint_at(ego.pose, vehicle);
  for (int k = 0; k <= at_rest.count; ++k) {
    at_rest.time[k] = std::min(options.horizon_s, k * options.step_s);
    at_rest.body[k] = body_now;
  }
  // A moving object's threat at `ttc` counts unless it reaches the ego at rest no more than one
  // step later: then braking cannot delay the contact (it comes from behind or the side, faster
  // than the ego leaves, or the ego only creeps), and is left to the planner, which can get the
  // robot out of the way.
  const auto braking_helps = [&](double ttc, double closing_at_rest, auto clearance_at_rest) {
    if (!std::isfinite(ttc) || ttc >= result.ttc) return true;  // `consider` drops it anyway
    const double at_rest_ttc = first_threat(at_rest, options.margin, closing_at_rest,
                                            ttc + 2.0 * options.step_s, clearance_at_rest);
    if (at_rest_ttc <= ttc + options.step_s) {
      result.braking_cannot_help = true;
      return false;
    }
    return true;
  };

  for (int arc = 0; arc < arcs; ++arc) {
    ArcMotion ego_motion;
    ego_motion.start = ego.pose;
    ego_motion.speed = speed;
    ego_motion.curvature = arc_curvatures[arc];
    samples.max_speed = fastest_point(ego_motion, ego_body_reach);
    for (int k = 0; k <= samples.count; ++k) {
      samples.time[k] = std::min(options.horizon_s, k * options.step_s);
      samples.body[k] = footprint_at(ego_motion.at(samples.time[k]), vehicle);
    }

    // Tracked obstacles.
    for (std::size_t i = 0; i < inputs.obstacles.size(); ++i) {
      const TrackedObstacle& o = inputs.obstacles[i];
      if (!valid_obstacle(o)) continue;
      const Eigen::Vector2d velocity = obstacles_stale ? Eigen::Vector2d::Zero() : o.velocity;
      const Eigen::Vector2d centre =
          obstacles_stale ? o.position
                          : Eigen::Vector2d(o.position + o.velocity * age_of_obstacles);
      const double reach = ego_reach + velocity.norm() * options.horizon_s + o.radius;
      if ((centre - here).norm() > reach) continue;
      const double closing = samples.max_speed + velocity.norm();
      const auto clearance_to = [&](const EgoSamples& at) {
        return [&](int k) {
          const Eigen::Vector2d c = centre + velocity * at.time[k];
          return signed_distance(at.body[k], c) - o.radius;
        };
      };
      const double ttc =
          first_threat(samples, options.margin, closing, result.ttc, clearance_to(samples));
      if (braking_helps(ttc, velocity.norm(), clearance_to(at_rest))) {
        consider(ttc, ThreatKind::kObstacle, i);
      }
    }

    // Other robots.
    for (std::size_t i = 0; i < inputs.robots.size(); ++i) {
      const RobotState& r = inputs.robots[i];
      if (is_self(r) || !valid_robot(r)) continue;
      const double age = age_of(inputs.now, r.stamp);
      const bool stale = is_stale(age);
      const ArcMotion motion = robot_motion(r, stale);
      const double from = stale ? 0.0 : age;  // static at the last pose: no extrapolation
      const double reach = ego_reach + std::abs(motion.speed) * options.horizon_s + ego_body_reach;
      if ((motion.at(from).position - here).norm() > reach) continue;
      const double other_speed = fastest_point(motion, ego_body_reach);
      const auto clearance_to = [&](const EgoSamples& at) {
        return [&](int k) {
          return signed_distance(at.body[k], footprint_at(motion.at(from + at.time[k]), vehicle));
        };
      };
      const double ttc = first_threat(samples, options.margin, samples.max_speed + other_speed,
                                      result.ttc, clearance_to(samples));
      if (braking_helps(ttc, other_speed, clearance_to(at_rest))) {
        consider(ttc, ThreatKind::kRobot, i);
      }
    }

    for (std::size_t i = 0; i < inputs.scan_points.size(); ++i) {
      const Eigen::Vector2d& p = inputs.scan_points[i];
      if (!p.allFinite() || (p - here).norm() > ego_reach || masked(p)) continue;
      consider(first_threat(samples, options.margin, samples.max_speed, result.ttc,
                            [&](int k) { return signed_distance(samples.body[k], p); }),
               ThreatKind::kScanPoint, i);
    }
  }
  return result;
}

react::Result<EmergencyBrake> EmergencyBrake::create(const VehicleOptions& vehicle,
                                                     const AebOptions& options) {
  if (auto valid = validate(vehicle); !valid) return valid.error();
  if (auto valid = validate(options); !valid) return valid.error();
  return EmergencyBrake(vehicle, options);
}

void EmergencyBrake::reset() {
  braking_ = false;
  clear_since_.reset();
}

AebDecision EmergencyBrake::update(const AebInputs& inputs) {
  AebDecision decision;
  decision.ttc = time_to_collision(inputs, vehicle_, options_);
  const double ttc = decision.ttc.ttc;
  if (!braking_) {
    if (ttc < options_.brake_ttc_s) {
      braking_ = true;
      clear_since_.reset();
      decision.engaged = true;
    }
  } else if (ttc > options_.release_ttc_s) {
    if (!clear_since_) clear_since_ = inputs.now;
    if (age_of(inputs.now, *clear_since_) >= options_.min_hold_s) reset();
  } else {
    clear_since_.reset();
  }

  decision.braking = braking_;
  if (braking_) {
    // Held while moving, the command's once stopped (aeb.hpp, Decision); straight when the one
    // to use is not a number.
    const double held = inputs.ego.steering;
    const double commanded = inputs.command.steering;
    const bool stopped =
        std::isfinite(inputs.ego.speed) && std::abs(inputs.ego.speed) <= options_.stopped_speed;
    double steering = 0.0;
    if (stopped && std::isfinite(commanded)) {
      steering = commanded;
    } else if (std::isfinite(held)) {
      steering = held;
    }
    decision.command.speed = 0.0;
    decision.command.emergency_stop = true;
    decision.command.steering =
        std::clamp(steering, -vehicle_.max_steering_angle, vehicle_.max_steering_angle);
  } else {
    decision.command = inputs.command;
  }
  return decision;
}

}  // namespace react::vehicle
