#include "react/sim/run_summary.hpp"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

namespace react::sim {

CollisionReport report(const CollisionEvent& event, TimeNs run_start) {
  return {to_seconds(event.stamp - run_start), describe(event), event.position.x(),
          event.position.y()};
}

void take_ground_truth(const MetricsSummary& metrics, TimeNs run_start, RunSummary& summary) {
  summary.max_formation_error = metrics.max_formation_error;
  summary.mean_formation_error = metrics.mean_formation_error;
  summary.min_robot_distance = metrics.min_robot_distance;
  summary.min_obstacle_clearance = metrics.min_obstacle_clearance;
  summary.collisions = metrics.collisions;
  summary.collision_events.clear();
  for (const CollisionEvent& event : metrics.collision_events)
    summary.collision_events.push_back(report(event, run_start));
}

std::vector<RobotOffSlot> robots_off_slot(const formation::MovingFormation& formation, TimeNs t,
                                          std::span<const RobotState> robots, double tolerance) {
  std::vector<RobotOffSlot> off;
  for (const RobotState& state : robots) {
    const auto slot = formation.slot_index(state.robot_id);
    if (!slot) continue;
    RobotOffSlot r{state.robot_id, state.pose.position, formation.slot_position(*slot, t), 0.0};
    r.distance = (r.position - r.slot).norm();
    if (r.distance > tolerance) off.push_back(r);
  }
  return off;
}

std::string to_json(const RunSummary& r) {
  const auto finite_or_null = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  nlohmann::json events = nlohmann::json::array();
  for (const CollisionReport& c : r.collision_events)
    events.push_back({{"t_s", c.t_s}, {"what", c.what}, {"position", {c.x, c.y}}});
  nlohmann::json off = nlohmann::json::array();
  for (const RobotOffSlot& o : r.robots_off_slot) {
    off.push_back({{"robot", o.robot},
                   {"position", {o.position.x(), o.position.y()}},
                   {"slot", {o.slot.x(), o.slot.y()}},
                   {"distance", o.distance}});
  }
  const nlohmann::json j = {
      {"max_formation_error", r.max_formation_error},
      {"mean_formation_error", r.mean_formation_error},
      {"min_robot_distance", finite_or_null(r.min_robot_distance)},
      {"min_obstacle_clearance", finite_or_null(r.min_obstacle_clearance)},
      {"collisions", r.collisions},
      {"collision_events", events},
      {"goal_reached", r.goal_reached},
      {"robots_off_slot", off},
      {"time_to_goal_s", r.time_to_goal_s},
      {"formation_changes", r.formation_changes},
      {"column_changes", r.column_changes},
      {"assignment_conflicts", r.assignment_conflicts},
      {"aeb_triggers", r.aeb_triggers},
      {"plan_ms", {{"median", r.plan_ms.median}, {"p99", r.plan_ms.p99}}},
      {"simulated_s", r.simulated_s},
      {"planning_cycles", r.planning_cycles},
      {"safety_fallbacks",
       r.fallbacks_observed ? nlohmann::json(r.safety_fallbacks) : nlohmann::json(nullptr)},
      {"plans_sent", r.plans_sent}};
  return j.dump(2);
}

std::string to_text(const RunSummary& r, std::string_view scenario) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << "scenario " << scenario << " (" << r.simulated_s
      << " s)\n"
      << "  formation error f_e    max " << r.max_formation_error << "  mean "
      << r.mean_formation_error << "\n"
      << "  min robot distance     " << r.min_robot_distance << " m\n"
      << "  min obstacle clearance " << r.min_obstacle_clearance << " m\n"
      << "  collisions             " << r.collisions << "\n";
  for (const CollisionReport& c : r.collision_events) {
    out << "    at " << std::setprecision(2) << c.t_s << " s: " << c.what << " at (" << c.x << ", "
        << c.y << ")\n"
        << std::setprecision(3);
  }
  out << "  goal reached           " << (r.goal_reached ? "yes" : "no") << " at "
      << r.time_to_goal_s << " s\n";
  for (const RobotOffSlot& o : r.robots_off_slot) {
    out << "    robot " << o.robot << " at (" << std::setprecision(2) << o.position.x() << ", "
        << o.position.y() << "), " << o.distance << " m from its slot at (" << o.slot.x() << ", "
        << o.slot.y() << ")\n"
        << std::setprecision(3);
  }
  out << "  formation changes      " << r.formation_changes << " (" << r.column_changes
      << " of the columns, assignment conflicts " << r.assignment_conflicts << ")\n"
      << "  AEB triggers           " << r.aeb_triggers << "\n"
      << "  safety fallbacks       ";
  if (r.fallbacks_observed) {
    out << r.safety_fallbacks << " of " << r.planning_cycles << " plans\n";
  } else {
    out << "not observed (" << r.planning_cycles << " plans)\n";
  }
  out << "  plans sent             " << r.plans_sent << "\n"
      << "  plan time              median " << r.plan_ms.median << " ms  p99 " << r.plan_ms.p99
      << " ms\n";
  return out.str();
}

}  // namespace react::sim
