// react_sim_bridge: the hardware and the world of one scenario (virtual CiA 402 drives on each
// robot's CAN bus, bicycle bodies, motion-capture poses, LiDAR, scripted obstacles, the map) and
// its ground-truth metrics. Ends when the run does and prints the metrics.
//   react_sim_bridge --scenario FILE [--config FILE] [--output DIR] [--render DIR] [--json]
//                    [--max-duration S] [--log-level L] [--print-robots]

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <fstream>
#include <iostream>

#include "react/app/process.hpp"
#include "react/app/service.hpp"
#include "react/config/error.hpp"
#include "react/config/scenario.hpp"
#include "react/config/vehicle_options.hpp"
#include "react/render/render.hpp"
#include "react/sim/sim_bridge.hpp"

namespace {

// DIR/metrics.json and DIR/formation_error.csv (time, f_e). False (logged) if a file fails.
bool write_outputs(const std::filesystem::path& dir, const react::sim::RunSummary& summary,
                   const react::render::RunRecord& record) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    spdlog::error("--output {}: {}", dir.string(), ec.message());
    return false;
  }
  std::ofstream metrics(dir / "metrics.json");
  metrics << react::sim::to_json(summary) << "\n";
  std::ofstream series(dir / "formation_error.csv");
  series << "time_s,formation_error\n";
  for (const auto& sample : record.formation_error) {
    series << sample.time_s << "," << sample.value << "\n";
  }
  if (!metrics || !series) {
    spdlog::error("--output {}: cannot write metrics.json or formation_error.csv", dir.string());
    return false;
  }
  spdlog::info("wrote {}/metrics.json and formation_error.csv", dir.string());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  react::app::ShutdownSignal shutdown;  // first: every thread inherits the blocked signals
  CLI::App app{"REACT fleet simulator bridge: drives, bodies, sensors and ground truth"};
  react::app::CommonOptions common;
  react::app::add_common_options(app, common);
  std::filesystem::path scenario_file;
  std::filesystem::path output_dir;
  std::filesystem::path render_dir;
  bool json = false;
  react::sim::SimBridgeOptions options;
  app.add_option("--scenario", scenario_file, "scenario (config/scenarios/NAME.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--output", output_dir, "write DIR/metrics.json and DIR/formation_error.csv");
  app.add_option("--render", render_dir,
                 "write DIR/demo.mp4, DIR/demo.png and DIR/formation_error.png");
  app.add_flag("--json", json, "print the metrics as JSON instead of the table");
  app.add_option("--start-timeout", options.start_timeout_s,
                 "give up when no formation has started the run after this many seconds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--max-duration", options.max_duration_s,
                 "end the run after this many seconds (0: the scenario's duration)")
      ->check(CLI::NonNegativeNumber);
  bool print_robots = false;
  app.add_flag("--print-robots", print_robots,
               "print the scenario's robot ids (one line, space-separated) and exit");
  CLI11_PARSE(app, argc, argv);

  react::config::ScenarioConfig scenario;
  try {
    scenario = react::config::load_scenario(scenario_file);
  } catch (const react::config::ConfigError& e) {
    std::cerr << "react_sim_bridge: " << e.what() << "\n";
    return 2;
  }
  if (print_robots) {
    for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
      std::cout << (i == 0 ? "" : " ") << scenario.robots[i].id;
    }
    std::cout << "\n";
    return 0;
  }
  const auto system = react::app::start_process("react_sim_bridge", common);
  if (!system) return 2;
  options.record = !output_dir.empty() || !render_dir.empty();
  try {
    react::dds::Participant participant(
        react::app::participant_options(*system, "react_sim_bridge"));
    react::sim::SimBridge bridge(participant, scenario, system->fleet,
                                 react::config::vehicle_options(system->vehicle), options);
    spdlog::info("scenario {}: {} robots, domain {}", scenario.name, scenario.robots.size(),
                 participant.domain_id());
    const auto period =
        std::chrono::nanoseconds(react::from_seconds(1.0 / options.physics_rate_hz));
    auto next = std::chrono::steady_clock::now();
    bool interrupted = false;
    // systemd (Type=notify): READY=1 after the first step, WATCHDOG=1 while the steps go on.
    react::app::ServiceNotifier notifier;
    react::app::LoopWatchdog watchdog(notifier, {"physics"}, "scenario " + scenario.name);
    std::uint64_t steps = 0;
    while (bridge.step(react::app::system_now()) != react::sim::RunPhase::kFinished) {
      const std::uint64_t counts[] = {++steps};
      watchdog.update(counts, std::chrono::steady_clock::now());
      next += period;
      const auto now = std::chrono::steady_clock::now();
      if (now > next + 10 * period) next = now;  // far behind (a stall): do not race to catch up
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(next - now);
      if (shutdown.wait(std::max(left, std::chrono::milliseconds(0)))) {
        interrupted = true;
        spdlog::warn("signal {}: ending the run early", shutdown.signal());
        break;
      }
    }
    notifier.stopping();  // the summary and the outputs (a video) may take longer than WatchdogSec
    const react::sim::RunSummary summary = bridge.summary();
    if (json) {
      std::cout << react::sim::to_json(summary) << std::endl;
    } else {
      std::cout << react::sim::to_text(summary, scenario.name) << std::flush;
    }
    bool written = true;
    if (!output_dir.empty()) written = write_outputs(output_dir, summary, bridge.record());
    if (!render_dir.empty()) {
      const auto files = react::render::render_run(bridge.record(), render_dir);
      if (files.ok()) {
        for (const auto& f : *files) spdlog::info("wrote {}", f.string());
      } else {
        spdlog::error("--render: {}", files.error().message);
        written = false;
      }
    }
    if (interrupted) return 130;
    if (!bridge.started()) return 1;
    return written ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "react_sim_bridge: " << e.what() << "\n";
    return 1;
  }
}
