#include "react/dds/conversion.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <string>

namespace react::dds {
namespace {

constexpr std::size_t kNoIndex = std::numeric_limits<std::size_t>::max();

std::string field_name(std::string_view name, std::size_t index) {
  std::string out(name);
  if (index != kNoIndex) out += "[" + std::to_string(index) + "]";
  return out;
}

std::string number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return std::to_string(v);
}

// Applies validation rules in order and keeps the first failure. Detail strings are only
// built for a failure, so checking a valid sample does not allocate.
class Rules {
 public:
  explicit Rules(const RobotRoster& roster) : roster_(roster) {}

  bool failed() const { return rejection_.has_value(); }
  std::optional<Rejection> result() && { return std::move(rejection_); }

  void fail(RejectReason reason, std::string detail) {
    if (!failed()) rejection_ = Rejection{reason, std::move(detail)};
  }

  void finite(double v, std::string_view name, std::size_t index = kNoIndex) {
    if (!failed() && !std::isfinite(v)) {
      fail(RejectReason::kNonFinite, field_name(name, index) + " is " + number(v));
    }
  }
  void finite(const msg::Vector2& v, std::string_view name, std::size_t index = kNoIndex) {
    if (failed() || (std::isfinite(v.x()) && std::isfinite(v.y()))) return;
    const bool x_bad = !std::isfinite(v.x());
    fail(RejectReason::kNonFinite,
         field_name(name, index) + (x_bad ? ".x is " : ".y is ") + number(x_bad ? v.x() : v.y()));
  }
  void finite(const msg::Pose2D& p, std::string_view name) {
    if (failed()) return;
    const double values[] = {p.x(), p.y(), p.theta()};
    const char* suffixes[] = {".x is ", ".y is ", ".theta is "};
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(values[i])) {
        fail(RejectReason::kNonFinite, std::string(name) + suffixes[i] + number(values[i]));
        return;
      }
    }
  }
  // Every point finite; a failing one is named name[k].
  void finite_points(const std::vector<msg::Vector2>& points, std::string_view name) {
    for (std::size_t k = 0; k < points.size() && !failed(); ++k) finite(points[k], name, k);
  }
  void positive_duration(double v, std::string_view name, std::size_t index = kNoIndex) {
    finite(v, name, index);
    if (!failed() && !(v > 0.0)) {
      fail(RejectReason::kNonPositiveDuration,
           field_name(name, index) + " must be > 0, got " + number(v));
    }
  }
  void in_range(bool ok, std::string_view name, double v, std::string_view expectation,
                std::size_t index = kNoIndex) {
    if (!failed() && !ok) {
      fail(RejectReason::kOutOfRange,
           field_name(name, index) + " must be " + std::string(expectation) + ", got " + number(v));
    }
  }
  void at_most(std::size_t size, std::size_t bound, std::string_view name) {
    if (!failed() && size > bound) {
      fail(RejectReason::kInconsistentSize, std::string(name) + " has " + std::to_string(size) +
                                                " elements, more than " + std::to_string(bound));
    }
  }
  void known_robot(RobotId id, std::string_view name, std::size_t index = kNoIndex) {
    if (!failed() && !roster_.contains(id)) {
      fail(RejectReason::kUnknownRobot,
           field_name(name, index) + " = " + std::to_string(id) + " is not in the fleet");
    }
  }
  // Known and not seen before in this sample.
  void unique_robot(RobotId id, std::set<RobotId>& seen, std::string_view name, std::size_t index) {
    known_robot(id, name, index);
    if (!failed() && !seen.insert(id).second) {
      fail(RejectReason::kDuplicateId,
           field_name(name, index) + " = " + std::to_string(id) + " appears twice");
    }
  }

 private:
  const RobotRoster& roster_;
  std::optional<Rejection> rejection_;
};

Eigen::Vector2d to_eigen(const msg::Vector2& v) { return {v.x(), v.y()}; }

msg::Vector2 to_msg_vector(const Eigen::Vector2d& v) {
  msg::Vector2 out;
  out.x(v.x());
  out.y(v.y());
  return out;
}

