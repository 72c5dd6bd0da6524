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
    case Violation::kMovingObstacleClearance:
      return "too close to a moving obstacle";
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
  // A robot that starts inside another robot's clearance is measured against what standing
  // where it starts would give as well: the other plans round it too, so a plan no closer than
  // standing is not refused for the other's approach (two robots that started 0.31 m apart each
  // refused every plan for the other's plan coming closer, and stood there: Monte Carlo field
  // seed 816810478). A tracked obstacle does not plan round the robot: standing while it comes
  // closer breaks the clearance like any plan, so that a plan out of its way ranks as safer
  // (safety_test.cpp: StandingWhileATrackedObstacleComesCloserIsUnsafe).
  const auto reference = [&](double d_begin, double limit, double d_standing) {
    return d_begin < limit ? std::min(d_begin, d_standing) : d_begin;
  };
  if (environment.others != nullptr) {
    for (const PlannedTrajectory& other : *environment.others) {
      if (other.pieces.empty()) continue;
      const Eigen::Vector2d q = other.position_at(t);
      const double d = (q - p).norm();
      if (d < limits.min_robot_distance &&
          visit(Violation::kRobotDistance, d, limits.min_robot_distance,
                reference((other.position_at(begin) - p_begin).norm(), limits.min_robot_distance,
                          (q - p_begin).norm()))) {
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
      const Eigen::Vector2d q = obstacle.position + obstacle.velocity * dt;
      const double d = (q - p).norm() - obstacle.radius;
      if (d < limits.min_obstacle_clearance &&
          visit(Violation::kMovingObstacleClearance, d, limits.min_obstacle_clearance,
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

// |v x a| / |v|^3.
double curvature(const Eigen::Vector2d& v, const Eigen::Vector2d& a) {
  const double speed = v.norm();
  return std::abs(v.x() * a.y() - v.y() * a.x()) / (speed * speed * speed);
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
      const double kappa = curvature(v, a);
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

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The tracked obstacles of `environment` alone.
SafetyEnvironment obstacles_of(const SafetyEnvironment& environment) {
  SafetyEnvironment obstacles;
  obstacles.obstacles = environment.obstacles;
  obstacles.obstacles_stamp = environment.obstacles_stamp;
  return obstacles;
}

// How deep a clearance breach at t weighs: per second until it, plus severity_time_s.
double urgency(TimeNs t, TimeNs begin, const SafetyLimits& limits) {
  return 1.0 / (to_seconds(t - begin) + limits.severity_time_s);
}

// Raises `worst` by each clearance breach of position p at t (clearance_severity's measure).
void add_breaches(TimeNs t, const Eigen::Vector2d& p, TimeNs begin, const Eigen::Vector2d& p_begin,
                  double static_begin, const SafetyEnvironment& environment,
                  const SafetyLimits& limits, Unsafety& worst) {
  const double w = urgency(t, begin, limits);
  visit_clearances(t, p, begin, p_begin, static_begin, environment, limits,
                   [&](Violation, double d, double limit, double d_begin) {
                     worst.clearance =
                         std::max(worst.clearance, (std::min(limit, d_begin) - d) * w);
                     return false;
                   });
}

// The clearance breaches over the check span, and with `with_limits` the limits' excess.
Unsafety measure_check_span(const PlannedTrajectory& trajectory, TimeNs from,
                            const SafetyEnvironment& environment, const SafetyLimits& limits,
                            bool with_limits) {
  if (trajectory.pieces.empty()) return {kInf, kInf};
  const CheckSpan span = check_span(trajectory, from, limits);
  const Eigen::Vector2d p_begin = trajectory.position_at(span.begin);
  const double static_begin = static_clearance(p_begin, environment);
  const double slack = 1.0 + limits.tolerance;
  Unsafety worst;
  for (TimeNs t = span.begin; t <= span.end; t = next_sample(t, span)) {
    const Eigen::Vector2d p = trajectory.position_at(t);
    if (!p.allFinite()) return {kInf, kInf};
    add_breaches(t, p, span.begin, p_begin, static_begin, environment, limits, worst);
    if (!with_limits) continue;
    const Eigen::Vector2d v = trajectory.velocity_at(t);
    const Eigen::Vector2d a = trajectory.acceleration_at(t);
    if (!v.allFinite() || !a.allFinite()) return {kInf, kInf};
    const double w = urgency(t, span.begin, limits);
    const auto excess = [&](double value, double limit) {
      worst.limits = std::max(worst.limits, (value / (limit * slack) - 1.0) * w);
    };
    const double speed = v.norm();
    excess(speed, limits.max_speed);
    excess(a.norm(), limits.max_acceleration);
    if (speed >= limits.curvature_min_speed) {
      excess(curvature(v, a), limits.max_curvature);
    }
  }
  return worst;
}

// unsafety() with check_trajectory's `report` of the same trajectory already at hand.
Unsafety unsafety_given(const PlannedTrajectory& trajectory, const SafetyReport& report,
                        TimeNs from, const SafetyEnvironment& environment,
                        const SafetyLimits& limits) {
  if (trajectory.pieces.empty()) return {kInf, kInf};
  // Within the check horizon: what check_trajectory refuses, measured.
  Unsafety worst;
  if (!report.ok()) worst = measure_check_span(trajectory, from, environment, limits, true);
  // Beyond it, to the obstacle horizon: the tracked obstacles.
  if (environment.obstacles == nullptr || environment.obstacles->empty()) return worst;
  const CheckSpan span = check_span(trajectory, from, limits);
  const Eigen::Vector2d p_begin = trajectory.position_at(span.begin);
  const SafetyEnvironment obstacles = obstacles_of(environment);
  const TimeNs end = from + from_seconds(limits.obstacle_horizon_s);
  for (TimeNs t = span.end + span.step; t <= end; t += span.step) {
    const Eigen::Vector2d p = trajectory.position_at(t);
    if (!p.allFinite()) return {kInf, kInf};
    add_breaches(t, p, span.begin, p_begin, 0.0, obstacles, limits, worst);
  }
  return worst;
}

}  // namespace

double clearance_severity(const PlannedTrajectory& trajectory, TimeNs from,
                          const SafetyEnvironment& environment, const SafetyLimits& limits) {
  return measure_check_span(trajectory, from, environment, limits, false).clearance;
}

bool Unsafety::less_than(const Unsafety& other) const {
  constexpr double kEqual = 1e-9;
  if (clearance < other.clearance - kEqual) return true;
  return clearance <= other.clearance + kEqual && limits < other.limits - kEqual;
}

Unsafety unsafety(const PlannedTrajectory& trajectory, TimeNs from,
                  const SafetyEnvironment& environment, const SafetyLimits& limits) {
  return unsafety_given(trajectory, check_trajectory(trajectory, from, environment, limits), from,
                        environment, limits);
}

namespace {

// The quintic with p, p', p'' = (p0, v0, a0) at 0 and (p1, v1, a1) at h, per dimension.
QuinticPiece hermite_quintic(const Eigen::Vector2d& p0, const Eigen::Vector2d& v0,
                             const Eigen::Vector2d& a0, const Eigen::Vector2d& p1,
                             const Eigen::Vector2d& v1, const Eigen::Vector2d& a1, double h) {
  QuinticPiece piece;
  piece.duration = h;
  const double h2 = h * h, h3 = h2 * h, h4 = h3 * h, h5 = h4 * h;
  for (int d = 0; d < 2; ++d) {
    const double dp = p1(d) - p0(d);
    piece.coefficients(d, 0) = p0(d);
    piece.coefficients(d, 1) = v0(d);
    piece.coefficients(d, 2) = a0(d) / 2.0;
    piece.coefficients(d, 3) =
        (20.0 * dp - (8.0 * v1(d) + 12.0 * v0(d)) * h - (3.0 * a0(d) - a1(d)) * h2) / (2.0 * h3);
    piece.coefficients(d, 4) =
        (-30.0 * dp + (14.0 * v1(d) + 16.0 * v0(d)) * h + (3.0 * a0(d) - 2.0 * a1(d)) * h2) /
        (2.0 * h4);
    piece.coefficients(d, 5) =
        (12.0 * dp - 6.0 * (v1(d) + v0(d)) * h - (a0(d) - a1(d)) * h2) / (2.0 * h5);
  }
  return piece;
}

// With hold_s > 0 (and finite), a last piece standing at `at` for hold_s.
void append_hold(PlannedTrajectory& trajectory, const Eigen::Vector2d& at, double hold_s) {
  if (!(hold_s > 0.0 && std::isfinite(hold_s))) return;
  QuinticPiece hold;
  hold.duration = hold_s;
  hold.coefficients.setZero();
  hold.coefficients.col(0) = at;
  trajectory.pieces.push_back(hold);
}

// The quintic for p(0) = p0, p'(0) = v0, p''(0) = a0, p(T) = p1, p'(T) = 0, p''(T) = 0, per
// dimension (closed form of the boundary-value problem), and, with hold_s > 0, a second piece
// standing at p1 for hold_s.
PlannedTrajectory quintic_to_rest(const Eigen::Vector2d& p0, const Eigen::Vector2d& v0,
                                  const Eigen::Vector2d& a0, const Eigen::Vector2d& p1, double T,
                                  TimeNs now, double hold_s) {
  const QuinticPiece piece =
      hermite_quintic(p0, v0, a0, p1, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), T);
  PlannedTrajectory trajectory;
  trajectory.start_time = now;
  trajectory.stamp = now;
  trajectory.pieces = {piece};
  append_hold(trajectory, p1, hold_s);
  return trajectory;
}

}  // namespace

PlannedTrajectory rest_to_rest_trajectory(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                          double duration, TimeNs now, double hold_s) {
  return quintic_to_rest(from, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), to, duration, now,
                         hold_s);
}

PlannedTrajectory arc_trajectory(const Eigen::Vector2d& from, double heading, double radius,
                                 double turn, double duration, TimeNs now, double hold_s,
                                 int pieces) {
  PlannedTrajectory trajectory;
  trajectory.start_time = now;
  trajectory.stamp = now;
  pieces = std::clamp(pieces, 1, 32);
  const double side = turn >= 0.0 ? 1.0 : -1.0;  // +1 left, -1 right
  const Eigen::Vector2d centre =
      from + side * radius * Eigen::Vector2d(-std::sin(heading), std::cos(heading));
  const double length = std::abs(turn) * radius;
  // s(t) = L (10 u^3 - 15 u^4 + 6 u^5), u = t / T; the state on the circle at arc length s.
  const auto state = [&](double t, Eigen::Vector2d& p, Eigen::Vector2d& v, Eigen::Vector2d& a) {
    const double u = t / duration;
    const double s = length * u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
    const double ds = length * u * u * (30.0 + u * (-60.0 + 30.0 * u)) / duration;
    const double dds = length * u * (60.0 + u * (-180.0 + 120.0 * u)) / (duration * duration);
    const double psi = heading + side * s / radius;
    const Eigen::Vector2d tangent(std::cos(psi), std::sin(psi));
    const Eigen::Vector2d inward = side * Eigen::Vector2d(-tangent.y(), tangent.x());
    p = centre - radius * inward;
    v = ds * tangent;
    a = dds * tangent + (ds * ds / radius) * inward;
  };
  Eigen::Vector2d p0, v0, a0, p1, v1, a1;
  state(0.0, p0, v0, a0);
  const double h = duration / pieces;
  for (int k = 1; k <= pieces; ++k) {
    state(k * h, p1, v1, a1);
    trajectory.pieces.push_back(hermite_quintic(p0, v0, a0, p1, v1, a1, h));
    p0 = p1;
    v0 = v1;
    a0 = a1;
  }
  append_hold(trajectory, trajectory.position_at(trajectory.end_time()), hold_s);
  return trajectory;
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
  const Eigen::Vector2d a0 = acceleration.allFinite() ? acceleration : Eigen::Vector2d::Zero();
  return quintic_to_rest(position, velocity, a0, end, duration, now, hold_s);
}

SafePlan choose_safe_trajectory(const PlannedTrajectory& candidate,
                                const std::optional<PlannedTrajectory>& previous,
                                const Eigen::Vector2d& position, const Eigen::Vector2d& velocity,
                                const Eigen::Vector2d& acceleration, TimeNs now,
                                const SafetyEnvironment& environment, const SafetyLimits& limits) {
  SafePlan plan;
  plan.candidate_report = check_trajectory(candidate, now, environment, limits);
  const bool usable = plan.candidate_report.violation != Violation::kNonFinite;
  Unsafety best = usable
                      ? unsafety_given(candidate, plan.candidate_report, now, environment, limits)
                      : Unsafety{kInf, kInf};
  plan.trajectory = candidate;
  plan.outcome = plan.candidate_report.ok() ? PlanOutcome::kOptimized : PlanOutcome::kLeastUnsafe;
  plan.unsafety = best;
  if (best.zero()) return plan;
  const bool has_previous = previous && !previous->pieces.empty() && previous->end_time() > now;
  if (has_previous) {
    const Unsafety kept = unsafety(*previous, now, environment, limits);
    if (kept.less_than(best)) {
      best = kept;
      plan.trajectory = *previous;
      plan.outcome = PlanOutcome::kKeptPrevious;
      plan.unsafety = best;
      if (best.zero()) return plan;
    }
  }
  // Braking, then standing for as long as the check looks ahead. The stop is measured against
  // everything, the standing against the tracked obstacles only: the other robots plan round a
  // standing robot (its trajectory tells them where it stands), an obstacle does not, and a
  // robot that brakes in the way of one that will hit it once it stands must not pass.
  PlannedTrajectory braking =
      braking_trajectory(position, velocity, acceleration, now, limits.max_acceleration,
                         limits.check_horizon_s > 0.0 ? limits.check_horizon_s : kBrakingHoldS);
  braking.robot_id = candidate.robot_id;
  braking.formation_id = candidate.formation_id;
  PlannedTrajectory stop = braking;
  stop.pieces.resize(1);
  const Unsafety stopping = unsafety(stop, now, environment, limits);
  const Unsafety standing = unsafety(braking, now, obstacles_of(environment), limits);
  const Unsafety braking_unsafety{std::max(stopping.clearance, standing.clearance),
                                  std::max(stopping.limits, standing.limits)};
  if (braking_unsafety.less_than(best) || !std::isfinite(best.clearance)) {
    plan.trajectory = std::move(braking);
    plan.outcome = PlanOutcome::kBraking;
    plan.unsafety = braking_unsafety;
  }
  return plan;
}

}  // namespace react::planning
