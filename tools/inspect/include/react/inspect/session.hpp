#pragma once

#include <iosfwd>
#include <optional>
#include <string_view>

#include "react/app/process.hpp"
#include "react/dds/participant.hpp"
#include "react/dds/validation.hpp"

// What react_inspect takes from its configuration: the participant to create and the robots
// whose samples are valid.
namespace react::inspect {

struct Session {
  dds::ParticipantOptions participant;
  // The fleet's robot ids when react.yaml was loaded (samples of other robots are rejected, as
  // the fleet's processes would), else any.
  dds::RobotRoster roster = dds::RobotRoster::any();
  bool from_config = false;  // false: Fast DDS defaults, no fleet
};

// Sends spdlog's and Fast DDS's log output to stderr: stdout carries only results (JSON lines
// a script parses). Call first in main(), before anything logs.
void log_to_stderr();

// Configures logging and loads react.yaml as every process does (react::app::start_process).
// A debugging tool must work anywhere, so when the file is only the default one
// (`config_given` false) and does not exist, it notes that on `err` and goes on with Fast DDS
// defaults and any robot id. `domain` overrides the configured domain id. On an error (printed
// to stderr) returns nothing: exit code 2.
std::optional<Session> open_session(std::string_view process, const app::CommonOptions& common,
                                    bool config_given, std::optional<int> domain,
                                    std::ostream& err);

}  // namespace react::inspect
