#include "react/planning/planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace react::planning {
namespace {

ObstacleTermOptions obstacle_options(const RobotPlannerOptions& o) {
  ObstacleTermOptions out;
  out.weight = o.weights.obs;
  out.d_thr_obs = o.d_thr_obs + o.penalty_margin;
  return out;
}

InterRobotTermOptions inter_options(const RobotPlannerOptions& o) {
  InterRobotTermOptions out;
  out.weight = o.weights.inter;
  out.d_thr_wmr = o.d_thr_wmr + o.penalty_margin;
  out.inter_robot_b = o.inter_robot_b;
  return out;
}

DynamicsTermOptions dynamics_options(const RobotPlannerOptions& o) {
  DynamicsTermOptions out;
  out.weight = o.weights.dyn;
  const double scale = 1.0 - o.dynamics_margin;
  out.max_speed = scale * o.max_speed;
  out.max_acceleration = scale * o.max_acceleration;
  out.max_curvature = scale * o.max_curvature;
  out.curvature_speed_epsilon = o.curvature_speed_epsilon;
  return out;
}

JstpOptions solver_options(const RobotPlannerOptions& o) {
  JstpOptions out = o.solver;
  out.samples_per_piece = o.samples_per_piece;
  out.weight_ctrl = o.weights.ctrl;
  out.weight_time = o.weights.time;
  out.optimize_durations = o.optimize_durations;
  return out;
}

// Each of try_yield's four solves: a quarter of the time cap.
JstpOptions yield_solver_options(const RobotPlannerOptions& o) {
  JstpOptions out = solver_options(o);
  out.time_cap_s = o.solver.time_cap_s / 4.0;
  return out;
}

}  // namespace

std::vector<int> formation_neighbourhood(const Eigen::Matrix2Xd& offsets, int ego, int neighbours) {
  const auto n = static_cast<int>(offsets.cols());
  std::vector<int> columns(static_cast<std::size_t>(n));
  for (int u = 0; u < n; ++u) columns[static_cast<std::size_t>(u)] = u;
  if (neighbours <= 0 || n <= neighbours + 1) return columns;
  const auto distance_sq = [&](int u) { return (offsets.col(u) - offsets.col(ego)).squaredNorm(); };
  std::erase(columns, ego);
  std::partial_sort(columns.begin(), columns.begin() + neighbours, columns.end(),
                    [&](int u, int v) {
                      const double du = distance_sq(u), dv = distance_sq(v);
                      return du < dv || (du == dv && u < v);
                    });
  columns.resize(static_cast<std::size_t>(neighbours));
  columns.push_back(ego);
  std::sort(columns.begin(), columns.end());
  return columns;
}

bool penalty_covers_curvature_check(const RobotPlannerOptions& o) {
  const double v = o.safety.curvature_min_speed;
  const double eps = o.curvature_speed_epsilon;
  if (v <= 0.0) return eps == 0.0;
  const double ratio = v * v / (v * v + eps * eps);
  const double underestimate = ratio * std::sqrt(ratio);  // (v^2 / (v^2 + eps^2))^(3/2)
  return (1.0 - o.dynamics_margin) * o.max_curvature <= underestimate * o.safety.max_curvature;
}