Pose2 to_pose(const msg::Pose2D& p) { return Pose2{{p.x(), p.y()}, p.theta()}; }

msg::Pose2D to_msg_pose(const Pose2& p) {
  msg::Pose2D out;
  out.x(p.position.x());
  out.y(p.position.y());
  out.theta(p.heading);
  return out;
}

void to_msg_points(const std::vector<Eigen::Vector2d>& in, std::vector<msg::Vector2>& out) {
  out.resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) out[i] = to_msg_vector(in[i]);
}

void from_msg_points(const std::vector<msg::Vector2>& in, std::vector<Eigen::Vector2d>& out) {
  out.resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) out[i] = to_eigen(in[i]);
}

}  // namespace

// ---------------------------------------------------------------------------------- formation

void to_msg(const Formation& in, msg::Formation& out) {
  out.formation_id(in.id);
  out.stamp_ns(in.stamp);
  // Out-of-range counts become 0, which check() rejects, instead of wrapping to a valid one.
  out.columns(in.columns >= 0 && in.columns <= 0xFFFF ? static_cast<std::uint16_t>(in.columns) : 0);
  out.slots().resize(in.slots.size());
  for (std::size_t i = 0; i < in.slots.size(); ++i) {
    out.slots()[i].robot_id(in.slots[i].robot_id);
    out.slots()[i].offset(to_msg_vector(in.slots[i].offset));
  }
  to_msg_points(in.reference_path, out.reference_path());
  out.reference_speed(in.reference_speed);
  out.reference_time_ns(in.reference_time);
  out.reference_arc_length(in.reference_arc_length);
  out.seed_step_s(in.seed_step);
  out.seed_paths().resize(in.seed_paths.size());
  for (std::size_t i = 0; i < in.seed_paths.size(); ++i) {
    out.seed_paths()[i].robot_id(in.seed_paths[i].robot_id);
    to_msg_points(in.seed_paths[i].waypoints, out.seed_paths()[i].waypoints());
  }
}

std::optional<Rejection> check(const msg::Formation& in, const RobotRoster& roster) {
  Rules rules(roster);
  rules.in_range(in.formation_id() > 0, "formation_id", in.formation_id(), "> 0");
  rules.at_most(in.slots().size(), kMaxRobots, "slots");
  rules.at_most(in.reference_path().size(), Formation::kMaxReferencePoints, "reference_path");
  rules.at_most(in.seed_paths().size(), kMaxRobots, "seed_paths");
  if (!rules.failed() && in.slots().empty()) {
    rules.fail(RejectReason::kInconsistentSize, "slots is empty");
  }
  rules.in_range(in.columns() >= 1 && in.columns() <= in.slots().size(), "columns", in.columns(),
                 "in [1, number of slots]");
  std::set<RobotId> slot_ids;
  for (std::size_t i = 0; i < in.slots().size() && !rules.failed(); ++i) {
    rules.unique_robot(in.slots()[i].robot_id(), slot_ids, "slots.robot_id", i);
    rules.finite(in.slots()[i].offset(), "slots.offset", i);
  }
  if (!rules.failed() && in.reference_path().size() < 2) {
    rules.fail(RejectReason::kInconsistentSize, "reference_path has " +
                                                    std::to_string(in.reference_path().size()) +
                                                    " points, needs at least 2");
  }
  rules.finite_points(in.reference_path(), "reference_path");
  rules.finite(in.reference_speed(), "reference_speed");
  rules.in_range(in.reference_speed() >= 0.0, "reference_speed", in.reference_speed(), ">= 0");
  rules.finite(in.reference_arc_length(), "reference_arc_length");
  if (!in.seed_paths().empty()) {
    rules.positive_duration(in.seed_step_s(), "seed_step_s");
  } else {
    rules.finite(in.seed_step_s(), "seed_step_s");
  }
  std::set<RobotId> seed_ids;
  const std::size_t seed_length =
      in.seed_paths().empty() ? 0 : in.seed_paths().front().waypoints().size();
  for (std::size_t i = 0; i < in.seed_paths().size() && !rules.failed(); ++i) {
    const msg::SeedPath& seed = in.seed_paths()[i];
    rules.unique_robot(seed.robot_id(), seed_ids, "seed_paths.robot_id", i);
    if (!rules.failed() && slot_ids.count(seed.robot_id()) == 0) {
      rules.fail(RejectReason::kInconsistentSize, field_name("seed_paths.robot_id", i) + " = " +
                                                      std::to_string(seed.robot_id()) +
                                                      " has no slot");
    }
    rules.at_most(seed.waypoints().size(), Formation::kMaxSeedWaypoints, "seed_paths.waypoints");
    if (!rules.failed() && (seed.waypoints().empty() || seed.waypoints().size() != seed_length)) {
      rules.fail(RejectReason::kInconsistentSize,
                 field_name("seed_paths", i) + " has " + std::to_string(seed.waypoints().size()) +
                     " waypoints, seed_paths[0] has " + std::to_string(seed_length));
    }
    if (!rules.failed()) {
      Rules points(roster);
      points.finite_points(seed.waypoints(), "waypoints");
      if (auto bad = std::move(points).result()) {
        rules.fail(bad->reason, field_name("seed_paths", i) + "." + bad->detail);
      }
    }
  }
  return std::move(rules).result();
}

