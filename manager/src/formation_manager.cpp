#include "react/manager/formation_manager.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "react/assignment/conflict_checker.hpp"
#include "react/assignment/grid_problem.hpp"

namespace react::manager {
namespace {

std::string num(double v) { return std::to_string(v); }

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

// "manager: too_narrow: formation: ..." (the formation library's code and message).
Error from_formation(const formation::Error& e) {
  return Error{"manager: " + std::string(formation::to_string(e.code)) + ": " + e.message};
}

// How far the robot of `slot` is from it, the virtual centre at `centre`.
double to_slot(const Pose2& centre, const FormationSlot& slot,
               const std::map<RobotId, Eigen::Vector2d>& positions) {
  return (centre.position + Eigen::Rotation2Dd(centre.heading) * slot.offset -
          positions.at(slot.robot_id))
      .norm();
}

}  // namespace

std::optional<Error> validate(const ManagerOptions& o) {
  if (!positive(o.robot_size)) {
    return Error{"manager: robot_size must be finite and > 0, got " + num(o.robot_size)};
  }
  if (o.initial_columns < 1) {
    return Error{"manager: initial_columns must be >= 1, got " + std::to_string(o.initial_columns)};
  }
  if (!positive(o.lookahead)) {
    return Error{"manager: lookahead must be finite and > 0, got " + num(o.lookahead)};
  }
  if (!positive(o.sampling_step)) {
    return Error{"manager: sampling_step must be finite and > 0, got " + num(o.sampling_step)};
  }
  if ((o.cell_x && !positive(*o.cell_x)) || (o.cell_y && !positive(*o.cell_y))) {
    return Error{"manager: cell_x and cell_y must be finite and > 0"};
  }
  if (o.grid_margin < 0 || o.max_grid_refinements < 0) {
    return Error{"manager: grid_margin and max_grid_refinements must be >= 0"};
  }
  if (!std::isfinite(o.shift_band) || o.shift_band < 0.0) {
    return Error{"manager: shift_band must be finite and >= 0, got " + num(o.shift_band)};
  }
  if (!positive(o.reassign_distance) || !positive(o.reassign_after_s)) {
    return Error{"manager: reassign_distance and reassign_after_s must be finite and > 0, got " +
                 num(o.reassign_distance) + " and " + num(o.reassign_after_s)};
  }
  if (o.seed_step && !positive(*o.seed_step)) {
    return Error{"manager: seed_step must be finite and > 0, got " + num(*o.seed_step)};
  }
  if (auto e = formation::validate(selector_options(o))) return from_formation(*e);
  return std::nullopt;
}

formation::ColumnSelectorOptions selector_options(const ManagerOptions& o) {
  formation::ColumnSelectorOptions s;
  s.layout.lateral_spacing = o.lateral_spacing;
  s.layout.longitudinal_spacing = o.longitudinal_spacing;
  s.layout.robot_width = o.robot_size;
  s.layout.safety_margin = o.safety_margin;
  s.layout.max_columns = o.max_columns.value_or(std::max(1, o.initial_columns));
  s.widening_band = o.widening_band;
  return s;
}

FormationManager::FormationManager(const ManagerOptions& options, RouteReference route,
                                   std::vector<RobotId> robots)
    : options_(options),
      route_(std::move(route)),
      robots_(std::move(robots)),
      members_(robots_),
      generator_(selector_options(options).layout),
      selector_(selector_options(options)),
      width_(route_, options.width) {}

Result<FormationManager> FormationManager::create(const ManagerOptions& options,
                                                  RouteReference route,
                                                  std::vector<RobotId> robots) {
  if (auto e = validate(options)) return *e;
  if (robots.empty()) return Error{"manager: the fleet has no robots"};
  if (robots.size() > kMaxRobots) {
    return Error{"manager: " + std::to_string(robots.size()) + " robots, more than " +
                 std::to_string(kMaxRobots)};
  }
  std::sort(robots.begin(), robots.end());
  const auto dup = std::adjacent_find(robots.begin(), robots.end());
  if (dup != robots.end()) {
    return Error{"manager: robot id " + std::to_string(*dup) + " is listed twice"};
  }
  return FormationManager(options, std::move(route), std::move(robots));
}

Result<FormationManager> FormationManager::resume(const ManagerOptions& options,
                                                  const std::vector<Eigen::Vector2d>& route,
                                                  double speed, std::vector<RobotId> robots,
                                                  const Formation& last) {
  const std::string name = "manager: formation " + std::to_string(last.id);
  if (last.reference_path != route || last.reference_speed != speed) {
    return Error{name + " follows another route or speed than the scenario's"};
  }
  Result<RouteReference> reference = RouteReference::from_formation(last);
  if (!reference) return Error{name + ": " + reference.error().message};
  Result<FormationManager> made = create(options, std::move(reference).value(), std::move(robots));
  if (!made) return made;
  FormationManager& manager = made.value();
  std::vector<RobotId> members;
  for (const FormationSlot& slot : last.slots) {
    if (!std::binary_search(manager.robots_.begin(), manager.robots_.end(), slot.robot_id)) {
      return Error{name + " has robot " + std::to_string(slot.robot_id) + ", not in the fleet"};
    }
    members.push_back(slot.robot_id);
  }
  if (members.empty()) return Error{name + " has no robots"};
  if (last.id == std::numeric_limits<std::uint32_t>::max()) return Error{name + ": no id left"};
  std::sort(members.begin(), members.end());
  manager.members_ = std::move(members);
  manager.current_ = last;
  // An interlaced layout is symmetric across the route (every column holds a robot): the shift
  // is the middle of the slots' lateral extent.
  const auto [lowest, highest] = std::minmax_element(
      last.slots.begin(), last.slots.end(),
      [](const FormationSlot& a, const FormationSlot& b) { return a.offset.y() < b.offset.y(); });
  manager.shift_ = 0.5 * (lowest->offset.y() + highest->offset.y());
  manager.next_id_ = last.id + 1;
  return made;
}

std::optional<Error> FormationManager::check_positions(
    const std::map<RobotId, Eigen::Vector2d>& positions) const {
  if (positions.empty()) return Error{"manager: no robot positions"};
  for (const auto& [id, p] : positions) {
    if (!std::binary_search(robots_.begin(), robots_.end(), id)) {
      return Error{"manager: unknown robot id " + std::to_string(id)};
    }
    if (!p.allFinite()) {
      return Error{"manager: the position of robot " + std::to_string(id) + " is not finite"};
    }
  }
  for (RobotId id : robots_) {
    if (positions.find(id) == positions.end()) {
      return Error{"manager: no position for robot " + std::to_string(id)};
    }
  }
  return std::nullopt;
}

Result<ManagerDecision> FormationManager::make_formation(
    TimeNs now, const std::map<RobotId, Eigen::Vector2d>& positions, int columns,
    const std::vector<RobotId>& members, double shift) const {
  if (auto e = check_positions(positions)) return *e;
  const int n = static_cast<int>(members.size());
  const formation::Result<formation::InterlacedLayout> layout = generator_.layout(n, columns);
  if (!layout) return from_formation(layout.error());

  // Sec. III: robots and targets in the route-aligned frame at the virtual centre.
  const Pose2 centre = route_.pose_at(now);
  const Eigen::Rotation2Dd to_route(-centre.heading);
  std::vector<Eigen::Vector2d> starts;
  std::vector<Eigen::Vector2d> targets;
  for (RobotId id : members) starts.push_back(to_route * (positions.at(id) - centre.position));
  for (const formation::InterlacedSlot& slot : layout->slots) {
    targets.push_back(slot.offset + Eigen::Vector2d(0.0, shift));
  }

  assignment::GridOptions grid;
  grid.cell_x = options_.cell_x.value_or(options_.longitudinal_spacing);
  grid.cell_y = options_.cell_y.value_or(options_.lateral_spacing);
  grid.margin = options_.grid_margin;
  int refinements = 0;
  Result<assignment::GridInstance> instance = assignment::make_grid_problem(starts, targets, grid);
  while (!instance && refinements < options_.max_grid_refinements) {
    // Most often two robots rounded into one cell: halve the cells (slots stay on the grid).
    ++refinements;
    grid.cell_x /= 2.0;
    grid.cell_y /= 2.0;
    instance = assignment::make_grid_problem(starts, targets, grid);
  }
  if (!instance) return Error{"manager: TCF-R2T grid: " + instance.error().message};

  assignment::TcfR2tSolver solver(options_.tcf);
  const Result<assignment::TcfR2tResult> solved = solver.solve(instance->problem);
  if (!solved) return Error{"manager: TCF-R2T failed: " + solved.error().message};
  const assignment::GridSolution& solution = solved->solution;
  const assignment::ConflictReport report = assignment::check_solution(instance->problem, solution);
  if (!report.ok()) {
    return Error{"manager: TCF-R2T solution rejected by the conflict checker: " +
                 report.problems.front()};
  }
  const int makespan = solution.makespan;
  if (static_cast<std::size_t>(makespan) + 1 > Formation::kMaxSeedWaypoints) {
    return Error{"manager: the transition takes " + std::to_string(makespan) +
                 " grid steps, more than a seed path holds"};
  }

  ManagerDecision decision;
  decision.shift = shift;
  decision.makespan = makespan;
  decision.column_changes = solution.column_changes;
  decision.grid_refinements = refinements;
  Formation& f = decision.formation;
  f.stamp = now;
  f.columns = columns;
  f.reference_path = route_.points();
  f.reference_speed = route_.speed();
  // Before the reference starts, its start (the centre waits at arc length 0 until then): a
  // receiver extrapolates from (reference_time, reference_arc_length) at reference_speed.
  f.reference_time = std::max(now, route_.start_time());
  f.reference_arc_length = route_.arc_length_at(f.reference_time);
  f.seed_step = options_.seed_step.value_or(grid.cell_x / route_.speed());

  // slots in layout order; robot i (sorted ids) took target assignment[i].
  f.slots.resize(layout->slots.size());
  for (std::size_t j = 0; j < layout->slots.size(); ++j) f.slots[j].offset = targets[j];
  for (std::size_t i = 0; i < members.size(); ++i) {
    f.slots[static_cast<std::size_t>(solution.assignment[i])].robot_id = members[i];
  }

  const std::vector<std::vector<Eigen::Vector2d>> metric =
      assignment::metric_paths(instance->frame, solution);
  const double shift_x = instance->frame.target_shift_x;
  for (std::size_t i = 0; i < members.size(); ++i) {
    SeedPath& seed = f.seed_paths.emplace_back();
    seed.robot_id = members[i];
    for (int k = 0; k <= makespan; ++k) {
      const double fraction = makespan > 0 ? static_cast<double>(k) / makespan : 1.0;
      const Eigen::Vector2d relative =
          metric[i][static_cast<std::size_t>(k)] - Eigen::Vector2d(fraction * shift_x, 0.0);
      const Pose2 pose = route_.pose_at(now + from_seconds(k * f.seed_step));
      seed.waypoints.push_back(pose.position + Eigen::Rotation2Dd(pose.heading) * relative);
    }
  }
  return decision;
}

FormationManager::WayToSlots FormationManager::way_to_slots(
    const Formation& formation, TimeNs now,
    const std::map<RobotId, Eigen::Vector2d>& positions) const {
  const Pose2 centre = route_.pose_at(now);
  WayToSlots way;
  for (const FormationSlot& slot : formation.slots) {
    const double d = to_slot(centre, slot, positions);
    way.sum += d;
    way.longest = std::max(way.longest, d);
  }
  return way;
}

bool FormationManager::held_off_slots(TimeNs now,
                                      const std::map<RobotId, Eigen::Vector2d>& positions) {
  constexpr double kProgress = 0.05;  // [m] closer to its slot: not held
  const Pose2 centre = route_.pose_at(now);
  bool held = false;
  for (const FormationSlot& slot : current_->slots) {
    const double d = to_slot(centre, slot, positions);
    if (d <= options_.reassign_distance) {
      off_slot_.erase(slot.robot_id);
      continue;
    }
    const auto [it, first] = off_slot_.try_emplace(slot.robot_id, OffSlot{now, d});
    if (!first && d < it->second.distance - kProgress) it->second = OffSlot{now, d};
    held = held || now - it->second.since > from_seconds(options_.reassign_after_s);
  }
  return held;
}

bool FormationManager::drives_along_route(const TrackedObstacle& o, double length) const {
  const Eigen::Vector2d t = route_.tangent_at(route_.closest_arc_length(o.position));
  const double along = o.velocity.dot(t);
  const double across = std::abs(t.x() * o.velocity.y() - t.y() * o.velocity.x());
  // The time the formation takes to pass it, at most the time it takes to drive its profile's
  // length (the reference speed for the formation's, as for the profile).
  const double speed = route_.speed();
  const double span = (options_.lookahead + length) / speed;
  const double closing = std::abs(speed - along);
  const double passing =
      closing * span > length + 2.0 * o.radius ? (length + 2.0 * o.radius) / closing : span;
  return std::abs(along) * passing > options_.shift_band && across * passing <= options_.shift_band;
}

Result<std::vector<formation::WidthSample>> FormationManager::lasting_profile(
    const ProfileRequest& request, const std::vector<formation::WidthSample>& profile,
    const OccupancyGrid* grid, const TrackedObstacles* obstacles) const {
  // The map, the static discs, the robots left out and the tracked obstacles that drive along
  // the route (drives_along_route): each stays on its side of the formation while it passes.
  // Any other tracked obstacle moves on (one that waits may start any time), and the robots'
  // planners make way for it: shifted away from one, the formation would drive its robots
  // across and back. `profile` (with every obstacle) serves where all count.
  TrackedObstacles lasting;
  if (obstacles != nullptr) {
    lasting.stamp = obstacles->stamp;
    for (const TrackedObstacle& o : obstacles->obstacles) {
      if (o.id >= kRobotObstacleId || drives_along_route(o, -request.from)) {
        lasting.obstacles.push_back(o);
      }
    }
  }
  if (obstacles != nullptr && lasting.obstacles.size() < obstacles->obstacles.size()) {
    return width_.profile(request, grid, &lasting);
  }
  return profile;
}

int FormationManager::aligned_columns(const std::vector<formation::WidthSample>& profile,
                                      int columns, int current_columns) const {
  // More columns than now need widening_band to spare, as the selector's widening does: a
  // range that only just exists would be gone again a sample on.
  const auto fits = [&](int c, std::optional<double> side_of) {
    const double band = c > current_columns ? selector_.options().widening_band : 0.0;
    return !formation::lateral_shift_ranges(profile, generator_.required_width(c) + band, side_of)
                .empty();
  };
  // On the formation's side of what it passes, else on any: fewer columns beside an obstacle
  // rather than all of them across its way to the other side.
  for (const std::optional<double> side_of :
       {std::optional<double>(shift_), std::optional<double>()}) {
    for (int c = columns; c >= 1; --c) {
      if (fits(c, side_of)) return c;
    }
  }
  return 1;  // none fits
}

double FormationManager::lateral_shift(const std::vector<formation::WidthSample>& profile,
                                       int columns, bool same, double route_left) const {
  // On the formation's side of what it passes (see aligned_columns), else on any.
  std::vector<formation::ShiftRange> ranges =
      formation::lateral_shift_ranges(profile, generator_.required_width(columns), shift_);
  if (ranges.empty()) {
    ranges = formation::lateral_shift_ranges(profile, generator_.required_width(columns));
  }
  // No shift fits every sample: as it is, or centred.
  if (ranges.empty()) return same ? shift_ : 0.0;
  // The range the formation is in, else the nearest: the least move across, and (from the
  // same-side ranges) none through an obstacle.
  const auto away = [this](const formation::ShiftRange& r) {
    return std::abs(r.nearest(shift_) - shift_);
  };
  const formation::ShiftRange range =
      *std::min_element(ranges.begin(), ranges.end(),
                        [&](const formation::ShiftRange& a, const formation::ShiftRange& b) {
                          return away(a) < away(b);
                        });
  // The shift nearest the route with shift_band to spare each side (the middle of a narrower
  // range): the profile moves with the formation, and a shift at the range's edge would no
  // longer fit a few centimetres on.
  const double band = options_.shift_band;
  const double spare = std::min(band, 0.5 * (range.hi - range.lo));
  const double wanted = formation::ShiftRange{range.lo + spare, range.hi - spare}.nearest(0.0);
  if (!same) return wanted;
  // The current shift while it fits where less of the route is left than the larger of the
  // lookahead and the move across: a formation of car-like robots arriving at its goal, or standing
  // there, moves across only by a manoeuvre back and forth of each robot.
  if (range.contains(shift_) &&
      route_left < std::max(options_.lookahead, std::abs(wanted - shift_))) {
    return shift_;
  }
  // Else the current shift while it fits, unless the wanted one is the route itself or
  // shift_band nearer it.
  if (wanted == 0.0 || !range.contains(shift_) || std::abs(wanted - shift_) > band) return wanted;
  return shift_;
}

Result<ManagerDecision> FormationManager::update(
    TimeNs now, const std::map<RobotId, Eigen::Vector2d>& positions, const OccupancyGrid* grid,
    const TrackedObstacles* obstacles, const std::set<RobotId>& out) {
  if (auto e = check_positions(positions)) return *e;
  std::vector<RobotId> members;
  for (RobotId id : robots_) {
    if (!out.contains(id)) members.push_back(id);
  }
  if (members.empty()) return Error{"manager: every robot is left out of the formation"};
  const bool regroup = members != members_;
  // The robots left out stand in the way: discs in the navigable width.
  TrackedObstacles with_out;
  if (!out.empty()) {
    if (obstacles != nullptr) with_out = *obstacles;
    for (RobotId id : robots_) {
      if (!out.contains(id)) continue;
      with_out.obstacles.push_back({kRobotObstacleId + id, positions.at(id),
                                    Eigen::Vector2d::Zero(), 0.5 * options_.robot_size});
    }
    obstacles = &with_out;
  }
  const int n = static_cast<int>(members.size());
  const int cap = std::min(n, selector_.options().layout.max_columns);
  const int current_columns =
      current_ ? std::min(current_->columns, cap) : std::clamp(options_.initial_columns, 1, cap);

  // Sec. II-B: the width profile from beside the formation to `lookahead` ahead of its front.
  const formation::Result<double> length = generator_.length(n, current_columns);
  if (!length) return from_formation(length.error());
  ProfileRequest request;
  const double centre_s = route_.arc_length_at(now);  // the virtual centre's arc length
  request.front = centre_s + 0.5 * *length;
  request.from = -*length;
  request.to = options_.lookahead;
  request.step = options_.sampling_step;
  request.now = now;
  request.speed = route_.speed();
  const Result<std::vector<formation::WidthSample>> profile =
      width_.profile(request, grid, obstacles);
  if (!profile) return profile.error();
  double min_width = profile->front().width;
  for (const formation::WidthSample& w : *profile) min_width = std::min(min_width, w.width);

  formation::ColumnDecision columns;
  columns.columns = current_columns;
  if (current_ && regroup) {
    // Other robots: as many columns as the narrowest width holds (up to the cap), not the
    // current count, which was chosen for other robots and another width: a robot left out in a
    // narrowing leaves room for one column beside it, and with it taken back the selector's
    // hysteresis would keep that one column to the goal (SystemFaults.AKilledAgent...).
    const formation::Result<int> fit = generator_.fit_columns(n, min_width);
    if (!fit) return from_formation(fit.error());
    columns.columns = std::min(*fit, cap);
  } else if (current_) {
    const formation::Result<formation::ColumnDecision> decided =
        selector_.decide(current_columns, n, *profile);
    if (!decided) return from_formation(decided.error());
    columns = *decided;
  }
  // Sec. II-B: the columns across the free interval, as near the route as it allows.
  double shift = options_.lateral_shift ? shift_ : 0.0;
  std::vector<formation::WidthSample> lasting;  // lasting_profile (lateral_shift only)
  if (options_.lateral_shift) {
    Result<std::vector<formation::WidthSample>> lasting_only =
        lasting_profile(request, *profile, grid, obstacles);
    if (!lasting_only) return lasting_only.error();
    lasting = std::move(lasting_only).value();
    // Fewer columns where the free intervals beside and ahead of the formation do not line up
    // for these (a chicane): the formation is rigid, and wide enough at every sample it would
    // still drive a column into an obstacle. Not the first formation: the robots stand in it,
    // and the selector decides from the next update on too (narrowed from the start grid at
    // once, robots in a narrowing backed into each other for their new slots). The profile is
    // the current formation's; one of fewer columns is longer, and the next update looks again.
    const int aligned =
        current_ ? aligned_columns(lasting, columns.columns, current_columns) : columns.columns;
    if (aligned < columns.columns) {
      columns.columns = aligned;
      columns.change = aligned < current_columns   ? formation::ColumnChange::kNarrow
                       : aligned > current_columns ? formation::ColumnChange::kWiden
                                                   : formation::ColumnChange::kKeep;
    }
  }
  const bool same = current_ && columns.columns == current_columns && !regroup;
  if (options_.lateral_shift) {
    shift = lateral_shift(lasting, columns.columns, same, route_.length() - centre_s);
  }
  const bool shifted = same && shift != shift_;
  std::optional<ManagerDecision> reassigned;
  if (same && !shifted && held_off_slots(now, positions)) {
    // Held off their slots: TCF-R2T again from here, kept only if it assigns otherwise.
    Result<ManagerDecision> again = make_formation(now, positions, columns.columns, members, shift);
    if (again.ok()) {
      const WayToSlots before = way_to_slots(*current_, now, positions);
      const WayToSlots after = way_to_slots(again->formation, now, positions);
      if (after.sum < before.sum - options_.reassign_distance ||
          after.longest < before.longest - options_.reassign_distance) {
        reassigned = *again;
      }
    }
    off_slot_.clear();  // the next look in reassign_after_s, whatever came of this one
  }
  if (same && !shifted && !reassigned) {
    ManagerDecision keep;
    keep.formation = *current_;
    keep.columns = columns;
    keep.min_width = min_width;
    keep.shift = shift_;
    return keep;
  }
  Result<ManagerDecision> made =
      reassigned ? Result<ManagerDecision>(std::move(*reassigned))
                 : make_formation(now, positions, columns.columns, members, shift);
  if (!made) return made;
  ManagerDecision decision = std::move(made).value();
  decision.publish = true;
  decision.reassigned = reassigned.has_value();
  decision.shifted = shifted;
  decision.columns = columns;
  decision.min_width = min_width;
  decision.formation.id = next_id_++;
  current_ = decision.formation;
  shift_ = shift;
  members_ = std::move(members);
  off_slot_.clear();
  return decision;
}

}  // namespace react::manager
