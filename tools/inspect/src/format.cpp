#include "react/inspect/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <optional>
#include <sstream>

namespace react::inspect {
namespace {

using json = nlohmann::ordered_json;

json vec(const Eigen::Vector2d& v) { return json::array({v.x(), v.y()}); }

json pose(const Pose2& p) { return {{"position", vec(p.position)}, {"heading", p.heading}}; }

// Text output: fixed three decimals (mm, mrad, ms) is what a person reading a stream needs.
class Line {
 public:
  Line() { out_ << std::fixed << std::setprecision(3); }

  template <class T>
  Line& operator<<(const T& value) {
    out_ << value;
    return *this;
  }
  Line& operator<<(const Eigen::Vector2d& v) {
    out_ << '(' << v.x() << ", " << v.y() << ')';
    return *this;
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

double path_length(const std::vector<Eigen::Vector2d>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

// What to say about a scan's ranges without printing every one of them.
struct RangeSummary {
  std::size_t returns = 0;  // finite ranges; +inf means no return
  std::optional<float> min;
  std::optional<float> max;
};

RangeSummary summarise(const std::vector<float>& ranges) {
  RangeSummary summary;
  for (float r : ranges) {
    if (!std::isfinite(r)) continue;
    ++summary.returns;
    summary.min = summary.min ? std::min(*summary.min, r) : r;
    summary.max = summary.max ? std::max(*summary.max, r) : r;
  }
  return summary;
}

struct CellSummary {
  std::size_t free = 0;
  std::size_t occupied = 0;
  std::size_t unknown = 0;
  std::size_t intermediate = 0;  // 1..99 (and anything invalid a summary should not hide)
};

CellSummary summarise(const std::vector<std::uint8_t>& cells) {
  CellSummary summary;
  for (std::uint8_t c : cells) {
    if (c == 0) {
      ++summary.free;
    } else if (c == OccupancyGrid::kOccupied) {
      ++summary.occupied;
    } else if (c == OccupancyGrid::kUnknown) {
      ++summary.unknown;
    } else {
      ++summary.intermediate;
    }
  }
  return summary;
}

std::size_t seed_waypoints(const Formation& formation) {
  return formation.seed_paths.empty() ? 0 : formation.seed_paths.front().waypoints.size();
}

std::string join(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (const std::string& part : parts) {
    if (!out.empty()) out += separator;
    out += part;
  }
  return out;
}

}  // namespace

std::string dump_line(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string format_stamp(TimeNs stamp) {
  // Unsigned magnitude: negating the most negative int64 would overflow.
  const bool negative = stamp < 0;
  const std::uint64_t magnitude = negative ? std::uint64_t{0} - static_cast<std::uint64_t>(stamp)
                                           : static_cast<std::uint64_t>(stamp);
  const auto per_second = static_cast<std::uint64_t>(kNanosecondsPerSecond);
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%s%llu.%09llu", negative ? "-" : "",
                static_cast<unsigned long long>(magnitude / per_second),
                static_cast<unsigned long long>(magnitude % per_second));
  return buffer;
}

std::vector<std::string> fault_names(std::uint32_t faults) {
  static constexpr std::pair<std::uint32_t, const char*> kNames[] = {
      {kFaultDrive, "drive"},
      {kFaultHeartbeatLost, "heartbeat_lost"},
      {kFaultCanBusOff, "can_bus_off"},
      {kFaultStateStale, "state_stale"},
      {kFaultPlannerFailed, "planner_failed"},
      {kFaultControlOverrun, "control_overrun"},
  };
  std::vector<std::string> names;
  std::uint32_t named = 0;
  for (const auto& [bit, name] : kNames) {
    named |= bit;
    if ((faults & bit) != 0) names.emplace_back(name);
  }
  if (const std::uint32_t rest = faults & ~named; rest != 0) {
    char buffer[16];
    std::snprintf(buffer, sizeof buffer, "0x%x", rest);
    names.emplace_back(buffer);
  }
  return names;
}

// ------------------------------------------------------------------------------------ JSON

json to_json(const Formation& formation) {
  json slots = json::array();
  for (const FormationSlot& slot : formation.slots) {
    slots.push_back({{"robot_id", slot.robot_id}, {"offset", vec(slot.offset)}});
  }
  json reference = {{"size", formation.reference_path.size()},
                    {"length", path_length(formation.reference_path)}};
  if (!formation.reference_path.empty()) {
    reference["first"] = vec(formation.reference_path.front());
    reference["last"] = vec(formation.reference_path.back());
  }
  return {{"id", formation.id},
          {"stamp", formation.stamp},
          {"columns", formation.columns},
          {"slots", std::move(slots)},
          {"reference_path", std::move(reference)},
          {"reference_speed", formation.reference_speed},
          {"reference_time", formation.reference_time},
          {"reference_arc_length", formation.reference_arc_length},
          {"seed_step", formation.seed_step},
          {"seed_paths",
           {{"size", formation.seed_paths.size()}, {"waypoints", seed_waypoints(formation)}}}};
}

json to_json(const PlannedTrajectory& trajectory) {
  json durations = json::array();
  for (const QuinticPiece& piece : trajectory.pieces) durations.push_back(piece.duration);
  json out = {{"robot_id", trajectory.robot_id},
              {"seq", trajectory.seq},
              {"stamp", trajectory.stamp},
              {"start_time", trajectory.start_time},
              {"formation_id", trajectory.formation_id},
              {"pieces",
               {{"size", trajectory.pieces.size()},
                {"durations", std::move(durations)},
                {"total_duration", trajectory.total_duration()}}},
              {"end_time", trajectory.end_time()}};
  // position_at() needs a piece; a validated trajectory has at least one.
  if (!trajectory.pieces.empty()) {
    out["start_position"] = vec(trajectory.position_at(trajectory.start_time));
    out["end_position"] = vec(trajectory.position_at(trajectory.end_time()));
  }
  return out;
}

json to_json(const RobotState& state) {
  return {{"robot_id", state.robot_id}, {"seq", state.seq},
          {"stamp", state.stamp},       {"pose", pose(state.pose)},
          {"speed", state.speed},       {"acceleration", state.acceleration},
          {"steering", state.steering}};
}

json to_json(const LaserScan& scan) {
  const RangeSummary summary = summarise(scan.ranges);
  json ranges = {{"size", scan.ranges.size()}, {"returns", summary.returns}};
  ranges["min"] = summary.min ? json(*summary.min) : json(nullptr);
  ranges["max"] = summary.max ? json(*summary.max) : json(nullptr);
  return {{"robot_id", scan.robot_id},   {"seq", scan.seq},
          {"stamp", scan.stamp},         {"sensor_pose", pose(scan.sensor_pose)},
          {"angle_min", scan.angle_min}, {"angle_increment", scan.angle_increment},
          {"range_min", scan.range_min}, {"range_max", scan.range_max},
          {"ranges", std::move(ranges)}};
}

json to_json(const TrackedObstacles& obstacles) {
  json list = json::array();
  for (const TrackedObstacle& o : obstacles.obstacles) {
    list.push_back({{"id", o.id},
                    {"position", vec(o.position)},
                    {"velocity", vec(o.velocity)},
                    {"radius", o.radius}});
  }
  return {{"seq", obstacles.seq}, {"stamp", obstacles.stamp}, {"obstacles", std::move(list)}};
}

json to_json(const OccupancyGrid& map) {
  const CellSummary cells = summarise(map.cells);
  return {{"map_id", map.map_id},
          {"stamp", map.stamp},
          {"resolution", map.resolution},
          {"origin", pose(map.origin)},
          {"width", map.width},
          {"height", map.height},
          {"cells",
           {{"size", map.cells.size()},
            {"free", cells.free},
            {"occupied", cells.occupied},
            {"unknown", cells.unknown},
            {"intermediate", cells.intermediate}}}};
}

json to_json(const AgentStatus& status) {
  return {{"robot_id", status.robot_id},
          {"seq", status.seq},
          {"stamp", status.stamp},
          {"mode", std::string(to_string(status.mode))},
          {"faults", status.faults},
          {"fault_names", fault_names(status.faults)},
          {"formation_id", status.formation_id},
          {"trajectory_seq", status.trajectory_seq},
          {"plan_time_ms", status.plan_time_ms},
          {"iterations", status.iterations},
          {"aeb_active", status.aeb_active},
          {"planning_cycles", status.planning_cycles},
          {"safety_fallbacks", status.safety_fallbacks},
          {"detail", status.detail}};
}

// ------------------------------------------------------------------------------------ text

std::string to_text(const Formation& formation) {
  Line line;
  line << "formation " << formation.id << " stamp " << format_stamp(formation.stamp) << " columns "
       << formation.columns << " slots " << formation.slots.size() << " [";
  for (std::size_t i = 0; i < formation.slots.size(); ++i) {
    const FormationSlot& slot = formation.slots[i];
    line << (i == 0 ? "" : " ") << slot.robot_id << ' ' << slot.offset;
  }
  line << "] reference " << formation.reference_path.size() << " points "
       << path_length(formation.reference_path) << " m speed " << formation.reference_speed
       << " m/s arc " << formation.reference_arc_length << " m at "
       << format_stamp(formation.reference_time) << " seed paths " << formation.seed_paths.size()
       << " x " << seed_waypoints(formation) << " step " << formation.seed_step << " s";
  return line.str();
}

std::string to_text(const PlannedTrajectory& trajectory) {
  Line line;
  line << "robot " << trajectory.robot_id << " seq " << trajectory.seq << " stamp "
       << format_stamp(trajectory.stamp) << " formation " << trajectory.formation_id << " start "
       << format_stamp(trajectory.start_time) << " pieces " << trajectory.pieces.size() << " [";
  for (std::size_t i = 0; i < trajectory.pieces.size(); ++i) {
    line << (i == 0 ? "" : " ") << trajectory.pieces[i].duration;
  }
  line << "] total " << trajectory.total_duration() << " s";
  if (!trajectory.pieces.empty()) {
    line << " from " << trajectory.position_at(trajectory.start_time) << " to "
         << trajectory.position_at(trajectory.end_time());
  }
  return line.str();
}

std::string to_text(const RobotState& state) {
  Line line;
  line << "robot " << state.robot_id << " seq " << state.seq << " stamp "
       << format_stamp(state.stamp) << " position " << state.pose.position << " heading "
       << state.pose.heading << " speed " << state.speed << " acceleration " << state.acceleration
       << " steering " << state.steering;
  return line.str();
}

std::string to_text(const LaserScan& scan) {
  const RangeSummary summary = summarise(scan.ranges);
  Line line;
  line << "robot " << scan.robot_id << " seq " << scan.seq << " stamp " << format_stamp(scan.stamp)
       << " sensor " << scan.sensor_pose.position << " heading " << scan.sensor_pose.heading
       << " angles " << scan.angle_min << " + " << scan.ranges.size() << " x "
       << scan.angle_increment << " limits [" << scan.range_min << ", " << scan.range_max
       << "] ranges " << scan.ranges.size() << " returns " << summary.returns;
  if (summary.min) line << " min " << *summary.min << " max " << *summary.max;
  return line.str();
}

std::string to_text(const TrackedObstacles& obstacles) {
  Line line;
  line << "seq " << obstacles.seq << " stamp " << format_stamp(obstacles.stamp) << " obstacles "
       << obstacles.obstacles.size();
  for (const TrackedObstacle& o : obstacles.obstacles) {
    line << " #" << o.id << ' ' << o.position << " v " << o.velocity << " r " << o.radius;
  }
  return line.str();
}

std::string to_text(const OccupancyGrid& map) {
  const CellSummary cells = summarise(map.cells);
  Line line;
  line << "map " << map.map_id << " stamp " << format_stamp(map.stamp) << ' ' << map.width << " x "
       << map.height << " cells of " << map.resolution << " m origin " << map.origin.position
       << " heading " << map.origin.heading << " free " << cells.free << " occupied "
       << cells.occupied << " unknown " << cells.unknown << " intermediate " << cells.intermediate;
  return line.str();
}

std::string to_text(const AgentStatus& status) {
  const std::vector<std::string> faults = fault_names(status.faults);
  Line line;
  line << "robot " << status.robot_id << " seq " << status.seq << " stamp "
       << format_stamp(status.stamp) << " mode " << to_string(status.mode) << " faults "
       << (faults.empty() ? std::string("none") : join(faults, ",")) << " formation "
       << status.formation_id << " trajectory " << status.trajectory_seq << " plan "
       << status.plan_time_ms << " ms iterations " << status.iterations << " aeb "
       << (status.aeb_active ? "on" : "off") << " fallbacks " << status.safety_fallbacks << "/"
       << status.planning_cycles;
  // Quoted and escaped as a JSON string: free text must not break the one-line-per-sample rule.
  if (!status.detail.empty()) {
    line << " detail " << dump_line(json(status.detail));
  }
  return line.str();
}

}  // namespace react::inspect