void from_msg(const msg::Formation& in, Formation& out) {
  out.id = in.formation_id();
  out.stamp = in.stamp_ns();
  out.columns = in.columns();
  out.slots.resize(in.slots().size());
  for (std::size_t i = 0; i < in.slots().size(); ++i) {
    out.slots[i].robot_id = in.slots()[i].robot_id();
    out.slots[i].offset = to_eigen(in.slots()[i].offset());
  }
  from_msg_points(in.reference_path(), out.reference_path);
  out.reference_speed = in.reference_speed();
  out.reference_time = in.reference_time_ns();
  out.reference_arc_length = in.reference_arc_length();
  out.seed_step = in.seed_step_s();
  out.seed_paths.resize(in.seed_paths().size());
  for (std::size_t i = 0; i < in.seed_paths().size(); ++i) {
    out.seed_paths[i].robot_id = in.seed_paths()[i].robot_id();
    from_msg_points(in.seed_paths()[i].waypoints(), out.seed_paths[i].waypoints);
  }
}

// --------------------------------------------------------------------------------- trajectory

void to_msg(const PlannedTrajectory& in, msg::Trajectory& out) {
  out.robot_id(in.robot_id);
  out.seq(in.seq);
  out.stamp_ns(in.stamp);
  out.start_time_ns(in.start_time);
  out.formation_id(in.formation_id);
  out.durations().resize(in.pieces.size());
  out.coefficients().resize(in.pieces.size() * msg::COEFFICIENTS_PER_PIECE);
  for (std::size_t i = 0; i < in.pieces.size(); ++i) {
    out.durations()[i] = in.pieces[i].duration;
    double* c = out.coefficients().data() + i * msg::COEFFICIENTS_PER_PIECE;
    for (int d = 0; d < 2; ++d) {
      for (int k = 0; k < 6; ++k) c[d * 6 + k] = in.pieces[i].coefficients(d, k);
    }
  }
}

std::optional<Rejection> check(const msg::Trajectory& in, const RobotRoster& roster) {
  Rules rules(roster);
  rules.known_robot(in.robot_id(), "robot_id");
  rules.at_most(in.durations().size(), msg::MAX_TRAJECTORY_PIECES, "durations");
  if (!rules.failed() && in.durations().empty()) {
    rules.fail(RejectReason::kInconsistentSize, "durations is empty: no pieces");
  }
  if (!rules.failed() &&
      in.coefficients().size() != in.durations().size() * msg::COEFFICIENTS_PER_PIECE) {
    rules.fail(RejectReason::kInconsistentSize,
               "coefficients has " + std::to_string(in.coefficients().size()) + " values, " +
                   std::to_string(in.durations().size()) + " pieces need " +
                   std::to_string(in.durations().size() * msg::COEFFICIENTS_PER_PIECE));
  }
  double total = 0.0;
  for (std::size_t i = 0; i < in.durations().size() && !rules.failed(); ++i) {
    rules.positive_duration(in.durations()[i], "durations", i);
    total += in.durations()[i];
  }
  rules.in_range(total <= PlannedTrajectory::kMaxTotalDuration, "sum of durations", total,
                 "<= 3600 s");
  rules.in_range(in.start_time_ns() >= 0, "start_time_ns", static_cast<double>(in.start_time_ns()),
                 ">= 0");
  for (std::size_t i = 0; i < in.coefficients().size() && !rules.failed(); ++i) {
    rules.finite(in.coefficients()[i], "coefficients", i);
  }
  return std::move(rules).result();
}

