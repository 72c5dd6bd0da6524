// react_agent: one robot's agent (a systemd service on the robot, or one process per robot in
// simulation). Plans at 20 Hz, tracks at 50 Hz and drives the robot's CiA 402 drives on its CAN
// bus (fleet.yaml: SocketCAN on the robot, the user-space bus in simulation).
//   react_agent --robot-id N [--config FILE] [--can-log FILE] [--log-level L]

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "react/agent/agent_node.hpp"
#include "react/app/process.hpp"
#include "react/app/service.hpp"
#include "react/can/config.hpp"
#include "react/canopen/fleet_options.hpp"
#include "react/config/planner_options.hpp"
#include "react/config/vehicle_options.hpp"
#include "react/log/logging.hpp"

int main(int argc, char** argv) {
  react::app::ShutdownSignal shutdown;  // first: every thread inherits the blocked signals
  CLI::App app{"REACT fleet robot agent: JSTP planning, tracking, AEB and CiA 402 drives"};
  react::app::CommonOptions common;
  react::app::add_common_options(app, common);
  unsigned robot_id = 0;
  std::string can_log;
  app.add_option("--robot-id", robot_id, "this robot's id in fleet.yaml")->required();
  app.add_option("--can-log", can_log, "append every CAN frame to FILE (candump -l format)");
  CLI11_PARSE(app, argc, argv);

  const std::string name = "react_agent/" + std::to_string(robot_id);
  const auto system = react::app::start_process(name, common);
  if (!system) return 2;
  const react::config::RobotConfig* robot = nullptr;
  std::vector<react::RobotId> fleet;
  for (const auto& r : system->fleet.robots) {
    fleet.push_back(r.id);
    if (r.id == robot_id) robot = &r;
  }
  if (robot == nullptr) {
    std::cerr << name << ": --robot-id " << robot_id << " is not in " << system->fleet.source
              << "\n";
    return 2;
  }

  react::agent::AgentNodeOptions options;
  options.robot_id = robot->id;
  options.roster = react::dds::RobotRoster(fleet);
  options.planner =
      react::config::robot_planner_options(system->planner, system->vehicle, robot->id);
  options.planner_rate_hz = system->planner.rate_hz;
  options.publication = react::config::plan_publication_options(system->planner);
  options.vehicle = react::config::vehicle_options(system->vehicle);
  options.bus = react::can::bus_options(robot->can, can_log);
  options.driver = react::canopen::driver_options(*robot);
  try {
    react::dds::Participant participant(react::app::participant_options(*system, name));
    react::agent::AgentNode node(participant, options);
    node.start();
    spdlog::info("{} on {} bus {}, domain {}", robot->name, to_string(options.bus.kind),
                 options.bus.interface, participant.domain_id());
    // systemd (Type=notify): READY=1 once both loops run, WATCHDOG=1 while both keep running.
    react::app::ServiceNotifier notifier;
    react::app::LoopWatchdog watchdog(notifier, {"planning", "control"},
                                      robot->name + " on bus " + options.bus.interface);
    react::log::RateLimiter stall_log(react::kNanosecondsPerSecond);
    while (!shutdown.wait(watchdog.period(std::chrono::milliseconds(500)))) {
      const react::agent::AgentCounters c = node.counters();
      const std::uint64_t cycles[] = {c.planning_wakeups, c.control_cycles};
      const std::string_view stalled = watchdog.update(cycles, std::chrono::steady_clock::now());
      if (!stalled.empty() && stall_log.allow(react::app::system_now())) {
        spdlog::error("the {} loop has stalled: no watchdog ping", stalled);
      }
    }
    spdlog::info("signal {}: stopping", shutdown.signal());
    notifier.stopping();
    node.stop();
    const react::agent::AgentCounters c = node.counters();
    spdlog::info(
        "{} planning cycles ({} late, {} safety fallbacks), {} control cycles ({} late), "
        "{} AEB engagements, {} formations ({} refused), {} plans sent, {} stop plans",
        c.planning_cycles, c.planning_deadline_misses, c.safety_fallbacks, c.control_cycles,
        c.control_overruns, c.aeb_engagements, c.formations, c.formations_refused, c.plans_sent,
        c.stop_plans);
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
