#pragma once

// Runs a scenario as the real multi-process system (tools/launch/run_simulation.sh, or its
// network-namespace variant) from a test, with a configuration of its own: the repository's
// vehicle.yaml and planner.yaml, a fleet whose user-space CAN buses have names unique to this
// test process, a DDS domain of its own. The run's metrics are read back from metrics.json.

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace react::test {

class ChildProcess;

struct SystemRunOptions {
  std::filesystem::path scenario;       // config/scenarios/NAME.yaml
  std::filesystem::path launcher;       // default tools/launch/run_simulation.sh
  std::filesystem::path dds_profile;    // default config/dds/udp_only.xml
  std::vector<std::string> extra_args;  // passed to the launcher
  // The robots' UDP CAN buses go to this address (fleet.yaml can.udp_address); empty: loopback.
  std::string can_udp_address;
  // react.yaml's dds.security (deploy/security/make_security.sh's directory); empty: off.
  std::filesystem::path security_dir;
};

struct SystemRunResult {
  int exit_code = -1;         // the launcher's (the sim_bridge's); -1: it did not end in time
  std::filesystem::path out;  // its --out directory (logs/, metrics.json, ...)
  std::optional<nlohmann::json> metrics;  // metrics.json, if written and parseable
  std::string logs_tail;                  // the last lines of every log, for failure messages
};

// A run in the background: the constructor writes the configuration into a fresh directory
// under the system temp dir and starts the launcher there; the destructor stops it (SIGTERM,
// which the launcher passes on to its processes) unless wait() saw it end.
class SystemRun {
 public:
  explicit SystemRun(const SystemRunOptions& options);
  ~SystemRun();
  SystemRun(const SystemRun&) = delete;
  SystemRun& operator=(const SystemRun&) = delete;

  // The run's react.yaml (its fleet, DDS profile and planner) and its DDS domain.
  const std::filesystem::path& config_file() const { return config_file_; }
  int domain_id() const;

  // Waits at most `limit` for the sim_bridge to start the run (its log's "run started", the
  // moment the launcher's faults count from); false if the launcher ended or time ran out first.
  bool wait_until_started(std::chrono::seconds limit);
  // Waits at most `limit` for the launcher to end (SIGTERM after that), then reads the results.
  SystemRunResult wait(std::chrono::seconds limit);
  // Ends the run now: SIGTERM, then the results.
  SystemRunResult stop();
  // Both: a launcher that does not end within 20 s of SIGTERM is killed with every process
  // of the run (processes_using its react.yaml), so that none outlives the test.

 private:
  std::optional<int> terminate();  // SIGTERM; the launcher's exit code if it ended
  SystemRunResult finish(std::optional<int> exit_code);

  std::filesystem::path config_file_;
  std::filesystem::path out_;
  std::unique_ptr<ChildProcess> launcher_;
  bool finished_ = false;
};

// How many processes have `file` on their command line (/proc/PID/cmdline): a run's processes
// all have its react.yaml. With `signal` (e.g. SIGKILL) each of them gets it.
int processes_using(const std::filesystem::path& file, int signal = 0);

// Writes the configuration SystemRun runs with into `dir` (which must exist): react.yaml, the
// seven robots' fleet.yaml on user-space buses named `stem`-canN (to `can_udp_address`, empty:
// loopback), planner.yaml, the DDS profile `dds_profile` (empty: config/dds/udp_only.xml),
// DDS Security from `security_dir` (empty: off). Returns the path of react.yaml.
std::filesystem::path write_test_config(const std::filesystem::path& dir, const std::string& stem,
                                        const std::filesystem::path& dds_profile = {},
                                        const std::string& can_udp_address = {},
                                        const std::filesystem::path& security_dir = {});

// A whole run: SystemRun, waiting at most the scenario's duration plus two minutes.
SystemRunResult run_system(const SystemRunOptions& options);

// A metric as a double (null, e.g. an infinite distance, as +infinity).
double metric(const nlohmann::json& metrics, const std::string& key);

}  // namespace react::test
