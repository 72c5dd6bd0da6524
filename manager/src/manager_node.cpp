#include "react/manager/manager_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <stdexcept>

#include "react/dds/publisher.hpp"
#include "react/dds/sample_file.hpp"
#include "react/dds/subscriber.hpp"

namespace react::manager {

struct ManagerNode::Io {
  Io(dds::Participant& participant, const dds::RobotRoster& roster, TimeNs state_period)
      : states(participant, dds::Subscriber<dds::RobotStateTopic>::Options::for_roster(
                                roster, dds::RobotFilter::with_others_every(0, state_period))),
        agents(participant, dds::Subscriber<dds::AgentStatusTopic>::Options::for_roster(roster)),
        map(participant),
        obstacles(participant),
        formation(participant, {roster, {}}) {}

  dds::Subscriber<dds::RobotStateTopic> states;
  dds::Subscriber<dds::AgentStatusTopic> agents;
  dds::Subscriber<dds::MapTopic> map;
  dds::Subscriber<dds::ObstaclesTopic> obstacles;
  dds::Publisher<dds::FormationTopic> formation;
  std::optional<OccupancyGrid> grid;
  std::uint64_t maps_seen = 0;  // map's accepted count at the last look
};

ManagerNode::ManagerNode(dds::Participant& participant, const config::ScenarioConfig& scenario,
                         const ManagerNodeOptions& options)
    : options_(options), setup_(setup_from_scenario(scenario)), membership_(options.membership) {
  if (!(options.rate_hz > 0.0) || !(options.start_delay_s >= 0.0) ||
      !(options.state_timeout_s > 0.0)) {
    throw std::invalid_argument("manager: rate must be > 0, start delay >= 0, state timeout > 0");
  }
  if (Result<bool> valid = validate(options.membership); !valid.ok()) {
    throw std::invalid_argument("manager: " + valid.error().message);
  }
  if (const auto error = validate(setup_.options)) throw std::invalid_argument(error->message);
  // Each robot's state at most four times per decision: plenty, and the pose source's writer
  // drops the rest (dds::RobotFilter).
  io_ = std::make_unique<Io>(participant, dds::RobotRoster(setup_.robots),
                             from_seconds(0.25 / options.rate_hz));
  if (options.state_file && std::filesystem::exists(*options.state_file)) {
    Result<Formation> saved =
        dds::load_sample<dds::FormationTopic>(*options.state_file, dds::RobotRoster(setup_.robots));
    if (!saved.ok()) {
      throw std::invalid_argument("manager: state file " + saved.error().message +
                                  " (remove it to start afresh)");
    }
    saved_ = std::move(saved).value();
    spdlog::info("state file {}: formation {}", options.state_file->string(), saved_->id);
  }
}

std::uint32_t ManagerNode::followed_formation() const {
  std::uint32_t followed = 0;
  for (RobotId id : setup_.robots) {
    if (const std::optional<AgentStatus> status = io_->agents.latest(id)) {
      followed = std::max(followed, status->formation_id);
    }
  }
  return followed;
}

void ManagerNode::resume(TimeNs now, std::uint32_t followed, ManagerTick& tick) {
  // The file may be one ahead (saved before it went out), never behind.
  if (!saved_ || saved_->id < followed) {
    tick.error = Error{
        "the agents follow formation " + std::to_string(followed) + ", and this manager has " +
        (saved_ ? "formation " + std::to_string(saved_->id) + " in its state file"
                : std::string(options_.state_file ? "no state file yet" : "no --state file")) +
        ": it publishes nothing (a new formation would restart the route); restart the agents "
        "to start afresh"};
    return;
  }
  Result<FormationManager> resumed =
      FormationManager::resume(setup_.options, setup_.route, setup_.speed, setup_.robots, *saved_);
  if (!resumed.ok()) {
    tick.error =
        Error{"state file " + options_.state_file->string() + ": " + resumed.error().message};
    return;
  }
  manager_.emplace(std::move(resumed).value());
  // Who the previous life had left out stays out until its agent reports.
  const std::vector<RobotId>& members = manager_->members();
  for (RobotId id : manager_->robots()) {
    if (!std::binary_search(members.begin(), members.end(), id)) membership_.leave_out(id);
  }
  tick.started = true;
  tick.resumed = true;
  tick.formation_id = saved_->id;
  tick.columns = saved_->columns;
  spdlog::info(
      "resumed formation {} from {}: {} robots in {} columns, the reference at {:.2f} "
      "of {:.2f} m",
      saved_->id, options_.state_file->string(), saved_->slots.size(), saved_->columns,
      manager_->route().arc_length_at(now), manager_->route().length());
  publish(*saved_, tick);
}

void ManagerNode::publish(const Formation& formation, ManagerTick& tick) {
  // Kept first: a crash between the two leaves the file one ahead of the agents, not behind.
  if (options_.state_file) {
    if (Result<bool> kept = dds::save_sample<dds::FormationTopic>(*options_.state_file, formation);
        !kept.ok()) {
      spdlog::error("formation {} not kept, a restarted manager cannot resume it: {}", formation.id,
                    kept.error().message);
    }
  }
  if (const auto refused = io_->formation.publish(formation)) {
    tick.error = Error{"formation " + std::to_string(formation.id) +
                       " refused by the publisher: " + refused->detail};
    return;
  }
  tick.published = true;
}

ManagerNode::~ManagerNode() = default;

ManagerTick ManagerNode::tick(TimeNs now) {
  ManagerTick tick;
  if (!first_tick_) first_tick_ = now;
  // Restarted: the agents follow a formation already (none of its robots' positions needed).
  if (!manager_) {
    if (const std::uint32_t followed = followed_formation(); followed > 0) {
      resume(now, followed, tick);
      return tick;
    }
  }
  // Once started, who is left out (their agent gone or in fault).
  if (manager_) {
    std::map<RobotId, std::optional<AgentStatus>> statuses;
    for (RobotId id : setup_.robots) statuses[id] = io_->agents.latest(id);
    const std::set<RobotId> before = membership_.out();
    tick.left_out = membership_.update(now, statuses);
    for (RobotId id : tick.left_out) {
      if (!before.contains(id)) {
        spdlog::warn("robot {} left out of the formation: its agent is {}", id,
                     statuses[id] && statuses[id]->mode == AgentMode::kFault ? "in fault" : "gone");
      }
    }
    for (RobotId id : before) {
      if (!tick.left_out.contains(id)) spdlog::info("robot {} back in the formation", id);
    }
  }
  // The robots' positions: every robot, and fresh (a robot left out: where it was last seen).
  std::map<RobotId, Eigen::Vector2d> positions;
  std::string missing;
  for (RobotId id : setup_.robots) {
    const std::optional<RobotState> state = io_->states.latest(id);
    if (!state) {
      missing += (missing.empty() ? "" : ", ") + std::string("robot ") + std::to_string(id);
    } else if (now - state->stamp > from_seconds(options_.state_timeout_s) &&
               !tick.left_out.contains(id)) {
      missing +=
          (missing.empty() ? "" : ", ") + std::string("fresh state of robot ") + std::to_string(id);
    } else {
      positions[id] = state->pose.position;
    }
  }
  // The map only when a new one arrived (no copy of the grid every tick).
  if (const std::uint64_t maps = io_->map.statistics().accepted; maps != io_->maps_seen) {
    io_->maps_seen = maps;
    io_->grid = io_->map.latest();
    const std::optional<OccupancyGrid>& grid = io_->grid;
    if (grid)
      spdlog::info("map {} ({} x {} cells at {} m)", grid->map_id, grid->width, grid->height,
                   grid->resolution);
  }
  if (options_.wait_for_map && !io_->grid) {
    missing += (missing.empty() ? "" : ", ") + std::string("the map on react/map");
  }
  if (options_.wait_for_agents && !manager_) {
    for (RobotId id : setup_.robots) {
      const std::optional<AgentStatus> status = io_->agents.latest(id);
      const bool ready =
          status && (status->mode == AgentMode::kIdle || status->mode == AgentMode::kFollowing);
      if (!ready) {
        missing += (missing.empty() ? "" : ", ") + std::string("agent ") + std::to_string(id) +
                   (status ? std::string(" (") + std::string(to_string(status->mode)) + ")" : "");
      }
    }
  }
  if (saved_ && !manager_ &&
      now - *first_tick_ <= from_seconds(options_.membership.agent_timeout_s)) {
    missing += (missing.empty() ? "" : ", ") + std::string("the agents' statuses (to resume ") +
               "formation " + std::to_string(saved_->id) + " if they follow it)";
  }
  if (!missing.empty()) {
    tick.started = manager_.has_value();
    tick.waiting_for = missing;
    return tick;
  }

  if (!manager_) {
    const TimeNs start = now + from_seconds(options_.start_delay_s);
    Result<RouteReference> route = RouteReference::create(setup_.route, setup_.speed, start);
    if (!route.ok()) {
      tick.error = route.error();
      return tick;
    }
    Result<FormationManager> created =
        FormationManager::create(setup_.options, std::move(route).value(), setup_.robots);
    if (!created.ok()) {
      tick.error = created.error();
      return tick;
    }
    manager_.emplace(std::move(created).value());
    spdlog::info("all {} robots heard: the formation reference starts in {} s",
                 setup_.robots.size(), options_.start_delay_s);
    if (saved_) {
      spdlog::info("no agent follows a formation: the state file's formation {} is not resumed",
                   saved_->id);
    }
  }
  tick.started = true;

  const std::optional<TrackedObstacles> obstacles = io_->obstacles.latest();
  Result<ManagerDecision> decision =
      manager_->update(now, positions, io_->grid ? &*io_->grid : nullptr,
                       obstacles ? &*obstacles : nullptr, tick.left_out);
  if (!decision.ok()) {
    tick.error = decision.error();
    return tick;
  }
  tick.formation_id = decision->formation.id;
  tick.columns = decision->formation.columns;
  if (decision->publish) {
    publish(decision->formation, tick);
    if (!tick.published) return tick;
    spdlog::info(
        "formation {}: {} robots in {} columns (narrowest width {:.2f} m, shifted {:.2f} m off "
        "the route), makespan {}, {} column changes{}",
        decision->formation.id, decision->formation.slots.size(), decision->formation.columns,
        decision->min_width, decision->shift, decision->makespan, decision->column_changes,
        decision->reassigned ? " (robots held off their slots: the slots assigned again)"
        : decision->shifted  ? " (a new lateral shift)"
                             : "");
  }
  return tick;
}

}  // namespace react::manager