void from_msg(const msg::Trajectory& in, PlannedTrajectory& out) {
  out.robot_id = in.robot_id();
  out.seq = in.seq();
  out.stamp = in.stamp_ns();
  out.start_time = in.start_time_ns();
  out.formation_id = in.formation_id();
  out.pieces.resize(in.durations().size());
  for (std::size_t i = 0; i < in.durations().size(); ++i) {
    out.pieces[i].duration = in.durations()[i];
    const double* c = in.coefficients().data() + i * msg::COEFFICIENTS_PER_PIECE;
    for (int d = 0; d < 2; ++d) {
      for (int k = 0; k < 6; ++k) out.pieces[i].coefficients(d, k) = c[d * 6 + k];
    }
  }
}

// -------------------------------------------------------------------------------- robot state

void to_msg(const RobotState& in, msg::RobotState& out) {
  out.robot_id(in.robot_id);
  out.seq(in.seq);
  out.stamp_ns(in.stamp);
  out.pose(to_msg_pose(in.pose));
  out.speed(in.speed);
  out.acceleration(in.acceleration);
  out.steering(in.steering);
}

std::optional<Rejection> check(const msg::RobotState& in, const RobotRoster& roster) {
  Rules rules(roster);
  rules.known_robot(in.robot_id(), "robot_id");
  rules.finite(in.pose(), "pose");
  rules.finite(in.speed(), "speed");
  rules.finite(in.acceleration(), "acceleration");
  rules.finite(in.steering(), "steering");
  rules.in_range(std::abs(in.steering()) < M_PI_2, "steering", in.steering(), "in (-pi/2, pi/2)");
  return std::move(rules).result();
}

void from_msg(const msg::RobotState& in, RobotState& out) {
  out.robot_id = in.robot_id();
  out.seq = in.seq();
  out.stamp = in.stamp_ns();
  out.pose = to_pose(in.pose());
  out.speed = in.speed();
  out.acceleration = in.acceleration();
  out.steering = in.steering();
}

// ------------------------------------------------------------------------------------- scan

void to_msg(const LaserScan& in, msg::LaserScan& out) {
  out.robot_id(in.robot_id);
  out.seq(in.seq);
  out.stamp_ns(in.stamp);
  out.sensor_pose(to_msg_pose(in.sensor_pose));
  out.angle_min(in.angle_min);
  out.angle_increment(in.angle_increment);
  out.range_min(in.range_min);
  out.range_max(in.range_max);
  out.ranges() = in.ranges;
}