namespace {

const RobotPlannerOptions& validated(const RobotPlannerOptions& o) {
  if (o.pieces < 2 || o.pieces > static_cast<int>(PlannedTrajectory::kMaxPieces)) {
    throw std::invalid_argument("RobotPlanner: pieces must be in [2, 64]");
  }
  if (!std::isfinite(o.horizon_s) || o.horizon_s <= 0.0) {
    throw std::invalid_argument("RobotPlanner: horizon_s must be finite and > 0");
  }
  if (o.samples_per_piece < 1) {
    throw std::invalid_argument("RobotPlanner: samples_per_piece must be >= 1");
  }
  if (o.formation_neighbours < 0) {
    throw std::invalid_argument("RobotPlanner: formation_neighbours must be >= 0");
  }
  if (!std::isfinite(o.guide_cell) || o.guide_cell < 0.0 || !std::isfinite(o.guide_margin) ||
      o.guide_margin < 0.0) {
    throw std::invalid_argument("RobotPlanner: guide_cell and guide_margin must be finite, >= 0");
  }
  if (!std::isfinite(o.penalty_margin) || o.penalty_margin < 0.0) {
    throw std::invalid_argument("RobotPlanner: penalty_margin must be finite and >= 0");
  }
  if (!(o.dynamics_margin >= 0.0 && o.dynamics_margin < 1.0)) {
    throw std::invalid_argument("RobotPlanner: dynamics_margin must be in [0, 1)");
  }
  if (!(std::isfinite(o.curvature_speed_epsilon) && o.curvature_speed_epsilon >= 0.0)) {
    throw std::invalid_argument("RobotPlanner: curvature_speed_epsilon must be finite and >= 0");
  }
  if (!penalty_covers_curvature_check(o)) {
    throw std::invalid_argument(
        "RobotPlanner: P_dyn's curvature penalty starts above the safety check's limit at "
        "safety.curvature_min_speed: lower curvature_speed_epsilon or raise dynamics_margin");
  }
  if (!(std::isfinite(o.continuity_tolerance) && o.continuity_tolerance >= 0.0)) {
    throw std::invalid_argument("RobotPlanner: continuity_tolerance must be finite and >= 0");
  }
  if (!(std::isfinite(o.safety.static_approach_tolerance) &&
        o.safety.static_approach_tolerance >= 0.0)) {
    throw std::invalid_argument(
        "RobotPlanner: safety.static_approach_tolerance must be finite and >= 0");
  }
  if (!(std::isfinite(o.safety.severity_time_s) && o.safety.severity_time_s > 0.0)) {
    throw std::invalid_argument("RobotPlanner: safety.severity_time_s must be finite and > 0");
  }
  if (!(std::isfinite(o.safety.obstacle_horizon_s) && o.safety.obstacle_horizon_s >= 0.0)) {
    throw std::invalid_argument("RobotPlanner: safety.obstacle_horizon_s must be finite and >= 0");
  }
  if (!(std::isfinite(o.max_slow_down) && o.max_slow_down >= 1.0)) {
    throw std::invalid_argument("RobotPlanner: max_slow_down must be finite and >= 1");
  }
  if (!(std::isfinite(o.back_out_after_s) && o.back_out_after_s >= 0.0 &&
        std::isfinite(o.back_out_distance) && o.back_out_distance > 0.0 &&
        std::isfinite(o.back_out_speed) && o.back_out_speed > 0.0)) {
    throw std::invalid_argument(
        "RobotPlanner: back_out_after_s must be finite and >= 0, back_out_distance and "
        "back_out_speed finite and > 0");
  }
  if (!(std::isfinite(o.turn_around_distance) && o.turn_around_distance >= 0.0 &&
        std::isfinite(o.turn_around_after_s) && o.turn_around_after_s > 0.0 &&
        std::isfinite(o.turn_around_speed) && o.turn_around_speed > 0.0)) {
    throw std::invalid_argument(
        "RobotPlanner: turn_around_distance must be finite and >= 0, turn_around_after_s and "
        "turn_around_speed finite and > 0");
  }
  if (!(std::isfinite(o.give_way_distance) && o.give_way_distance > 0.0 &&
        std::isfinite(o.give_way_room) && o.give_way_room >= 0.0 &&
        std::isfinite(o.give_way_after_s) && o.give_way_after_s >= 0.0)) {
    throw std::invalid_argument(
        "RobotPlanner: give_way_distance must be finite and > 0, give_way_room and "
        "give_way_after_s finite and >= 0");
  }
  const PlannerWeights& w = o.weights;
  for (const double v : {w.inter, w.obs, w.dyn, w.form, w.ctrl, w.time}) {
    if (!std::isfinite(v) || v < 0.0) {
      throw std::invalid_argument("RobotPlanner: weights must be finite and >= 0");
    }
  }
  return o;
}

// Scan points this close to a tracked obstacle's disc are taken as its returns [m] (the scan is
// up to a scan period older than the track).
constexpr double kGuideObstacleMargin = 0.2;
// A tracked obstacle's sweep in the guide search: at most this many steps along it and points
// on each ring (a 1 m/s obstacle over a 4 s horizon at 0.1 m cells takes 40; 0.6 m radius 38).
constexpr int kMaxGuideSweepSteps = 64;
constexpr int kMaxGuideRingPoints = 64;
// A refused candidate whose first piece has less than this left [s] is not continued (its
// points would start where the robot already is).
constexpr double kMinContinuedPieceS = 0.02;
// Refused candidates are continued once this many cycles in a row have refused the same one
// (kSameRefusal, kSameRefusalTimeS): a robot that the fresh starts leave standing. Continued
// after any three refusals in a row, the harness got slower (in-process Monte Carlo, 10 perturbed
// starts: obstacle_rich up to 38.8 s against 33.7 s, transition 24.6 to 28.2 s against 23.2 to
// 26.4 s, 2026-12-18); from the first refusal, convergence took 25.7 s instead of 19.3 s.
constexpr int kContinueAfterRefusals = 3;
constexpr double kSameRefusal = 1e-3;       // of the violated limit
constexpr double kSameRefusalTimeS = 0.03;  // [s], where ahead it is first violated
// A tracked obstacle slower than this [m/s] is not yielded to (it does not come at the robot).
constexpr double kMinYieldObstacleSpeed = 0.02;
// A candidate slowed down for a speed or acceleration limit is checked at most this many times,
// each slowed by what its first violation asks and this much more (the peak may lie elsewhere).
constexpr int kSlowDownAttempts = 3;
constexpr double kSlowDownSlack = 0.01;
// How long a turn round stands between braking from the reverse and driving off forward [s]:
// three of the drive's 0.1 s speed time constants, so that the robot has stopped and follows it.
constexpr double kTurnAroundSettleS = 0.3;
// A robot turning round faces its goal once its heading is within 45 degrees of it.
constexpr double kTurnedRound = std::numbers::sqrt2 / 2.0;  // cos(pi / 4)

// The duration of a rest-to-rest quintic over `length` [m] with peak speed at most `speed` and
// peak acceleration at most `acceleration`: its peaks are 1.875 L / T and 5.774 L / T^2.
double rest_to_rest_duration(double length, double speed, double acceleration) {
  return std::max(1.875 * length / speed, std::sqrt(5.774 * length / acceleration));
}

// Linear interpolation of a polyline whose vertex k is at time k * step.
Eigen::Vector2d interpolate(const std::vector<Eigen::Vector2d>& path, double step, double t) {
  if (path.size() == 1 || t <= 0.0) return path.front();
  const double s = t / step;
  const auto last = static_cast<double>(path.size() - 1);
  if (s >= last) return path.back();
  const auto k = static_cast<std::size_t>(std::floor(s));
  const double f = s - static_cast<double>(k);
  return (1.0 - f) * path[k] + f * path[k + 1];
}

// Whether scan point q lies on a tracked obstacle of `input` (within kGuideObstacleMargin of
// its disc where it is predicted now): the obstacle's own returns, not a static obstacle.
bool on_tracked_obstacle(const Eigen::Vector2d& q, const PlannerInput& input) {
  if (input.obstacles == nullptr) return false;
  const double t_obs = to_seconds(input.now) - to_seconds(input.obstacles_stamp);
  for (const TrackedObstacle& o : *input.obstacles) {
    const Eigen::Vector2d centre = o.position + o.velocity * t_obs;
    if ((q - centre).norm() <= o.radius + kGuideObstacleMargin) return true;
  }
  return false;
}

}  // namespace

std::string_view to_string(InitialGuess guess) {
  switch (guess) {
    case InitialGuess::kWarmStart:
      return "the warm start";
    case InitialGuess::kSeedPath:
      return "the seed path";
    case InitialGuess::kStraightLine:
      return "the straight line";
    case InitialGuess::kGuidePath:
      return "the guide path";
    case InitialGuess::kRefusedCandidate:
      return "the refused candidate";
  }
  return "unknown";
}

std::string describe_fallback(const PlannerOutput& output, TimeNs now) {
  const SafePlan& safe = output.plan;
  const char* used = nullptr;
  switch (safe.outcome) {
    case PlanOutcome::kOptimized:
      return "";
    case PlanOutcome::kKeptPrevious:
      used = "kept the previous plan";
      break;
    case PlanOutcome::kBraking:
      used = "braking";
      break;
    case PlanOutcome::kLeastUnsafe:
      used = "nothing safe, the least unsafe";
      break;
    case PlanOutcome::kYield:
      used = "out of a moving obstacle's way";
      break;
    case PlanOutcome::kBackOut:
      used = "backing out";
      break;
    case PlanOutcome::kSlowed:
      used = "the candidate slowed down";
      break;
    case PlanOutcome::kTurnAround:
      used = "turning round";
      break;
  }
  if (!output.solver_ok) return std::string(used) + ": failed to solve: " + output.solver_error;
  const SafetyReport& why = safe.candidate_report;
  if (why.ok() && safe.outcome == PlanOutcome::kBackOut) {
    return std::string(used) + ": on to the back-out's end (the candidate passes the check)";
  }
  if (why.ok() && safe.outcome == PlanOutcome::kTurnAround) {
    return std::string(used) + ": on with the turn (the candidate passes the check)";
  }
  if (why.ok()) {
    return std::string(used) +
           ": the candidate passes the check, but a tracked obstacle breaks its clearance within "
           "the obstacle horizon";
  }
  char numbers[96];
  std::snprintf(numbers, sizeof numbers, ": %.3f against %.3f at +%.2f s", why.value, why.limit,
                to_seconds(why.time - now));
  return std::string(used) + ": the candidate " + std::string(to_string(why.violation)) + numbers;
}

