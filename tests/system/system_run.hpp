#pragma once

// Runs a scenario as the real multi-process system (tools/launch/run_simulation.sh, or its
// network-namespace variant) from a test, with a configuration of its own: the repository's
// vehicle.yaml and planner.yaml, a fleet whose user-space CAN buses have names unique to this
// test process, a DDS domain of its own. The run's metrics are read back from metrics.json.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace react::test {

struct SystemRunOptions {
  std::filesystem::path scenario;       // config/scenarios/NAME.yaml
  std::filesystem::path launcher;       // default tools/launch/run_simulation.sh
  std::filesystem::path dds_profile;    // default config/dds/udp_only.xml
  std::vector<std::string> extra_args;  // passed to the launcher
  // The robots' UDP CAN buses go to this address (fleet.yaml can.udp_address); empty: loopback.
  std::string can_udp_address;
};

struct SystemRunResult {
  int exit_code = -1;         // the launcher's (the sim_bridge's); -1: it did not end in time
  std::filesystem::path out;  // its --out directory (logs/, metrics.json, ...)
  std::optional<nlohmann::json> metrics;  // metrics.json, if written and parseable
  std::string logs_tail;                  // the last lines of every log, for failure messages
};

// Writes the configuration into a fresh directory under the system temp dir and runs the
// launcher there, waiting at most the scenario's duration plus two minutes.
SystemRunResult run_system(const SystemRunOptions& options);

// A metric as a double (null, e.g. an infinite distance, as +infinity).
double metric(const nlohmann::json& metrics, const std::string& key);

}  // namespace react::test
