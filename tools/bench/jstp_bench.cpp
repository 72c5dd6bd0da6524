#include "jstp_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "react/core/statistics.hpp"
#include "react/formation/formation_error.hpp"
#include "react/formation/interlaced.hpp"
#include "react/planning/planner.hpp"

namespace react::bench {
namespace {

using nlohmann::json;
using planning::PlanOutcome;

constexpr TimeNs kCycle = 50'000'000;    // 20 Hz
constexpr TimeNs kSample = 10'000'000;   // executed-path sampling step
constexpr double kSpeed = 0.3;           // formation speed along +x [m/s]
constexpr double kObstacleRadius = 0.1;  // the obstacles: discs sampled as points [m]

double median(std::vector<double> samples) { return percentile(std::move(samples), 0.5); }

void add_disc(std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& centre) {
  points.push_back(centre);
  for (int k = 0; k < 16; ++k) {
    const double angle = 2.0 * M_PI * k / 16.0;
    points.push_back(centre + kObstacleRadius * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
  }
}

// A constant-velocity trajectory (the plans the robots are assumed to broadcast before the
// first cycle).
PlannedTrajectory straight(RobotId id, const Eigen::Vector2d& p, const Eigen::Vector2d& v,
                           TimeNs start, double duration) {
  PlannedTrajectory t;
  t.robot_id = id;
  t.start_time = start;
  t.stamp = start;
  QuinticPiece piece;
  piece.duration = duration;
  piece.coefficients.col(0) = p;
  piece.coefficients.col(1) = v;
  t.pieces = {piece};
  return t;
}

}  // namespace

int run_jstp_bench(const JstpBenchOptions& options, std::ostream& out) {
  const int n = options.robots;
  const formation::InterlacedGenerator generator{formation::InterlacedOptions{}};
  const auto layout = generator.layout(n, std::min(3, n));
  if (!layout.ok()) {
    out << "jstp bench: " << layout.error().message << "\n";
    return 1;
  }
  const Eigen::Matrix2Xd offsets = layout->offsets();
  const double front = 0.0;  // the front row starts at x = 0
  const Eigen::Vector2d centre0(front - layout->length / 2.0, 0.0);
  const auto centre = [&](TimeNs t) {
    return Eigen::Vector2d(centre0 + Eigen::Vector2d(kSpeed * to_seconds(t), 0.0));
  };

  // Column y positions (left to right), then the two obstacles of the maintenance scenario.
  std::vector<double> column_y(static_cast<std::size_t>(layout->columns), 0.0);
  for (const auto& slot : layout->slots)
    column_y[static_cast<std::size_t>(slot.column)] = slot.offset.y();
  const double between = column_y.size() >= 2 ? 0.5 * (column_y[0] + column_y[1]) : 0.3;
  const double third = column_y.size() >= 3 ? column_y[2] : column_y.back();
  std::vector<Eigen::Vector2d> points;
  add_disc(points, {front + 1.2, between});
  add_disc(points, {front + 2.4, third});

  planning::RobotPlannerOptions planner_options;
  planner_options.optimize_durations = !options.spatial;
  std::vector<planning::RobotPlanner> planners;
  planners.reserve(static_cast<std::size_t>(n));
  std::vector<PlannedTrajectory> latest;
  std::vector<Eigen::Vector2d> p(static_cast<std::size_t>(n));
  std::vector<Eigen::Vector2d> v(static_cast<std::size_t>(n), Eigen::Vector2d(kSpeed, 0.0));
  std::vector<Eigen::Vector2d> a(static_cast<std::size_t>(n), Eigen::Vector2d::Zero());
  for (int i = 0; i < n; ++i) {
    planner_options.robot_id = static_cast<RobotId>(i + 1);
    planners.emplace_back(planner_options);
    p[static_cast<std::size_t>(i)] = centre(0) + offsets.col(i);
    latest.push_back(straight(planner_options.robot_id, p[static_cast<std::size_t>(i)],
                              v[static_cast<std::size_t>(i)], 0, planner_options.horizon_s));
  }
  const double horizon = planner_options.horizon_s;
  const formation::FormationError formation_error(offsets);

  std::vector<double> solve_ms, iterations, evaluations;
  std::vector<double> t_inter, t_obs, t_dyn, t_form, t_ctrl, t_time, t_total;
  int kept = 0, braking = 0, capped = 0, solver_failures = 0, failures = 0;
  std::map<std::string, int> rejected;  // why candidates failed the safety check
  double min_robot = std::numeric_limits<double>::infinity();
  double min_obstacle = std::numeric_limits<double>::infinity();
  double fe_sum = 0.0, fe_max = 0.0;
  int fe_count = 0;
  std::vector<PlannedTrajectory> others;
  others.reserve(static_cast<std::size_t>(n));
  std::vector<const PlannedTrajectory*> by_column(static_cast<std::size_t>(n));
  std::vector<PlannedTrajectory> next(static_cast<std::size_t>(n));
  Eigen::Matrix2Xd positions(2, n);

  for (int cycle = 0; cycle < options.cycles; ++cycle) {
    const TimeNs now = cycle * kCycle;
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      others.clear();
      for (int u = 0; u < n; ++u) {
        if (u != i) others.push_back(latest[static_cast<std::size_t>(u)]);
        by_column[static_cast<std::size_t>(u)] =
            u == i ? nullptr : &latest[static_cast<std::size_t>(u)];
      }
      planning::PlannerInput input;
      input.now = now;
      input.position = p[ui];
      input.velocity = v[ui];
      input.acceleration = a[ui];
      input.goal_position = centre(now + from_seconds(horizon)) + offsets.col(i);
      input.goal_velocity = Eigen::Vector2d(kSpeed, 0.0);
      input.others = &others;
      input.static_points = &points;
      input.formation_offsets = &offsets;
      input.formation_index = i;
      input.formation_trajectories = by_column;
      const auto start = std::chrono::steady_clock::now();
      const Result<planning::PlannerOutput> result = planners[ui].plan(input);
      solve_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count());
      if (!result.ok() || result->plan.trajectory.pieces.empty()) {
        ++failures;
        out << "cycle " << cycle << " robot " << i << ": no trajectory"
            << (result.ok() ? std::string() : ": " + result.error().message) << "\n";
        next[ui] = latest[ui];
        continue;
      }
      const planning::PlannerOutput& o = *result;
      iterations.push_back(o.solver.iterations);
      evaluations.push_back(o.solver.evaluations);
      if (!o.solver_ok) ++solver_failures;
      if (o.solver.time_capped) ++capped;
      if (o.plan.outcome == PlanOutcome::kKeptPrevious) ++kept;
      if (o.plan.outcome == PlanOutcome::kBraking) ++braking;
      if (o.plan.outcome != PlanOutcome::kOptimized) {
        ++rejected[std::string(planning::to_string(o.plan.candidate_report.violation))];
      }
      t_inter.push_back(o.terms.inter);
      t_obs.push_back(o.terms.obs);
      t_dyn.push_back(o.terms.dyn);
      t_form.push_back(o.terms.form);
      t_ctrl.push_back(o.terms.ctrl);
      t_time.push_back(o.terms.time);
      t_total.push_back(o.terms.total());
      next[ui] = o.plan.trajectory;
    }
    // The robots follow their chosen trajectories exactly until the next cycle.
    for (TimeNs t = now; t <= now + kCycle; t += kSample) {
      for (int i = 0; i < n; ++i)
        positions.col(i) = next[static_cast<std::size_t>(i)].position_at(t);
      for (int i = 0; i < n; ++i) {
        for (int u = i + 1; u < n; ++u) {
          min_robot = std::min(min_robot, (positions.col(i) - positions.col(u)).norm());
        }
        for (const Eigen::Vector2d& q : points) {
          min_obstacle = std::min(min_obstacle, (positions.col(i) - q).norm());
        }
      }
    }
    const double fe = formation_error.value(positions);
    fe_sum += fe;
    fe_max = std::max(fe_max, fe);
    ++fe_count;
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      p[ui] = next[ui].position_at(now + kCycle);
      v[ui] = next[ui].velocity_at(now + kCycle);
      a[ui] = next[ui].acceleration_at(now + kCycle);
    }
    latest.swap(next);
  }

  // Medians over the robot-cycles (a few unconverged solves dominate a mean).
  const json terms = {{"inter", median(t_inter)}, {"obs", median(t_obs)},
                      {"dyn", median(t_dyn)},     {"form", median(t_form)},
                      {"ctrl", median(t_ctrl)},   {"time", median(t_time)},
                      {"total", median(t_total)}, {"total_max", percentile(t_total, 1.0)}};
  const double front_x = centre(options.cycles * kCycle).x() + layout->length / 2.0;
  if (options.json) {
    const json report = {
        {"bench", "jstp"},
        {"robots", n},
        {"cycles", options.cycles},
        {"spatial", options.spatial},
        {"columns", layout->columns},
        {"solve_ms",
         {{"median", median(solve_ms)},
          {"p99", percentile(solve_ms, 0.99)},
          {"max", percentile(solve_ms, 1.0)}}},
        {"iterations", {{"median", median(iterations)}}},
        {"evaluations", {{"median", median(evaluations)}}},
        {"final_terms", terms},
        {"safety_fallbacks", kept + braking},
        {"kept_previous", kept},
        {"braking", braking},
        {"rejected_by", rejected},
        {"time_capped", capped},
        {"solver_failures", solver_failures},
        {"failures", failures},
        {"min_robot_distance", min_robot},
        {"min_obstacle_clearance", min_obstacle},
        {"formation_error", {{"mean", fe_sum / std::max(1, fe_count)}, {"max", fe_max}}},
        {"formation_front_x_end", front_x}};
    out << report.dump(2) << "\n";
  } else {
    out << "jstp bench: " << n << " robots (" << layout->columns << " columns), " << options.cycles
        << " cycles at 20 Hz, " << (options.spatial ? "JSTP-Spatial" : "JSTP")
        << ", obstacles at x = 1.2 (y = " << between << ") and x = 2.4 (y = " << third
        << "), formation front at x = " << front_x << " at the end\n";
    out << std::fixed << std::setprecision(3);
    out << "  solve [ms]           median " << median(solve_ms) << "  p99 "
        << percentile(solve_ms, 0.99) << "  max " << percentile(solve_ms, 1.0) << "\n";
    out << "  iterations median    " << median(iterations) << "\n";
    out << "  evaluations median   " << median(evaluations) << "\n";
    out << "  time capped          " << capped << " of " << solve_ms.size() << "\n";
    out << "  safety fallbacks     " << kept + braking << " (kept previous " << kept << ", braking "
        << braking << "), solver failures " << solver_failures << "\n";
    out << "  rejected by          " << json(rejected).dump() << "\n";
    out << "  min robot distance   " << min_robot << " m\n";
    out << "  min obstacle clear.  " << min_obstacle << " m\n";
    out << "  formation error f_e  mean " << fe_sum / std::max(1, fe_count) << "  max " << fe_max
        << "\n";
    out << "  median terms at the solution: " << terms.dump() << "\n";
  }
  if (failures > 0) {
    out << failures << " robot-cycles produced no trajectory\n";
    return 1;
  }
  return 0;
}

}  // namespace react::bench
