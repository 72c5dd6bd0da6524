#include "react/config/planner.hpp"

#include "react/core/trajectory.hpp"
#include "reader.hpp"

namespace react::config {
namespace {

using detail::format_number;
using detail::MapReader;

PlannerConfig read_planner(const detail::Document& document) {
  PlannerConfig planner;
  planner.source = document.source.name;
  MapReader root = detail::root_map(document);
  const auto positive = detail::greater_than(0.0);
  const auto non_negative = detail::at_least(0.0);

  root.optional("rate_hz", planner.rate_hz, positive);
  root.optional("continuity_tolerance_mps", planner.continuity_tolerance_mps, non_negative);

  MapReader horizon = root.optional_map("horizon");
  horizon.optional("duration_s", planner.horizon.duration_s, positive);
  horizon.optional(
      "pieces", planner.horizon.pieces,
      detail::in_closed(std::int64_t{2}, static_cast<std::int64_t>(PlannedTrajectory::kMaxPieces)));
  horizon.optional("samples_per_piece", planner.horizon.samples_per_piece, detail::at_least(1));
  horizon.finish();

  MapReader weights = root.optional_map("weights");
  weights.optional("inter", planner.weights.inter, non_negative);
  weights.optional("obs", planner.weights.obs, non_negative);
  weights.optional("dyn", planner.weights.dyn, non_negative);
  weights.optional("form", planner.weights.form, non_negative);
  weights.optional("ctrl", planner.weights.ctrl, non_negative);
  weights.optional("time", planner.weights.time, non_negative);
  weights.finish();

  MapReader collision = root.optional_map("collision");
  collision.optional("d_thr_wmr", planner.collision.d_thr_wmr, positive);
  collision.optional("d_thr_obs", planner.collision.d_thr_obs, positive);
  collision.optional("inter_robot_b", planner.collision.inter_robot_b, detail::in_open(0.0, 1.0));
  collision.finish();

  MapReader formation = root.optional_map("formation");
  formation.optional("a", planner.formation.a, positive);
  formation.optional_enum(
      "laplacian", planner.formation.laplacian,
      {{"normalized", LaplacianKind::kNormalized}, {"plain", LaplacianKind::kPlain}});
  formation.optional("neighbours", planner.formation.neighbours, detail::at_least(0));
  formation.finish();

  MapReader solver = root.optional_map("solver");
  solver.optional("max_iterations", planner.solver.max_iterations, detail::at_least(1));
  solver.optional("time_cap_ms", planner.solver.time_cap_ms, positive);
  const double period_ms = 1000.0 / planner.rate_hz;
  if (planner.solver.time_cap_ms >= period_ms) {
    solver.fail_at("time_cap_ms", "must be < 1000 / rate_hz = " + format_number(period_ms) +
                                      " ms, got " + format_number(planner.solver.time_cap_ms));
  }
  solver.optional("function_tolerance", planner.solver.function_tolerance, non_negative);
  solver.optional("gradient_tolerance", planner.solver.gradient_tolerance, non_negative);
  solver.optional("lbfgs_memory", planner.solver.lbfgs_memory, detail::at_least(1));
  solver.finish();

  MapReader recovery = root.optional_map("recovery");
  recovery.optional("max_slow_down", planner.recovery.max_slow_down, detail::at_least(1.0));
  recovery.optional("back_out_after_s", planner.recovery.back_out_after_s, non_negative);
  recovery.optional("back_out_distance_m", planner.recovery.back_out_distance_m, positive);
  recovery.optional("back_out_speed_mps", planner.recovery.back_out_speed_mps, positive);
  if (planner.recovery.back_out_speed_mps > kMaxBackOutSpeed) {
    recovery.fail_at("back_out_speed_mps", "must be <= the tracking controller's reverse speed " +
                                               format_number(kMaxBackOutSpeed) + " m/s, got " +
                                               format_number(planner.recovery.back_out_speed_mps));
  }
  recovery.optional("turn_around_distance_m", planner.recovery.turn_around_distance_m,
                    non_negative);
  recovery.optional("turn_around_after_s", planner.recovery.turn_around_after_s, positive);
  recovery.optional("turn_around_speed_mps", planner.recovery.turn_around_speed_mps, positive);
  recovery.finish();

  MapReader give_way = root.optional_map("give_way");
  give_way.optional("distance_m", planner.give_way.distance_m, positive);
  give_way.optional("room_m", planner.give_way.room_m, non_negative);
  give_way.optional("after_s", planner.give_way.after_s, non_negative);
  give_way.finish();

  MapReader safety = root.optional_map("safety");
  safety.optional("check_step_s", planner.safety.check_step_s, positive);
  if (planner.safety.check_step_s > planner.horizon.duration_s) {
    safety.fail_at("check_step_s", "must be <= horizon.duration_s (" +
                                       format_number(planner.horizon.duration_s) + "), got " +
                                       format_number(planner.safety.check_step_s));
  }
  safety.optional("check_horizon_s", planner.safety.check_horizon_s, detail::at_least(0.0));
  if (planner.safety.check_horizon_s > 0.0 &&
      planner.safety.check_horizon_s < planner.safety.check_step_s) {
    safety.fail_at("check_horizon_s", "must be 0 or >= check_step_s (" +
                                          format_number(planner.safety.check_step_s) + "), got " +
                                          format_number(planner.safety.check_horizon_s));
  }
  safety.optional("severity_time_s", planner.safety.severity_time_s, positive);
  safety.optional("obstacle_horizon_s", planner.safety.obstacle_horizon_s, non_negative);
  safety.finish();

  MapReader publication = root.optional_map("publication");
  publication.optional("tolerance_m", planner.publication.tolerance_m, non_negative);
  publication.optional("window_s", planner.publication.window_s, positive);
  publication.optional("max_interval_s", planner.publication.max_interval_s,
                       detail::in_open(0.0, kTrajectoryDeadlineS));
  publication.finish();

  root.finish();
  return planner;
}

}  // namespace

PlannerConfig load_planner(const std::filesystem::path& file) {
  return read_planner(detail::read_document(file));
}

PlannerConfig parse_planner(std::string_view yaml, std::string_view source_name) {
  return read_planner(detail::parse_document(yaml, source_name));
}

}  // namespace react::config
