// react_experiment: the in-process harness (simulated time, no DDS), for one scenario.
//   react_experiment run SCENARIO [--json] [--config-dir DIR] [--max-duration S]

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "react/config/error.hpp"
#include "react/core/version.hpp"
#include "react/experiment/experiment.hpp"

int main(int argc, char** argv) {
  CLI::App app{"REACT fleet in-process experiments: a scenario in simulated time, no DDS"};
  app.set_version_flag("--version", std::string(react::kVersion));
  app.require_subcommand(1);
  std::filesystem::path scenario_file;
  std::filesystem::path config_dir = "config";
  bool json = false;
  double max_duration = 0.0;
  CLI::App* run = app.add_subcommand("run", "run one scenario and print its metrics");
  run->add_option("SCENARIO", scenario_file, "scenario file (config/scenarios/NAME.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--config-dir", config_dir, "where planner.yaml and vehicle.yaml are")
      ->check(CLI::ExistingDirectory);
  run->add_option("--max-duration", max_duration, "stop after this many simulated seconds")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--json", json, "print JSON instead of the table");
  CLI11_PARSE(app, argc, argv);

  react::experiment::ExperimentOptions options;
  options.max_duration_s = max_duration;
  react::config::ScenarioConfig scenario;
  try {
    options.planner = react::config::load_planner(config_dir / "planner.yaml");
    options.vehicle = react::config::load_vehicle(config_dir / "vehicle.yaml");
    scenario = react::config::load_scenario(scenario_file);
  } catch (const react::config::ConfigError& e) {
    std::cerr << "react_experiment: " << e.what() << "\n";
    return 2;
  }
  const auto result = react::experiment::run_experiment(scenario, options);
  if (!result.ok()) {
    std::cerr << "react_experiment: " << scenario.name << ": " << result.error().message << "\n";
    return 1;
  }
  if (json) {
    std::cout << react::experiment::to_json(*result) << "\n";
    return 0;
  }
  const auto& r = *result;
  std::cout << std::fixed << std::setprecision(3) << "scenario " << scenario.name << " ("
            << r.simulated_s << " s simulated)\n"
            << "  formation error f_e    max " << r.max_formation_error << "  mean "
            << r.mean_formation_error << "\n"
            << "  min robot distance     " << r.min_robot_distance << " m\n"
            << "  min obstacle clearance " << r.min_obstacle_clearance << " m\n"
            << "  collisions             " << r.collisions << "\n"
            << "  goal reached           " << (r.goal_reached ? "yes" : "no") << " at "
            << r.time_to_goal_s << " s\n"
            << "  formation changes      " << r.formation_changes << " (assignment conflicts "
            << r.assignment_conflicts << ")\n"
            << "  AEB triggers           " << r.aeb_triggers << "\n"
            << "  safety fallbacks       " << r.safety_fallbacks << " of " << r.planning_cycles
            << " plans\n"
            << "  plan time              median " << r.plan_ms.median << " ms  p99 "
            << r.plan_ms.p99 << " ms\n";
  return 0;
}
