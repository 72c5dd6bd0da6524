#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>

#include "react/core/ids.hpp"
#include "react/dds/participant.hpp"
#include "react/dds/subscriber.hpp"
#include "react/dds/validation.hpp"

// The three commands of react_inspect. Each returns the process exit code. They print results
// on `out` (stdout: parseable, nothing else goes there) and notes and statistics on `err`.
namespace react::inspect {

enum ExitCode : int { kExitOk = 0, kExitFailure = 1, kExitUsage = 2 };

// Waits up to `timeout` for a request to stop (react_inspect: SIGINT or SIGTERM); true once
// one arrived. It may return false before `timeout` has passed.
using StopRequested = std::function<bool(std::chrono::milliseconds timeout)>;

struct ListOptions {
  std::chrono::milliseconds duration{2000};  // how long to listen to discovery
};

struct EchoOptions {
  std::string topic;                   // a react topic name, e.g. "react/robot_state"
  std::optional<std::uint64_t> count;  // stop after this many printed samples
  std::optional<RobotId> key;          // only samples of this robot (keyed topics)
  bool json = false;                   // one JSON object per line instead of text
  dds::RobotRoster roster = dds::RobotRoster::any();  // samples of other robots are rejected
};

struct HzOptions {
  std::string topic;
  std::chrono::milliseconds window{1000};
  std::optional<std::chrono::milliseconds> duration;  // unset: until stopped
  dds::RobotRoster roster = dds::RobotRoster::any();
};

// Why `topic` cannot be echoed or measured (unknown name, or `with_key` on an unkeyed topic),
// or nothing if it can.
std::optional<std::string> check_topic(std::string_view topic, bool with_key);

// Discovers the DDS graph for `options.duration` (or until stopped) with a participant of its
// own, configured like `participant`, from its discovery events, and prints every topic.
// Throws dds::DdsError if the participant cannot be created.
int run_list(const dds::ParticipantOptions& participant, const ListOptions& options,
             const StopRequested& stop, std::ostream& out, std::ostream& err);

// Prints every accepted sample of one topic, one per line, until `count` or stopped; then the
// subscriber's statistics (rejections per reason) on `err`. `options.topic` must pass
// check_topic. Throws dds::DdsError if the subscriber cannot be created.
int run_echo(dds::Participant& participant, const EchoOptions& options, const StopRequested& stop,
             std::ostream& out, std::ostream& err);

// Prints arrival rates and periods of one topic every window, per robot and overall, until
// `duration` or stopped; then the statistics on `err`.
int run_hz(dds::Participant& participant, const HzOptions& options, const StopRequested& stop,
           std::ostream& out, std::ostream& err);

// "react/robot_state: 12 accepted, 3 printed, 2 rejected (unknown robot id: 2)". `printed`
// is for echo; `dropped` counts lines discarded because the output could not keep up.
std::string format_statistics(std::string_view topic, const dds::SubscriberStatistics& stats,
                              std::optional<std::uint64_t> printed, std::uint64_t dropped);

}  // namespace react::inspect