std::optional<Rejection> check(const msg::LaserScan& in, const RobotRoster& roster) {
  Rules rules(roster);
  rules.known_robot(in.robot_id(), "robot_id");
  rules.finite(in.sensor_pose(), "sensor_pose");
  rules.finite(in.angle_min(), "angle_min");
  rules.finite(in.angle_increment(), "angle_increment");
  rules.finite(in.range_min(), "range_min");
  rules.finite(in.range_max(), "range_max");
  rules.in_range(in.angle_increment() > 0.0F, "angle_increment", in.angle_increment(), "> 0");
  rules.in_range(in.range_min() >= 0.0F, "range_min", in.range_min(), ">= 0");
  rules.in_range(in.range_max() > in.range_min(), "range_max", in.range_max(), "> range_min");
  rules.at_most(in.ranges().size(), msg::MAX_SCAN_RAYS, "ranges");
  if (!rules.failed() && in.ranges().empty()) {
    rules.fail(RejectReason::kInconsistentSize, "ranges is empty");
  }
  const double sweep = static_cast<double>(in.angle_increment()) *
                       static_cast<double>(in.ranges().size() > 0 ? in.ranges().size() - 1 : 0);
  rules.in_range(sweep <= 2.0 * M_PI + 1e-6, "angle_increment * (ranges - 1)", sweep, "<= 2 pi");
  for (std::size_t i = 0; i < in.ranges().size() && !rules.failed(); ++i) {
    const float r = in.ranges()[i];
    if (std::isnan(r) || r == -std::numeric_limits<float>::infinity()) {
      rules.fail(RejectReason::kNonFinite, field_name("ranges", i) + " is " + number(r));
    }
    rules.in_range(r >= 0.0F, "ranges", r, ">= 0 (+inf: no return)", i);
  }
  return std::move(rules).result();
}

void from_msg(const msg::LaserScan& in, LaserScan& out) {
  out.robot_id = in.robot_id();
  out.seq = in.seq();
  out.stamp = in.stamp_ns();
  out.sensor_pose = to_pose(in.sensor_pose());
  out.angle_min = in.angle_min();
  out.angle_increment = in.angle_increment();
  out.range_min = in.range_min();
  out.range_max = in.range_max();
  out.ranges = in.ranges();
}

// -------------------------------------------------------------------------------- obstacles

void to_msg(const TrackedObstacles& in, msg::TrackedObstacles& out) {
  out.seq(in.seq);
  out.stamp_ns(in.stamp);
  out.obstacles().resize(in.obstacles.size());
  for (std::size_t i = 0; i < in.obstacles.size(); ++i) {
    msg::TrackedObstacle& o = out.obstacles()[i];
    o.id(in.obstacles[i].id);
    o.position(to_msg_vector(in.obstacles[i].position));
    o.velocity(to_msg_vector(in.obstacles[i].velocity));
    o.radius(in.obstacles[i].radius);
  }
}

std::optional<Rejection> check(const msg::TrackedObstacles& in, const RobotRoster& roster) {
  Rules rules(roster);
  rules.at_most(in.obstacles().size(), TrackedObstacles::kMaxObstacles, "obstacles");
  std::set<std::uint32_t> ids;
  for (std::size_t i = 0; i < in.obstacles().size() && !rules.failed(); ++i) {
    const msg::TrackedObstacle& o = in.obstacles()[i];
    rules.finite(o.position(), "obstacles.position", i);
    rules.finite(o.velocity(), "obstacles.velocity", i);
    rules.finite(o.radius(), "obstacles.radius", i);
    rules.in_range(o.radius() > 0.0, "obstacles.radius", o.radius(), "> 0", i);
    if (!rules.failed() && !ids.insert(o.id()).second) {
      rules.fail(RejectReason::kDuplicateId,
                 field_name("obstacles.id", i) + " = " + std::to_string(o.id()) + " appears twice");
    }
  }
  return std::move(rules).result();
}

void from_msg(const msg::TrackedObstacles& in, TrackedObstacles& out) {
  out.seq = in.seq();
  out.stamp = in.stamp_ns();
  out.obstacles.resize(in.obstacles().size());
  for (std::size_t i = 0; i < in.obstacles().size(); ++i) {
    const msg::TrackedObstacle& o = in.obstacles()[i];
    out.obstacles[i] =
        TrackedObstacle{o.id(), to_eigen(o.position()), to_eigen(o.velocity()), o.radius()};
  }
}

// -------------------------------------------------------------------------------------- map

void to_msg(const OccupancyGrid& in, msg::OccupancyGrid& out) {
  out.map_id(in.map_id);
  out.stamp_ns(in.stamp);
  out.resolution(in.resolution);
  out.origin(to_msg_pose(in.origin));
  out.width(in.width);
  out.height(in.height);
  out.cells() = in.cells;
}

