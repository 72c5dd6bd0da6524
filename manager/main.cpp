// react_manager: the fleet's formation manager (one per fleet). Reads the robots' states, the
// map and the tracked obstacles over DDS; publishes react/formation.
//   react_manager --scenario FILE [--config FILE] [--state FILE] [--rate HZ] [--start-delay S]
//                 [--log-level L]

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "react/app/process.hpp"
#include "react/app/service.hpp"
#include "react/config/error.hpp"
#include "react/config/scenario.hpp"
#include "react/log/logging.hpp"
#include "react/manager/manager_node.hpp"

int main(int argc, char** argv) {
  react::app::ShutdownSignal shutdown;  // first: every thread inherits the blocked signals
  CLI::App app{"REACT fleet manager: environment-adaptive formations and TCF-R2T assignments"};
  react::app::CommonOptions common;
  react::app::add_common_options(app, common);
  std::filesystem::path scenario_file;
  react::manager::ManagerNodeOptions options;
  app.add_option("--scenario", scenario_file, "scenario: route, speed, robots, formation")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--rate", options.rate_hz, "formation decisions per second")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--start-delay", options.start_delay_s,
                 "seconds from all robots heard to the formation moving")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  std::string state_file;
  app.add_option("--state", state_file,
                 "keep the last formation in FILE and resume it after a restart (default: "
                 "$STATE_DIRECTORY/formation.state when systemd sets STATE_DIRECTORY, else none)")
      ->type_name("FILE");
  bool no_wait = false;
  app.add_flag("--no-wait-for-agents", no_wait,
               "start the formation without waiting for every agent to be ready");
  CLI11_PARSE(app, argc, argv);
  options.wait_for_agents = !no_wait;
  if (state_file.empty()) {
    if (const char* dir = std::getenv("STATE_DIRECTORY"); dir != nullptr && *dir != '\0') {
      const std::string first(dir, std::strcspn(dir, ":"));  // the first of a list
      state_file = first + "/formation.state";
    }
  }
  if (!state_file.empty()) options.state_file = state_file;

  const auto system = react::app::start_process("react_manager", common);
  if (!system) return 2;
  react::config::ScenarioConfig scenario;
  try {
    scenario = react::config::load_scenario(scenario_file);
  } catch (const react::config::ConfigError& e) {
    std::cerr << "react_manager: " << e.what() << "\n";
    return 2;
  }
  try {
    react::dds::Participant participant(react::app::participant_options(*system, "react_manager"));
    react::manager::ManagerNode node(participant, scenario, options);
    spdlog::info("scenario {}: {} robots, domain {}", scenario.name, scenario.robots.size(),
                 participant.domain_id());
    const auto period = std::chrono::nanoseconds(react::from_seconds(1.0 / options.rate_hz));
    auto next = std::chrono::steady_clock::now();
    react::log::RateLimiter waiting_log(2 * react::kNanosecondsPerSecond);
    react::log::RateLimiter error_log(react::kNanosecondsPerSecond);
    // systemd (Type=notify): READY=1 after the first cycle, WATCHDOG=1 while the cycles go on.
    react::app::ServiceNotifier notifier;
    react::app::LoopWatchdog watchdog(notifier, {"formation"}, "scenario " + scenario.name);
    std::uint64_t cycles = 0;
    for (;;) {
      const react::TimeNs now = react::app::system_now();
      const react::manager::ManagerTick tick = node.tick(now);
      const std::uint64_t counts[] = {++cycles};
      watchdog.update(counts, std::chrono::steady_clock::now());
      if (!tick.waiting_for.empty() && waiting_log.allow(now)) {
        spdlog::info("waiting for {}", tick.waiting_for);
      }
      if (tick.error && error_log.allow(now)) spdlog::error("{}", tick.error->message);
      next += period;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          next - std::chrono::steady_clock::now());
      if (shutdown.wait(std::max(left, std::chrono::milliseconds(0)))) break;
    }
    spdlog::info("signal {}: shutting down", shutdown.signal());
    notifier.stopping();
  } catch (const std::exception& e) {
    std::cerr << "react_manager: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