std::string_view refusal_reason(const PlannerOutput& output) {
  if (output.plan.outcome == PlanOutcome::kOptimized) return "";
  if (!output.solver_ok) return "the solver failed";
  const PlanOutcome used = output.plan.outcome;
  if (output.plan.candidate_report.ok() &&
      (used == PlanOutcome::kBackOut || used == PlanOutcome::kTurnAround)) {
    return "a manoeuvre in progress";
  }
  if (output.plan.candidate_report.ok()) return "a tracked obstacle over the obstacle horizon";
  return to_string(output.plan.candidate_report.violation);
}

Eigen::Vector2d yield_point(const Eigen::Vector2d& position, double heading,
                            const Eigen::Vector2d& centre, const Eigen::Vector2d& velocity,
                            double reach, int side, double turn_radius) {
  const Eigen::Vector2d u = velocity.normalized();
  const Eigen::Vector2d n(-u.y(), u.x());
  // Sideways to `reach` on that side of the track, never towards it.
  const double sideways = side * std::max(0.0, reach - side * (position - centre).dot(n));
  double across = std::abs(sideways);
  if (std::isfinite(heading)) {
    across *= std::abs(n.dot(Eigen::Vector2d(-std::sin(heading), std::cos(heading))));
  }
  // Two arcs of radius r turned by theta each move a car s = 2 r (1 - cos theta) across its
  // heading over 2 r sin theta = sqrt(4 r s - s^2) along it; beyond s = 2 r, 2 r.
  const double r = turn_radius;
  const double along = across < 2.0 * r ? std::sqrt(across * (4.0 * r - across)) : 2.0 * r;
  return position + sideways * n + along * u;
}

SafetyLimits default_planner_safety_limits() {
  SafetyLimits limits;  // the vehicle limits are SafetyLimits' own defaults
  limits.min_robot_distance = 0.35;
  limits.min_obstacle_clearance = 0.30;
  limits.check_horizon_s = 1.5;
  limits.obstacle_horizon_s = 4.0;
  return limits;
}

RobotPlanner::RobotPlanner(const RobotPlannerOptions& options)
    : options_(validated(options)),
      solver_(solver_options(options_)),
      yield_solver_(yield_solver_options(options_)),
      obstacle_term_(obstacle_options(options_)),
      inter_term_(inter_options(options_)),
      dynamics_term_(dynamics_options(options_)) {
  problem_.initial_points.resize(2, options_.pieces - 1);
  problem_.initial_durations.resize(options_.pieces);
  problem_.terms.reserve(4);
  if (options_.guide_cell > 0.0) {
    GuidePathOptions guide;
    guide.cell = options_.guide_cell;
    guide.margin = options_.guide_margin;
    guide.clearance = options_.d_thr_obs;
    guide_search_.emplace(guide);
  }
}

Result<bool> RobotPlanner::prepare_formation(const PlannerInput& input) {
  formation_active_ = false;
  if (input.formation_offsets == nullptr) return true;
  const Eigen::Matrix2Xd& offsets = *input.formation_offsets;
  const auto columns = static_cast<int>(offsets.cols());
  if (columns < 1 || !offsets.allFinite()) {
    return Error{"RobotPlanner: formation offsets must be non-empty and finite"};
  }
  if (input.formation_index < 0 || input.formation_index >= columns) {
    return Error{"RobotPlanner: formation_index " + std::to_string(input.formation_index) +
                 " out of range for " + std::to_string(columns) + " robots"};
  }
  if (!input.formation_trajectories.empty() &&
      input.formation_trajectories.size() != static_cast<std::size_t>(columns)) {
    return Error{"RobotPlanner: " + std::to_string(input.formation_trajectories.size()) +
                 " formation trajectories for " + std::to_string(columns) + " robots"};
  }
  if (!formation_term_ || formation_index_ != input.formation_index ||
      formation_offsets_.cols() != offsets.cols() || formation_offsets_ != offsets) {
    formation_columns_ =
        formation_neighbourhood(offsets, input.formation_index, options_.formation_neighbours);
    Eigen::Matrix2Xd desired(2, static_cast<Eigen::Index>(formation_columns_.size()));
    int ego = 0;
    for (std::size_t k = 0; k < formation_columns_.size(); ++k) {
      desired.col(static_cast<Eigen::Index>(k)) = offsets.col(formation_columns_[k]);
      if (formation_columns_[k] == input.formation_index) ego = static_cast<int>(k);
    }
    FormationTermOptions term;
    term.weight = options_.weights.form;
    term.formation = options_.formation;
    term.f_max = options_.formation_f_max;
    formation_term_.emplace(desired, ego, term);
    formation_offsets_ = offsets;
    formation_index_ = input.formation_index;
  }
  formation_term_->reset(input.now);
  if (!input.formation_trajectories.empty()) {
    for (std::size_t k = 0; k < formation_columns_.size(); ++k) {
      const int u = formation_columns_[k];
      const PlannedTrajectory* t = input.formation_trajectories[static_cast<std::size_t>(u)];
      if (u == input.formation_index || t == nullptr) continue;
      formation_term_->set_robot(static_cast<int>(k), *t);
    }
  }
  formation_active_ = formation_term_->ready();
  return true;
}

Eigen::Vector2d RobotPlanner::adjusted_goal(const PlannerInput& input) const {
  Eigen::Vector2d goal = input.goal_position;
  if (!options_.adjust_goal) return goal;
  const double r = options_.d_thr_obs + options_.penalty_margin;
  const double t_obs =
      to_seconds(input.now) - to_seconds(input.obstacles_stamp) + options_.horizon_s;
  // Sideways (left of the goal velocity) when the goal sits exactly on an obstacle.
  const Eigen::Vector2d side =
      input.goal_velocity.norm() > 1e-9
          ? Eigen::Vector2d(-input.goal_velocity.y(), input.goal_velocity.x()).normalized()
          : Eigen::Vector2d(0.0, 1.0);
  const auto push = [&](const Eigen::Vector2d& centre, double radius) {
    const Eigen::Vector2d d = goal - centre;
    const double n = d.norm();
    if (n >= radius) return false;
    goal = centre + radius * (n > 1e-9 ? Eigen::Vector2d(d / n) : side);
    return true;
  };
  for (int round = 0; round < 4; ++round) {
    bool moved = false;
    if (input.static_points != nullptr) {
      for (const Eigen::Vector2d& q : *input.static_points) {
        if (q.allFinite()) moved = push(q, r) || moved;
      }
    }
    if (input.obstacles != nullptr) {
      for (const TrackedObstacle& o : *input.obstacles) {
        const Eigen::Vector2d centre = o.position + o.velocity * t_obs;
        if (centre.allFinite() && std::isfinite(o.radius) && o.radius >= 0.0) {
          moved = push(centre, r + o.radius) || moved;
        }
      }
    }
    // A robot given room: the goal out of it too, or the plan would come back to the slot
    // beside it at the end of every horizon.
    for (std::size_t l = 0; l < input.others_room.size(); ++l) {
      const PlannedTrajectory& other = (*input.others)[l];
      if (input.others_room[l] > 0.0 && !other.pieces.empty()) {
        const Eigen::Vector2d centre = other.position_at(input.now);
        if (centre.allFinite()) {
          moved =
              push(centre, options_.d_thr_wmr + options_.penalty_margin + input.others_room[l]) ||
              moved;
        }
      }
    }
    if (!moved) break;
  }
  return goal;
}

