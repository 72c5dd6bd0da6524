#include "react/planning/safety.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace react::planning {

std::string_view to_string(Violation violation) {
  switch (violation) {
    case Violation::kNone:
      return "none";
    case Violation::kNonFinite:
      return "non-finite trajectory";
    case Violation::kRobotDistance:
      return "too close to another robot";
    case Violation::kObstacleClearance:
      return "too close to an obstacle";
    case Violation::kSpeed:
      return "speed limit";
    case Violation::kAcceleration:
      return "acceleration limit";
    case Violation::kCurvature:
      return "curvature limit";
  }
  return "unknown";
}

namespace {

// How long choose_safe_trajectory's braking trajectory stands after its stop when the check
// looks at whole trajectories (check_horizon_s 0) [s].
constexpr double kBrakingHoldS = 1.5;

// The checked span of `trajectory` from `from`: [begin, end] every `step` (end included).
struct CheckSpan {
  TimeNs begin = 0;
  TimeNs end = 0;
  TimeNs step = 1;
};

CheckSpan check_span(const PlannedTrajectory& trajectory, TimeNs from, const SafetyLimits& limits) {
  CheckSpan span;
  span.begin = std::max(from, trajectory.start_time);
  span.end = trajectory.end_time();
  if (limits.check_horizon_s > 0.0 && std::isfinite(limits.check_horizon_s)) {
    span.end = std::min(span.end, from + from_seconds(limits.check_horizon_s));
  }
  span.step = std::max<TimeNs>(1, from_seconds(limits.check_step_s));
  return span;
}

// The clearance to the static points as a whole from p: the nearest one's distance (+infinity
// for none). The points sample obstacle surfaces, so "no closer than at the start" is measured
// against this, not point by point: a robot standing inside the clearance beside an obstacle
// may drive along it, past points ahead that come closer than they were but no closer than the
// nearest one already is (point by point, every way forward came closer to some point, and the
// robot stood there for ever: obstacle_rich, 2026-12-22).
double static_clearance(const Eigen::Vector2d& p, const SafetyEnvironment& environment) {
  double d = std::numeric_limits<double>::infinity();
  if (environment.static_points == nullptr) return d;
  for (const Eigen::Vector2d& point : *environment.static_points) {
    d = std::min(d, (point - p).norm());
  }
  return d;
}

// Calls visit(violation, d, limit, d_begin) for each clearance of position p at time t under
// its limit: to every other robot, static point and tracked obstacle, with d_begin the same
// clearance at `begin` from p_begin (for a static point: static_begin, the static points'
// clearance there); stops at the first call that returns true and returns true then.
template <class Visit>
bool visit_clearances(TimeNs t, const Eigen::Vector2d& p, TimeNs begin,
                      const Eigen::Vector2d& p_begin, double static_begin,
                      const SafetyEnvironment& environment, const SafetyLimits& limits,
                      Visit visit) {
  if (environment.others != nullptr) {
    for (const PlannedTrajectory& other : *environment.others) {
      if (other.pieces.empty()) continue;
      const double d = (other.position_at(t) - p).norm();
      if (d < limits.min_robot_distance &&
          visit(Violation::kRobotDistance, d, limits.min_robot_distance,
                (other.position_at(begin) - p_begin).norm())) {
        return true;
      }
    }
  }
  if (environment.static_points != nullptr) {
    for (const Eigen::Vector2d& point : *environment.static_points) {
      const double d = (point - p).norm();
      if (d < limits.min_obstacle_clearance &&
          visit(Violation::kObstacleClearance, d, limits.min_obstacle_clearance, static_begin)) {
        return true;
      }
    }
  }
  if (environment.obstacles != nullptr) {
    const double dt = to_seconds(t - environment.obstacles_stamp);
    const double dt_begin = to_seconds(begin - environment.obstacles_stamp);
    for (const TrackedObstacle& obstacle : *environment.obstacles) {
      const double d = (obstacle.position + obstacle.velocity * dt - p).norm() - obstacle.radius;
      if (d < limits.min_obstacle_clearance &&
          visit(Violation::kObstacleClearance, d, limits.min_obstacle_clearance,
                (obstacle.position + obstacle.velocity * dt_begin - p_begin).norm() -
                    obstacle.radius)) {
        return true;
      }
    }
  }
  return false;
}

// The next sample time after t in `span` (end + 1 past the end).
TimeNs next_sample(TimeNs t, const CheckSpan& span) {
  return t == span.end ? span.end + 1 : std::min(span.end, t + span.step);
}

}  // namespace