std::optional<Rejection> check(const msg::OccupancyGrid& in, const RobotRoster& roster) {
  Rules rules(roster);
  rules.in_range(in.stamp_ns() >= 0, "stamp_ns", static_cast<double>(in.stamp_ns()), ">= 0");
  rules.finite(in.resolution(), "resolution");
  rules.in_range(in.resolution() > 0.0, "resolution", in.resolution(), "> 0");
  rules.finite(in.origin(), "origin");
  rules.at_most(in.cells().size(), msg::MAX_MAP_CELLS, "cells");
  const std::uint64_t expected = std::uint64_t{in.width()} * in.height();
  if (!rules.failed() && (expected == 0 || in.cells().size() != expected)) {
    rules.fail(RejectReason::kInconsistentSize,
               "cells has " + std::to_string(in.cells().size()) + " values, width x height = " +
                   std::to_string(in.width()) + " x " + std::to_string(in.height()));
  }
  for (std::size_t i = 0; i < in.cells().size() && !rules.failed(); ++i) {
    const std::uint8_t v = in.cells()[i];
    rules.in_range(v <= OccupancyGrid::kOccupied || v == OccupancyGrid::kUnknown, "cells", v,
                   "0..100 or 255 (unknown)", i);
  }
  return std::move(rules).result();
}

void from_msg(const msg::OccupancyGrid& in, OccupancyGrid& out) {
  out.map_id = in.map_id();
  out.stamp = in.stamp_ns();
  out.resolution = in.resolution();
  out.origin = to_pose(in.origin());
  out.width = in.width();
  out.height = in.height();
  out.cells = in.cells();
}

// ----------------------------------------------------------------------------- agent status

void to_msg(const AgentStatus& in, msg::AgentStatus& out) {
  out.robot_id(in.robot_id);
  out.seq(in.seq);
  out.stamp_ns(in.stamp);
  out.mode(static_cast<msg::AgentMode>(in.mode));
  out.faults(in.faults);
  out.formation_id(in.formation_id);
  out.trajectory_seq(in.trajectory_seq);
  out.plan_time_ms(in.plan_time_ms);
  out.iterations(in.iterations);
  out.aeb_active(in.aeb_active);
  out.planning_cycles(in.planning_cycles);
  out.safety_fallbacks(in.safety_fallbacks);
  out.detail(in.detail.substr(0, AgentStatus::kMaxDetailLength));
}

std::optional<Rejection> check(const msg::AgentStatus& in, const RobotRoster& roster) {
  Rules rules(roster);
  rules.known_robot(in.robot_id(), "robot_id");
  const auto mode = static_cast<std::uint32_t>(in.mode());
  if (!rules.failed() && mode >= static_cast<std::uint32_t>(kAgentModeCount)) {
    rules.fail(RejectReason::kInvalidEnum, "mode = " + std::to_string(mode) + " is unknown");
  }
  if (!rules.failed() && (in.faults() & ~kAllAgentFaults) != 0) {
    rules.fail(RejectReason::kInvalidEnum,
               "faults has unknown bits " + std::to_string(in.faults() & ~kAllAgentFaults));
  }
  rules.finite(in.plan_time_ms(), "plan_time_ms");
  rules.in_range(in.plan_time_ms() >= 0.0, "plan_time_ms", in.plan_time_ms(), ">= 0");
  rules.in_range(in.safety_fallbacks() <= in.planning_cycles(), "safety_fallbacks",
                 static_cast<double>(in.safety_fallbacks()), "<= planning_cycles");
  return std::move(rules).result();
}

void from_msg(const msg::AgentStatus& in, AgentStatus& out) {
  out.robot_id = in.robot_id();
  out.seq = in.seq();
  out.stamp = in.stamp_ns();
  out.mode = static_cast<AgentMode>(in.mode());
  out.faults = in.faults();
  out.formation_id = in.formation_id();
  out.trajectory_seq = in.trajectory_seq();
  out.plan_time_ms = in.plan_time_ms();
  out.iterations = in.iterations();
  out.aeb_active = in.aeb_active();
  out.planning_cycles = in.planning_cycles();
  out.safety_fallbacks = in.safety_fallbacks();
  out.detail = in.detail().to_string();
}

}  // namespace react::dds