void RobotPlanner::guess_along_path(double step, double duration) {
  // guess_path_ (vertex k at k * step), then straight on to the goal at `duration`.
  const int m = options_.pieces;
  const double dt = duration / m;
  const double seed_end = static_cast<double>(guess_path_.size() - 1) * step;
  for (int k = 1; k < m; ++k) {
    const double t = k * dt;
    if (t <= seed_end) {
      problem_.initial_points.col(k - 1) = interpolate(guess_path_, step, t);
    } else {
      const double f = (t - seed_end) / (duration - seed_end);
      problem_.initial_points.col(k - 1) =
          (1.0 - f) * guess_path_.back() + f * problem_.tail.col(0);
    }
  }
}

double RobotPlanner::guess_cost() const {
  const JstpObjective objective(problem_, solver_options(options_));
  const Eigen::VectorXd x = objective.initial_parameters();
  double cost = 0.0;
  return objective.evaluate(x.data(), &cost, nullptr) && std::isfinite(cost)
             ? cost
             : std::numeric_limits<double>::infinity();
}

void RobotPlanner::initial_guess(const PlannerInput& input, PlannerOutput& output) {
  const int m = options_.pieces;
  // The horizon, or longer for a goal farther than the guess speed covers in it: a guess that
  // has to drive faster than max_speed starts the solve far beyond P_dyn's threshold, and 20
  // iterations left robots 5 m behind their slots with candidates at 1.05-1.06 m/s, refused
  // for the speed limit cycle after cycle (obstacle_rich from a perturbed start, 2026-12-22).
  const double guess_speed = (1.0 - options_.dynamics_margin) * options_.max_speed;
  const double duration =
      std::max(options_.horizon_s, (problem_.tail.col(0) - input.position).norm() / guess_speed);
  const double dt = duration / m;
  problem_.initial_durations.setConstant(dt);
  if (input.seed_path == nullptr && previous_covers(input.now)) {
    // Warm start: the previous trajectory shifted to now (its last point held beyond its end).
    for (int k = 1; k < m; ++k) {
      problem_.initial_points.col(k - 1) = previous_->position_at(input.now + from_seconds(k * dt));
    }
    output.initial_guess = InitialGuess::kWarmStart;
    // A previous trajectory that was a braking one, or one that ends early, holds its last
    // point and makes a stop-and-go guess far worse than a straight line: keep the cheaper.
    const double warm_cost = guess_cost();
    warm_points_ = problem_.initial_points;
    guess_path_.assign(1, input.position);
    guess_along_path(duration, duration);
    double best_cost = guess_cost();
    if (best_cost < warm_cost) {
      output.initial_guess = InitialGuess::kStraightLine;
    } else {
      problem_.initial_points = warm_points_;
      best_cost = warm_cost;
    }
    try_guide_path(input, output, best_cost);
    try_refused_candidate(input, output);
    return;
  }
  // The seed (or just the current position), then straight on to the goal at the guess's end.
  guess_path_.clear();
  double step = duration;
  if (input.seed_path != nullptr && !input.seed_path->empty() && input.seed_step_s > 0.0 &&
      std::isfinite(input.seed_step_s)) {
    step = input.seed_step_s;
    for (const Eigen::Vector2d& p : *input.seed_path) {
      if (static_cast<double>(guess_path_.size()) * step >= duration) break;
      if (p.allFinite()) guess_path_.push_back(p);
    }
    output.initial_guess = InitialGuess::kSeedPath;
  }
  if (guess_path_.empty()) {
    guess_path_.push_back(input.position);
    step = duration;
    output.initial_guess = InitialGuess::kStraightLine;
  }
  guess_along_path(step, duration);
  if (output.initial_guess == InitialGuess::kStraightLine) {
    try_guide_path(input, output, guess_cost());
  }
  try_refused_candidate(input, output);
}

void RobotPlanner::try_refused_candidate(const PlannerInput& input, PlannerOutput& output) {
  const int m = options_.pieces;
  if (refusals_in_a_row_ < kContinueAfterRefusals || !refused_ ||
      static_cast<int>(refused_->pieces.size()) != m || refused_->start_time > input.now) {
    return;
  }
  // Its own points and durations, the first piece shortened by the time since it started, so
  // that MINCO from the robot's state through them gives back nearly the same trajectory (the
  // refused candidate resampled evenly in time is a different, far costlier one).
  const double elapsed = to_seconds(input.now - refused_->start_time);
  const double first = refused_->pieces.front().duration - elapsed;
  if (!(first >= kMinContinuedPieceS)) return;
  const double best_cost = guess_cost();
  best_points_ = problem_.initial_points;
  best_durations_ = problem_.initial_durations;
  double t = 0.0;
  for (int k = 0; k < m; ++k) {
    const QuinticPiece& piece = refused_->pieces[static_cast<std::size_t>(k)];
    problem_.initial_durations(k) = k == 0 ? first : piece.duration;
    t += piece.duration;
    if (k + 1 < m) {
      problem_.initial_points.col(k) =
          refused_->position_at(refused_->start_time + from_seconds(t));
    }
  }
  if (guess_cost() < best_cost) {
    output.initial_guess = InitialGuess::kRefusedCandidate;
  } else {
    problem_.initial_points = best_points_;
    problem_.initial_durations = best_durations_;
  }
}