SafetyReport check_trajectory(const PlannedTrajectory& trajectory, TimeNs from,
                              const SafetyEnvironment& environment, const SafetyLimits& limits) {
  SafetyReport report;
  if (trajectory.pieces.empty()) {
    report.violation = Violation::kNonFinite;
    report.time = from;
    return report;
  }
  const CheckSpan span = check_span(trajectory, from, limits);
  const double slack = 1.0 + limits.tolerance;
  const auto fail = [&report](Violation v, TimeNs t, double value, double limit) {
    report = SafetyReport{v, t, value, limit};
  };
  // Already closer than a threshold at the start (after a stop beside another robot, or
  // tracking error): not a violation as long as the trajectory gets no closer than it is (to
  // each other robot, each tracked obstacle, and, by more than static_approach_tolerance, to
  // the static points as a whole), or no plan could ever pass and the robots would stay stuck
  // where they are.
  const Eigen::Vector2d p_begin = trajectory.position_at(span.begin);
  const double static_begin =
      static_clearance(p_begin, environment) - limits.static_approach_tolerance;
  for (TimeNs t = span.begin; t <= span.end; t = next_sample(t, span)) {
    const Eigen::Vector2d p = trajectory.position_at(t);
    const Eigen::Vector2d v = trajectory.velocity_at(t);
    const Eigen::Vector2d a = trajectory.acceleration_at(t);
    if (!p.allFinite() || !v.allFinite() || !a.allFinite()) {
      fail(Violation::kNonFinite, t, 0.0, 0.0);
      return report;
    }
    const double speed = v.norm();
    if (speed > limits.max_speed * slack) {
      fail(Violation::kSpeed, t, speed, limits.max_speed);
      return report;
    }
    if (a.norm() > limits.max_acceleration * slack) {
      fail(Violation::kAcceleration, t, a.norm(), limits.max_acceleration);
      return report;
    }
    if (speed >= limits.curvature_min_speed) {
      const double kappa = std::abs(v.x() * a.y() - v.y() * a.x()) / (speed * speed * speed);
      if (kappa > limits.max_curvature * slack) {
        fail(Violation::kCurvature, t, kappa, limits.max_curvature);
        return report;
      }
    }
    const auto too_close = [&](Violation violation, double d, double limit, double d_begin) {
      if (d >= d_begin) return false;
      fail(violation, t, d, limit);
      return true;
    };
    if (visit_clearances(t, p, span.begin, p_begin, static_begin, environment, limits, too_close)) {
      return report;
    }
  }
  return report;
}

double clearance_severity(const PlannedTrajectory& trajectory, TimeNs from,
                          const SafetyEnvironment& environment, const SafetyLimits& limits) {
  if (trajectory.pieces.empty()) return std::numeric_limits<double>::infinity();
  const CheckSpan span = check_span(trajectory, from, limits);
  const Eigen::Vector2d p_begin = trajectory.position_at(span.begin);
  const double static_begin = static_clearance(p_begin, environment);
  double severity = 0.0;
  for (TimeNs t = span.begin; t <= span.end; t = next_sample(t, span)) {
    const Eigen::Vector2d p = trajectory.position_at(t);
    if (!p.allFinite()) return std::numeric_limits<double>::infinity();
    const double urgency = 1.0 / (to_seconds(t - span.begin) + limits.severity_time_s);
    visit_clearances(t, p, span.begin, p_begin, static_begin, environment, limits,
                     [&](Violation, double d, double limit, double d_begin) {
                       severity = std::max(severity, (std::min(limit, d_begin) - d) * urgency);
                       return false;
                     });
  }
  return severity;
}

PlannedTrajectory braking_trajectory(const Eigen::Vector2d& position,
                                     const Eigen::Vector2d& velocity,
                                     const Eigen::Vector2d& acceleration, TimeNs now,
                                     double max_deceleration, double hold_s) {
  // A rest-to-rest-like quintic from (p, v, a) to (p + d u, 0, 0): with duration T and stop
  // distance d = v T / 2 the mean deceleration is v / T; T = 1.875 v / a_max keeps the peak of
  // the quintic's deceleration profile near a_max. A standing robot gets a short hold.
  const double speed = velocity.norm();
  const double deceleration = max_deceleration > 0.0 ? max_deceleration : 1.0;
  const double duration = std::max(0.1, 1.875 * speed / deceleration);
  const Eigen::Vector2d end = position + velocity * (duration / 2.0);
  // Quintic coefficients for p(0) = p0, p'(0) = v0, p''(0) = a0, p(T) = p1, p'(T) = 0,
  // p''(T) = 0, per dimension (closed form of the boundary-value problem).
  QuinticPiece piece;
  piece.duration = duration;
  const double T = duration;
  const double T2 = T * T;
  const double T3 = T2 * T;
  const double T4 = T3 * T;
  const double T5 = T4 * T;
  for (int d = 0; d < 2; ++d) {
    const double p0 = position(d);
    const double v0 = velocity(d);
    const double a0 = acceleration.allFinite() ? acceleration(d) : 0.0;
    const double p1 = end(d);
    const double h = p1 - p0;
    piece.coefficients(d, 0) = p0;
    piece.coefficients(d, 1) = v0;
    piece.coefficients(d, 2) = a0 / 2.0;
    piece.coefficients(d, 3) = (20.0 * h - 12.0 * v0 * T - 3.0 * a0 * T2) / (2.0 * T3);
    piece.coefficients(d, 4) = (-30.0 * h + 16.0 * v0 * T + 3.0 * a0 * T2) / (2.0 * T4);
    piece.coefficients(d, 5) = (12.0 * h - 6.0 * v0 * T - a0 * T2) / (2.0 * T5);
  }
  PlannedTrajectory braking;
  braking.start_time = now;
  braking.stamp = now;
  braking.pieces = {piece};
  if (hold_s > 0.0 && std::isfinite(hold_s)) {
    QuinticPiece hold;
    hold.duration = hold_s;
    hold.coefficients.setZero();
    hold.coefficients.col(0) = end;
    braking.pieces.push_back(hold);
  }
  return braking;
}

