#include "react/sim/run_summary.hpp"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

namespace react::sim {

void take_ground_truth(const MetricsSummary& metrics, RunSummary& summary) {
  summary.max_formation_error = metrics.max_formation_error;
  summary.mean_formation_error = metrics.mean_formation_error;
  summary.min_robot_distance = metrics.min_robot_distance;
  summary.min_obstacle_clearance = metrics.min_obstacle_clearance;
  summary.collisions = metrics.collisions;
}

std::string to_json(const RunSummary& r) {
  const auto finite_or_null = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  const nlohmann::json j = {{"max_formation_error", r.max_formation_error},
                            {"mean_formation_error", r.mean_formation_error},
                            {"min_robot_distance", finite_or_null(r.min_robot_distance)},
                            {"min_obstacle_clearance", finite_or_null(r.min_obstacle_clearance)},
                            {"collisions", r.collisions},
                            {"goal_reached", r.goal_reached},
                            {"time_to_goal_s", r.time_to_goal_s},
                            {"formation_changes", r.formation_changes},
                            {"assignment_conflicts", r.assignment_conflicts},
                            {"aeb_triggers", r.aeb_triggers},
                            {"plan_ms", {{"median", r.plan_ms.median}, {"p99", r.plan_ms.p99}}},
                            {"simulated_s", r.simulated_s},
                            {"planning_cycles", r.planning_cycles},
                            {"safety_fallbacks", r.fallbacks_observed
                                                     ? nlohmann::json(r.safety_fallbacks)
                                                     : nlohmann::json(nullptr)}};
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
      << "  collisions             " << r.collisions << "\n"
      << "  goal reached           " << (r.goal_reached ? "yes" : "no") << " at "
      << r.time_to_goal_s << " s\n"
      << "  formation changes      " << r.formation_changes << " (assignment conflicts "
      << r.assignment_conflicts << ")\n"
      << "  AEB triggers           " << r.aeb_triggers << "\n"
      << "  safety fallbacks       ";
  if (r.fallbacks_observed) {
    out << r.safety_fallbacks << " of " << r.planning_cycles << " plans\n";
  } else {
    out << "not observed (" << r.planning_cycles << " plans)\n";
  }
  out
      << "  plan time              median " << r.plan_ms.median << " ms  p99 " << r.plan_ms.p99
      << " ms\n";
  return out.str();
}

}  // namespace react::sim