void RobotPlanner::try_guide_path(const PlannerInput& input, PlannerOutput& output,
                                  double best_cost) {
  if (!guide_search_ || (input.static_points == nullptr && input.obstacles == nullptr)) return;
  // The guide goes round the static structure and round the whole stretch each tracked
  // obstacle sweeps over the horizon: a path round where it is now would lead into where it is
  // going, and a robot right behind an obstacle driving its way has a straight-line guess (and
  // a warm start) through it, whose P_obs gradient has no side to push the robot to. Scan
  // points on a tracked obstacle are left out (its sweep stands for them).
  guide_points_.clear();
  const double t_obs = to_seconds(input.now) - to_seconds(input.obstacles_stamp);
  if (input.static_points != nullptr) {
    for (const Eigen::Vector2d& q : *input.static_points) {
      if (!on_tracked_obstacle(q, input)) guide_points_.push_back(q);
    }
  }
  if (input.obstacles != nullptr) {
    for (const TrackedObstacle& o : *input.obstacles) add_swept_disc(o, t_obs);
  }
  if (!guide_search_->search(input.position, problem_.tail.col(0), guide_points_, guide_path_)) {
    return;
  }
  best_points_ = problem_.initial_points;
  resample_polyline(guide_path_, problem_.initial_points);
  if (guess_cost() < best_cost) {
    output.initial_guess = InitialGuess::kGuidePath;
  } else {
    problem_.initial_points = best_points_;
  }
}

PlannerTermValues RobotPlanner::term_values(const JstpResult& result) {
  PlannerTermValues values;
  if (!minco_.reset(problem_.head, problem_.tail, static_cast<int>(result.durations.size())).ok() ||
      !minco_.generate(result.points, result.durations).ok()) {
    return values;
  }
  const int k_samples = options_.samples_per_piece;
  const SampledTerm* terms[4] = {&inter_term_, &obstacle_term_, &dynamics_term_,
                                 formation_active_ ? &*formation_term_ : nullptr};
  double* out[4] = {&values.inter, &values.obs, &values.dyn, &values.form};
  const bool used[4] = {
      inter_term_.num_robots() > 0,
      obstacle_term_.num_static_points() + obstacle_term_.num_dynamic_obstacles() > 0, true,
      formation_active_};
  double start = 0.0;
  for (int i = 0; i < minco_.pieces(); ++i) {
    const double duration = result.durations(i);
    for (int j = 0; j <= k_samples; ++j) {
      const double omega = (j == 0 || j == k_samples) ? 0.5 : 1.0;
      const double t = duration * j / k_samples;
      SampleState state;
      state.p = minco_.evaluate_piece(i, t, 0);
      state.v = minco_.evaluate_piece(i, t, 1);
      state.a = minco_.evaluate_piece(i, t, 2);
      state.j = minco_.evaluate_piece(i, t, 3);
      state.tau = start + t;
      state.piece = i;
      state.index = j;
      const double w = omega * duration / k_samples;
      for (int n = 0; n < 4; ++n) {
        if (!used[n]) continue;
        SampleGradient gradient;
        *out[n] += w * terms[n]->evaluate(state, gradient);
      }
    }
    start += duration;
  }
  values.ctrl = options_.weights.ctrl * minco_.energy();
  values.time = options_.weights.time * result.durations.sum();
  return values;
}

Result<PlannedTrajectory> RobotPlanner::stop(const Eigen::Vector2d& position,
                                             const Eigen::Vector2d& velocity,
                                             const Eigen::Vector2d& acceleration, TimeNs at,
                                             TimeNs now, double deceleration) {
  if (!position.allFinite() || !velocity.allFinite() || !acceleration.allFinite()) {
    return Error{"RobotPlanner::stop: the state is not finite"};
  }
  if (at > now) return Error{"RobotPlanner::stop: the state's time is after now"};
  if (!std::isfinite(deceleration) || deceleration <= 0.0) {
    return Error{"RobotPlanner::stop: the deceleration must be finite and > 0"};
  }
  const double hold_s = options_.safety.check_horizon_s + to_seconds(now - at);
  PlannedTrajectory stop = braking_trajectory(
      position, velocity, feasible_start_acceleration(acceleration), at, deceleration, hold_s);
  stop.robot_id = options_.robot_id;
  stop.formation_id = options_.formation_id;
  stop.seq = ++seq_;
  stop.stamp = now;
  previous_ = stop;
  refused_.reset();
  refusals_in_a_row_ = 0;
  held_since_.reset();
  reversing_since_.reset();
  manoeuvre_end_.reset();
  return stop;
}

Eigen::Vector2d RobotPlanner::feasible_start_acceleration(const Eigen::Vector2d& a) const {
  const double norm = a.norm();
  return norm > options_.max_acceleration ? Eigen::Vector2d(a * (options_.max_acceleration / norm))
                                          : a;
}