SafePlan choose_safe_trajectory(const PlannedTrajectory& candidate,
                                const std::optional<PlannedTrajectory>& previous,
                                const Eigen::Vector2d& position, const Eigen::Vector2d& velocity,
                                const Eigen::Vector2d& acceleration, TimeNs now,
                                const SafetyEnvironment& environment, const SafetyLimits& limits) {
  SafePlan plan;
  plan.candidate_report = check_trajectory(candidate, now, environment, limits);
  if (plan.candidate_report.ok()) {
    plan.trajectory = candidate;
    plan.outcome = PlanOutcome::kOptimized;
    return plan;
  }
  // The previous trajectory, while it still runs, checked once for both uses below.
  const bool has_previous = previous && !previous->pieces.empty() && previous->end_time() > now;
  const SafetyReport kept =
      has_previous ? check_trajectory(*previous, now, environment, limits) : SafetyReport{};
  if (has_previous && kept.ok()) {
    plan.trajectory = *previous;
    plan.outcome = PlanOutcome::kKeptPrevious;
    return plan;
  }
  // Braking, then standing for as long as the check looks ahead. The stop is checked against
  // everything, the standing against the tracked obstacles only: the other robots plan round a
  // standing robot (its trajectory tells them where it stands), an obstacle does not, and a
  // robot that brakes in the way of one that will hit it once it stands must not pass.
  plan.trajectory =
      braking_trajectory(position, velocity, acceleration, now, limits.max_acceleration,
                         limits.check_horizon_s > 0.0 ? limits.check_horizon_s : kBrakingHoldS);
  plan.trajectory.robot_id = candidate.robot_id;
  plan.trajectory.formation_id = candidate.formation_id;
  plan.outcome = PlanOutcome::kBraking;
  PlannedTrajectory stop = plan.trajectory;
  stop.pieces.resize(1);
  SafetyEnvironment obstacles_only;
  obstacles_only.obstacles = environment.obstacles;
  obstacles_only.obstacles_stamp = environment.obstacles_stamp;
  SafetyReport braking = check_trajectory(stop, now, environment, limits);
  if (braking.ok()) braking = check_trajectory(plan.trajectory, now, obstacles_only, limits);
  if (braking.ok()) return plan;
  // Nothing is safe: the least severe clearance violation (safety.hpp), then the latest first
  // violation. The candidate and the previous plan take over only when strictly better (and
  // never a non-finite trajectory).
  struct Rank {
    double severity;
    TimeNs first_violation;
    bool better_than(const Rank& other) const {
      constexpr double kEqual = 1e-9;  // [m/s]
      if (severity < other.severity - kEqual) return true;
      return severity <= other.severity + kEqual && first_violation > other.first_violation;
    }
  };
  const auto rank = [&](const PlannedTrajectory& t, const SafetyReport& r) {
    return Rank{clearance_severity(t, now, environment, limits), r.time};
  };
  Rank best{std::max(clearance_severity(stop, now, environment, limits),
                     clearance_severity(plan.trajectory, now, obstacles_only, limits)),
            braking.time};
  const auto usable = [](const SafetyReport& r) { return r.violation != Violation::kNonFinite; };
  if (usable(plan.candidate_report)) {
    const Rank r = rank(candidate, plan.candidate_report);
    if (r.better_than(best)) {
      best = r;
      plan.trajectory = candidate;
      plan.outcome = PlanOutcome::kLeastUnsafe;
    }
  }
  if (has_previous && usable(kept) && rank(*previous, kept).better_than(best)) {
    plan.trajectory = *previous;
    plan.outcome = PlanOutcome::kKeptPrevious;
  }
  return plan;
}

}  // namespace react::planning
