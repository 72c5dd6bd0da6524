#include "all_topics.hpp"

#include <stdexcept>

#include "samples.hpp"

namespace react::test {
namespace {

dds::RobotRoster peer_roster() {
  // Formations name robots 1..7; keyed topics use kPeerRobots.
  return dds::RobotRoster{1, 2, 3, 4, 5, 6, 7};
}

// The sample samples.hpp makes for the same key and sequence number as `received`.
Formation expected(const Formation& f) { return make_formation(f.id); }
PlannedTrajectory expected(const PlannedTrajectory& t) {
  return make_trajectory(t.robot_id, t.seq);
}
RobotState expected(const RobotState& s) { return make_robot_state(s.robot_id, s.seq); }
LaserScan expected(const LaserScan& s) { return make_scan(s.robot_id, s.seq); }
TrackedObstacles expected(const TrackedObstacles& o) { return make_obstacles(o.seq); }
OccupancyGrid expected(const OccupancyGrid& m) { return make_map(m.stamp); }
AgentStatus expected(const AgentStatus& s) { return make_agent_status(s.robot_id, s.seq); }

}  // namespace

std::vector<TopicNames> every_topic() {
  return []<class... Topic>(std::tuple<Topic...>*) {
    return std::vector<TopicNames>{
        {std::string(Topic::kName), std::string(Topic::kTypeName), Topic::kKeyed}...};
  }(static_cast<dds::AllTopics*>(nullptr));
}

AllTopicsPublisher::AllTopicsPublisher(dds::Participant& participant)
    : formation_(participant, {peer_roster(), {}}),
      trajectory_(participant, {peer_roster(), {}}),
      robot_state_(participant, {peer_roster(), {}}),
      scan_(participant, {peer_roster(), {}}),
      obstacles_(participant, {peer_roster(), {}}),
      map_(participant, {peer_roster(), {}}),
      agent_status_(participant, {peer_roster(), {}}) {}

void AllTopicsPublisher::publish_round(std::uint64_t round) {
  // The samples are valid by construction; a refusal is a bug in the test itself.
  const auto expect_written = [](const std::optional<dds::Rejection>& rejection) {
    if (rejection) throw std::logic_error("test sample refused: " + rejection->detail);
  };
  expect_written(formation_.publish(make_formation(static_cast<std::uint32_t>(round))));
  for (RobotId robot : kPeerRobots) {
    expect_written(trajectory_.publish(make_trajectory(robot, round)));
    expect_written(robot_state_.publish(make_robot_state(robot, round)));
    expect_written(scan_.publish(make_scan(robot, round)));
    expect_written(agent_status_.publish(make_agent_status(robot, round)));
  }
  expect_written(obstacles_.publish(make_obstacles(round)));
  expect_written(map_.publish(make_map(static_cast<TimeNs>(round))));
}

template <class Topic>
typename dds::Subscriber<Topic>::Options AllTopicsVerifier::options_for() {
  typename dds::Subscriber<Topic>::Options options;
  options.roster = peer_roster();
  options.on_sample = [this](const typename Topic::Sample& sample) {
    const bool equal = sample == expected(sample);
    std::lock_guard lock(mutex_);
    if (equal) {
      verified_.insert(std::string(Topic::kName));
    } else {
      mismatches_.push_back(std::string(Topic::kName) + ": sample " +
                            std::to_string(Topic::sequence(sample)) + " of key " +
                            std::to_string(Topic::key(sample)) + " differs from the one sent");
    }
  };
  return options;
}

AllTopicsVerifier::AllTopicsVerifier(dds::Participant& participant)
    : formation_(participant, options_for<dds::FormationTopic>()),
      trajectory_(participant, options_for<dds::TrajectoryTopic>()),
      robot_state_(participant, options_for<dds::RobotStateTopic>()),
      scan_(participant, options_for<dds::ScanTopic>()),
      obstacles_(participant, options_for<dds::ObstaclesTopic>()),
      map_(participant, options_for<dds::MapTopic>()),
      agent_status_(participant, options_for<dds::AgentStatusTopic>()) {}

std::set<std::string> AllTopicsVerifier::verified() const {
  std::lock_guard lock(mutex_);
  return verified_;
}

std::vector<std::string> AllTopicsVerifier::mismatches() const {
  std::lock_guard lock(mutex_);
  return mismatches_;
}

}  // namespace react::test