void RobotPlanner::add_swept_disc(const TrackedObstacle& obstacle, double t_obs) {
  // Its centre every guide cell along the constant-velocity prediction from now to the horizon,
  // and a ring of its radius round each (the search grows every point by d_thr_obs: the ring's
  // points, a cell apart, cover the disc grown by it up to a few millimetres).
  const double cell = guide_search_->options().cell;
  if (!obstacle.position.allFinite() || !obstacle.velocity.allFinite() ||
      !std::isfinite(obstacle.radius) || obstacle.radius < 0.0 || !std::isfinite(t_obs)) {
    return;
  }
  const Eigen::Vector2d from = obstacle.position + obstacle.velocity * t_obs;
  const Eigen::Vector2d sweep = obstacle.velocity * options_.horizon_s;
  const int steps = std::min(kMaxGuideSweepSteps, static_cast<int>(std::ceil(sweep.norm() / cell)));
  const int ring =
      obstacle.radius > 0.0
          ? std::min(kMaxGuideRingPoints,
                     static_cast<int>(std::ceil(2.0 * std::numbers::pi * obstacle.radius / cell)))
          : 0;
  for (int k = 0; k <= steps; ++k) {
    const Eigen::Vector2d c = steps == 0 ? from : Eigen::Vector2d(from + sweep * k / steps);
    guide_points_.push_back(c);
    for (int j = 0; j < ring; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / ring;
      guide_points_.push_back(c + obstacle.radius * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
    }
  }
}

const TrackedObstacle* RobotPlanner::obstacle_coming_at(const PlannerInput& input) const {
  if (input.obstacles == nullptr) return nullptr;
  const double horizon =
      std::max(options_.safety.obstacle_horizon_s, options_.safety.check_horizon_s);
  const double t_obs = to_seconds(input.now) - to_seconds(input.obstacles_stamp);
  const TrackedObstacle* soonest = nullptr;
  double soonest_t = std::numeric_limits<double>::infinity();
  for (const TrackedObstacle& o : *input.obstacles) {
    if (!o.position.allFinite() || !o.velocity.allFinite() || !std::isfinite(o.radius)) continue;
    // |r0 + w t| = R, the first t >= 0 at which the obstacle comes within the clearance of the
    // robot standing at p, where it is approaching (r0 . w < 0).
    const Eigen::Vector2d r0 = o.position + o.velocity * t_obs - input.position;
    const Eigen::Vector2d& w = o.velocity;
    const double R = o.radius + options_.safety.min_obstacle_clearance;
    const double a = w.squaredNorm();
    const double b = r0.dot(w);
    const double c = r0.squaredNorm() - R * R;
    if (a < kMinYieldObstacleSpeed * kMinYieldObstacleSpeed || b >= 0.0) continue;
    const double disc = b * b - a * c;
    if (c > 0.0 && disc < 0.0) continue;
    const double t = c <= 0.0 ? 0.0 : (-b - std::sqrt(disc)) / a;
    if (t <= horizon && t < soonest_t) {
      soonest = &o;
      soonest_t = t;
    }
  }
  return soonest;
}

void RobotPlanner::try_yield(const PlannerInput& input, const TrackedObstacle& obstacle,
                             const SafetyEnvironment& environment, PlannerOutput& output) {
  const double t_obs = to_seconds(input.now) - to_seconds(input.obstacles_stamp);
  const Eigen::Vector2d centre = obstacle.position + obstacle.velocity * t_obs;
  const Eigen::Vector2d u = obstacle.velocity.normalized();
  const Eigen::Vector2d n(-u.y(), u.x());
  const double reach = obstacle.radius + options_.d_thr_obs + options_.penalty_margin;
  const double turn_radius = 1.0 / ((1.0 - options_.dynamics_margin) * options_.max_curvature);
  double heading = input.heading;
  if (!std::isfinite(heading) && input.velocity.norm() >= options_.safety.curvature_min_speed) {
    heading = std::atan2(input.velocity.y(), input.velocity.x());
  }
  const int m = options_.pieces;
  // Solves from the robot's state to rest or on at (p, v), the initial guess through `via` at
  // half the horizon, and takes the result where it is less unsafe than the plan so far.
  const auto solve_to = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& v,
                            const Eigen::Vector2d& via) {
    problem_.tail.col(0) = p;
    problem_.tail.col(1) = v;
    problem_.tail.col(2).setZero();
    problem_.initial_durations.setConstant(options_.horizon_s / m);
    guess_path_.assign({input.position, via});
    guess_along_path(options_.horizon_s / 2.0, options_.horizon_s);
    Result<JstpResult> solved = yield_solver_.solve(problem_);
    if (!solved.ok() || !minco_.reset(problem_.head, problem_.tail, m).ok() ||
        !minco_.generate(solved->points, solved->durations).ok()) {
      return;
    }
    PlannedTrajectory yield = output.candidate;  // its ids, number and times
    minco_.to_pieces(yield.pieces);
    const Unsafety unsafe = unsafety(yield, input.now, environment, options_.safety);
    if (unsafe.less_than(output.plan.unsafety)) {
      output.plan.trajectory = std::move(yield);
      output.plan.outcome = PlanOutcome::kYield;
      output.plan.unsafety = unsafe;
    }
  };
  for (const int side : {1, -1}) {
    const Eigen::Vector2d aside =
        yield_point(input.position, heading, centre, obstacle.velocity, reach, side, turn_radius);
    // Not into a wall (beyond the check horizon the static points are not checked); the scan's
    // returns on the obstacle itself are not one.
    if (input.static_points != nullptr &&
        std::any_of(input.static_points->begin(), input.static_points->end(),
                    [&](const Eigen::Vector2d& q) {
                      return (q - aside).norm() < options_.d_thr_obs &&
                             !on_tracked_obstacle(q, input);
                    })) {
      continue;
    }
    // On to the goal past the obstacle on this side (the guess beside where the obstacle will be
    // at half the horizon), the goal moved out of its track where it lies on the track ahead of
    // it; then to rest beside the track, to let it pass.
    Eigen::Vector2d goal = output.goal;
    const double lateral = (goal - centre).dot(n);
    if ((goal - centre).dot(u) > -reach && side * lateral < reach) {
      goal += (side * reach - lateral) * n;
    }
    const Eigen::Vector2d abreast =
        centre + obstacle.velocity * (options_.horizon_s / 2.0) + side * reach * n;
    solve_to(goal, input.goal_velocity, abreast);
    solve_to(aside, Eigen::Vector2d::Zero(), aside);
  }
}

namespace {

// `trajectory` slowed down in time by `factor` (> 0): q(t) = p(t / factor), each piece's duration
// times factor and its coefficient c_k divided by factor^k. The same path, its speeds divided by
// factor and its accelerations by factor^2; a start at rest stays at rest.
PlannedTrajectory time_scaled(const PlannedTrajectory& trajectory, double factor) {
  PlannedTrajectory scaled = trajectory;
  for (QuinticPiece& piece : scaled.pieces) {
    piece.duration *= factor;
    double power = 1.0;
    for (int k = 0; k < 6; ++k) {
      piece.coefficients.col(k) /= power;
      power *= factor;
    }
  }
  return scaled;
}

bool dynamics_violation(Violation violation) {
  return violation == Violation::kSpeed || violation == Violation::kAcceleration;
}

// How much slower a trajectory over `report`'s speed or acceleration limit has to be for it.
double slow_down_for(const SafetyReport& report) {
  const double excess = report.value / report.limit;
  return report.violation == Violation::kSpeed ? excess : std::sqrt(excess);
}

}  // namespace

void RobotPlanner::try_slowed_candidate(const PlannerInput& input,
                                        const Eigen::Vector2d& start_velocity,
                                        const SafetyEnvironment& environment,
                                        PlannerOutput& output) {
  const SafetyReport& why = output.plan.candidate_report;
  if (options_.max_slow_down <= 1.0 || !output.solver_ok || output.candidate.pieces.empty() ||
      !dynamics_violation(why.violation) ||
      start_velocity.norm() >= options_.safety.curvature_min_speed) {
    return;
  }
  double factor = 1.0;
  SafetyReport report = why;
  for (int attempt = 0; attempt < kSlowDownAttempts && dynamics_violation(report.violation);
       ++attempt) {
    factor *= slow_down_for(report) * (1.0 + kSlowDownSlack);
    if (factor > options_.max_slow_down) return;
    PlannedTrajectory slowed = time_scaled(output.candidate, factor);
    report = check_trajectory(slowed, input.now, environment, options_.safety);
    if (!report.ok()) continue;  // slowed more where it still breaks a speed or acceleration
    const Unsafety unsafe = unsafety(slowed, input.now, environment, options_.safety);
    if (unsafe.zero()) {  // no tracked obstacle breaks its clearance beyond the check horizon
      output.plan.trajectory = std::move(slowed);
      output.plan.outcome = PlanOutcome::kSlowed;
      output.plan.unsafety = unsafe;
    }
    return;
  }
}

bool RobotPlanner::go_on_with_manoeuvre(const PlannerInput& input,
                                        const SafetyEnvironment& environment,
                                        PlannerOutput& output) {
  // A turn round ends early once the robot faces its goal and the candidate passes: the arc's
  // last part only slows it down.
  const Eigen::Vector2d facing(std::cos(input.heading), std::sin(input.heading));
  const Eigen::Vector2d to_goal = output.goal - input.position;
  const bool turned = manoeuvre_ == PlanOutcome::kTurnAround &&
                      output.plan.outcome == PlanOutcome::kOptimized &&
                      facing.dot(to_goal) >= kTurnedRound * to_goal.norm();
  if (manoeuvre_end_ && input.now < *manoeuvre_end_ && output.continued_previous && previous_ &&
      !turned) {
    const Unsafety unsafe = unsafety(*previous_, input.now, environment, options_.safety);
    if (unsafe.zero()) {
      output.plan.trajectory = *previous_;
      output.plan.outcome = manoeuvre_;
      output.plan.unsafety = unsafe;
      return true;
    }
  }
  manoeuvre_end_.reset();
  return false;
}

void RobotPlanner::try_back_out(const PlannerInput& input, const SafetyEnvironment& environment,
                                PlannerOutput& output) {
  const bool at_rest = input.velocity.norm() < options_.safety.curvature_min_speed;
  if (output.plan.outcome == PlanOutcome::kOptimized || !at_rest) {
    held_since_.reset();
    return;
  }
  if (!held_since_) held_since_ = input.now;
  const Violation why = output.plan.candidate_report.violation;
  if (options_.back_out_after_s <= 0.0 || !std::isfinite(input.heading) ||
      input.now - *held_since_ < from_seconds(options_.back_out_after_s) ||
      why != Violation::kObstacleClearance) {
    return;
  }
  const double d = options_.back_out_distance;
  const double a = (1.0 - options_.dynamics_margin) * options_.max_acceleration;
  const double duration = rest_to_rest_duration(d, options_.back_out_speed, a);
  const Eigen::Vector2d back(-std::cos(input.heading), -std::sin(input.heading));
  PlannedTrajectory back_out =
      rest_to_rest_trajectory(input.position, input.position + d * back, duration, input.now,
                              options_.safety.check_horizon_s);
  const Unsafety unsafe = unsafety(back_out, input.now, environment, options_.safety);
  if (!unsafe.zero()) return;
  back_out.robot_id = options_.robot_id;
  back_out.formation_id = options_.formation_id;
  back_out.seq = output.candidate.seq;
  output.plan.trajectory = std::move(back_out);
  output.plan.outcome = PlanOutcome::kBackOut;
  output.plan.unsafety = unsafe;
  manoeuvre_ = PlanOutcome::kBackOut;
  manoeuvre_end_ = input.now + from_seconds(duration);
  held_since_.reset();
}

bool RobotPlanner::try_turn_around(const PlannerInput& input, const SafetyEnvironment& environment,
                                   PlannerOutput& output) {
  const Eigen::Vector2d facing(std::cos(input.heading), std::sin(input.heading));
  const Eigen::Vector2d to_goal = output.goal - input.position;
  const bool reversing = input.velocity.dot(facing) <= -options_.safety.curvature_min_speed;
  // The goal far behind the robot and moving away from it: reversing, the robot falls behind.
  const bool falling_behind = to_goal.dot(facing) < 0.0 &&
                              to_goal.norm() > options_.turn_around_distance &&
                              input.goal_velocity.dot(to_goal) > 0.0;
  if (options_.turn_around_distance <= 0.0 || !std::isfinite(input.heading) || !reversing ||
      !falling_behind) {
    reversing_since_.reset();
    return false;
  }
  if (!reversing_since_) reversing_since_ = input.now;
  if (input.now - *reversing_since_ < from_seconds(options_.turn_around_after_s)) return false;
  reversing_since_ = input.now;  // taken or not, the next try after turn_around_after_s more

  // Braking to rest along the reverse, standing while the drive settles, then the arc, at a peak
  // speed whose centripetal acceleration on the arc stays within the limit too.
  const double a = (1.0 - options_.dynamics_margin) * options_.max_acceleration;
  const double kappa = (1.0 - options_.dynamics_margin) * options_.max_curvature;
  const double radius = 1.0 / kappa;
  const double speed = std::min({options_.turn_around_speed, std::sqrt(0.5 * a / kappa),
                                 (1.0 - options_.dynamics_margin) * options_.max_speed});
  PlannedTrajectory turn = braking_trajectory(
      input.position, input.velocity, Eigen::Vector2d::Zero(), input.now, a, kTurnAroundSettleS);
  const Eigen::Vector2d stop = turn.position_at(turn.end_time());
  const Eigen::Vector2d to_goal_after = output.goal - stop;
  const double goal_side = facing.x() * to_goal_after.y() - facing.y() * to_goal_after.x();
  const double angle = std::atan2(std::abs(goal_side), facing.dot(to_goal_after));  // [0, pi]
  const std::size_t braking_pieces = turn.pieces.size();
  // The whole turn is checked at its start, not only the check horizon: one that runs into a
  // wall it can see would leave the robot across the road.
  SafetyLimits whole_turn = options_.safety;
  whole_turn.check_horizon_s = 0.0;
  for (const double sign : {goal_side >= 0.0 ? 1.0 : -1.0, goal_side >= 0.0 ? -1.0 : 1.0}) {
    const double sweep = sign * (sign * goal_side >= 0.0 ? angle : 2.0 * std::numbers::pi - angle);
    const double length = std::abs(sweep) * radius;
    if (!(length > 0.0)) continue;
    const double duration = rest_to_rest_duration(length, speed, a);
    const TimeNs arc_start = turn.end_time();
    const PlannedTrajectory arc =
        arc_trajectory(stop, input.heading, radius, sweep, duration, arc_start,
                       std::max(options_.safety.check_horizon_s, kTurnAroundSettleS));
    turn.pieces.resize(braking_pieces);
    turn.pieces.insert(turn.pieces.end(), arc.pieces.begin(), arc.pieces.end());
    const Unsafety unsafe = unsafety(turn, input.now, environment, whole_turn);
    if (!unsafe.zero()) continue;
    turn.robot_id = options_.robot_id;
    turn.formation_id = options_.formation_id;
    turn.seq = output.candidate.seq;
    manoeuvre_ = PlanOutcome::kTurnAround;
    manoeuvre_end_ = arc_start + from_seconds(duration);
    output.plan.trajectory = std::move(turn);
    output.plan.outcome = PlanOutcome::kTurnAround;
    output.plan.unsafety = unsafe;
    reversing_since_.reset();
    held_since_.reset();
    return true;
  }
  return false;
}

Result<PlannerOutput> RobotPlanner::plan(const PlannerInput& input) {
  if (!input.position.allFinite() || !input.velocity.allFinite() ||
      !input.acceleration.allFinite()) {
    return Error{"RobotPlanner: non-finite robot state"};
  }
  if (!input.goal_position.allFinite() || !input.goal_velocity.allFinite()) {
    return Error{"RobotPlanner: non-finite goal"};
  }
  const std::size_t others = input.others != nullptr ? input.others->size() : 0;
  if (!input.others_room.empty() && input.others_room.size() != others) {
    return Error{"RobotPlanner: " + std::to_string(input.others_room.size()) + " rooms for " +
                 std::to_string(others) + " other robots"};
  }
  for (double room : input.others_room) {
    if (!(std::isfinite(room) && room >= 0.0)) {
      return Error{"RobotPlanner: a robot's room must be finite and >= 0"};
    }
  }
  if (Result<bool> formation = prepare_formation(input); !formation.ok()) {
    return formation.error();
  }

  PlannerOutput output;
  // The start state: the measured position, and the velocity and acceleration the previous
  // trajectory has now while the robot follows it (RobotPlannerOptions::continuity_tolerance).
  Eigen::Vector2d start_velocity = input.velocity;
  Eigen::Vector2d start_acceleration = input.acceleration;
  if (options_.continuity_tolerance > 0.0 && previous_covers(input.now)) {
    const Eigen::Vector2d v = previous_->velocity_at(input.now);
    const Eigen::Vector2d a = previous_->acceleration_at(input.now);
    // A robot driving against its plan's direction (the tracking controller reversing to line up
    // with it) does not follow it, however slowly both go.
    const double slow = options_.safety.curvature_min_speed;
    const bool against =
        v.dot(input.velocity) < 0.0 && v.norm() >= slow && input.velocity.norm() >= slow;
    if (v.allFinite() && a.allFinite() && !against &&
        (v - input.velocity).norm() <= options_.continuity_tolerance) {
      start_velocity = v;
      start_acceleration = a;
      output.continued_previous = true;
    }
  }
  start_acceleration = feasible_start_acceleration(start_acceleration);
  problem_.head.col(0) = input.position;
  problem_.head.col(1) = start_velocity;
  problem_.head.col(2) = start_acceleration;
  output.goal = adjusted_goal(input);
  output.goal_adjusted = output.goal != input.goal_position;
  problem_.tail.col(0) = output.goal;
  problem_.tail.col(1) = input.goal_velocity;
  problem_.tail.col(2).setZero();

  // The terms, with the penalty thresholds d_thr + margin (the safety check keeps d_thr).
  if (input.static_points != nullptr) {
    obstacle_term_.set_static_points(*input.static_points);
  } else {
    obstacle_term_.set_static_points({});
  }
  if (input.obstacles != nullptr) {
    obstacle_term_.set_dynamic_obstacles(*input.obstacles,
                                         to_seconds(input.now) - to_seconds(input.obstacles_stamp));
  } else {
    obstacle_term_.set_dynamic_obstacles(std::span<const TrackedObstacle>{}, 0.0);
  }
  inter_term_.reset(input.now);
  for (std::size_t l = 0; l < others; ++l) {
    inter_term_.add_robot((*input.others)[l],
                          input.others_room.empty() ? 0.0 : input.others_room[l]);
  }
  problem_.terms.clear();
  if (inter_term_.num_robots() > 0) problem_.terms.push_back(&inter_term_);
  if (obstacle_term_.num_static_points() + obstacle_term_.num_dynamic_obstacles() > 0) {
    problem_.terms.push_back(&obstacle_term_);
  }
  problem_.terms.push_back(&dynamics_term_);
  if (formation_active_) problem_.terms.push_back(&*formation_term_);
  initial_guess(input, output);  // after the terms: it compares guesses by their cost

  Result<JstpResult> solved = solver_.solve(problem_);
  output.candidate.robot_id = options_.robot_id;
  output.candidate.formation_id = options_.formation_id;
  output.candidate.seq = ++seq_;
  output.candidate.stamp = input.now;
  output.candidate.start_time = input.now;
  if (solved.ok()) {
    output.solver_ok = true;
    output.solver = std::move(solved).value();
    output.terms = term_values(output.solver);
    if (minco_.has_trajectory()) minco_.to_pieces(output.candidate.pieces);
  } else {
    output.solver_error = solved.error().message;
  }

  SafetyEnvironment environment;
  environment.others = input.others;
  environment.static_points = input.static_points;
  environment.obstacles = input.obstacles;
  environment.obstacles_stamp = input.obstacles_stamp;
  // The previous trajectory may be kept only while the robot follows it (continued_previous):
  // one it does not follow (stopped by its AEB, held by a drive) would be ranked by where it
  // says the robot goes, not where the robot is (planner_test.cpp:
  // RobotPlanner.APlanTheRobotDoesNotFollowIsNotKept).
  static const std::optional<PlannedTrajectory> kNotFollowed;
  const std::optional<PlannedTrajectory>& followed =
      output.continued_previous ? previous_ : kNotFollowed;
  output.plan = choose_safe_trajectory(output.candidate, followed, input.position, start_velocity,
                                       start_acceleration, input.now, environment, options_.safety);
  if (output.plan.outcome == PlanOutcome::kBraking) {
    output.plan.trajectory.seq = output.candidate.seq;
    output.plan.trajectory.stamp = input.now;
  }
  if (output.plan.outcome != PlanOutcome::kOptimized) {
    try_slowed_candidate(input, start_velocity, environment, output);
  }
  if (options_.yield_to_obstacles && output.plan.outcome != PlanOutcome::kOptimized &&
      output.plan.outcome != PlanOutcome::kSlowed) {
    if (const TrackedObstacle* obstacle = obstacle_coming_at(input)) {
      try_yield(input, *obstacle, environment, output);
    }
  }
  if (!go_on_with_manoeuvre(input, environment, output) &&
      !try_turn_around(input, environment, output)) {
    try_back_out(input, environment, output);
  }
  previous_ = output.plan.trajectory;
  // A refusal is counted while it repeats: the same violation, its value and time ahead within
  // kSameRefusal of the last cycle's. That is a robot standing on its kept plan with nothing
  // changing round it (the solver returns the same candidate); a refusal that changes from
  // cycle to cycle is left to the fresh starts, which cure it as the robot and the others move.
  const SafetyReport& why = output.plan.candidate_report;
  const bool refused = output.solver_ok && output.plan.outcome != PlanOutcome::kOptimized &&
                       !output.candidate.pieces.empty() && why.violation != Violation::kNonFinite;
  const bool same =
      refused && refused_ && why.violation == last_refusal_.violation &&
      std::abs(why.value - last_refusal_.value) <= kSameRefusal * why.limit &&
      std::abs(to_seconds((why.time - input.now) - (last_refusal_.time - refused_->start_time))) <=
          kSameRefusalTimeS;
  // Once continuing, a refusal keeps the chain going: the candidate changes as the solve goes on.
  const bool continuing = output.initial_guess == InitialGuess::kRefusedCandidate;
  refusals_in_a_row_ = refused ? (same || continuing ? refusals_in_a_row_ + 1 : 1) : 0;
  if (refused) {
    refused_ = output.candidate;
    last_refusal_ = why;
  } else {
    refused_.reset();
  }
  return output;
}

}  // namespace react::planning
