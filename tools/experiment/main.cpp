// react_experiment: the in-process harness (simulated time, no DDS), for one scenario.
//   react_experiment run SCENARIO [--json] [--render DIR] [--max-duration S] [--config FILE]
//                    [--log-level L] [--start-sigma M] [--heading-sigma RAD] [--seed N]

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "react/app/process.hpp"
#include "react/config/error.hpp"
#include "react/experiment/experiment.hpp"
#include "react/render/render.hpp"
#include "react/sim/run_summary.hpp"

int main(int argc, char** argv) {
  CLI::App app{"REACT fleet in-process experiments: a scenario in simulated time, no DDS"};
  react::app::CommonOptions common;
  react::app::add_common_options(app, common);
  app.require_subcommand(1);
  app.fallthrough();  // the common options may follow the subcommand
  std::filesystem::path scenario_file;
  bool json = false;
  double max_duration = 0.0;
  CLI::App* run = app.add_subcommand("run", "run one scenario and print its metrics");
  run->add_option("SCENARIO", scenario_file, "scenario file (config/scenarios/NAME.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--max-duration", max_duration, "stop after this many simulated seconds")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--json", json, "print JSON instead of the table");
  react::experiment::StartPerturbation perturbation;
  run->add_option("--start-sigma", perturbation.position_sigma_m,
                  "Monte Carlo: move each robot's start by normal offsets of this sigma [m] in x "
                  "and y (default 0: as in the scenario)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--heading-sigma", perturbation.heading_sigma_rad,
                  "Monte Carlo: turn each robot's start heading by a normal offset of this sigma "
                  "[rad] (default 0)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--seed", perturbation.seed,
                  "the perturbation's random seed (default 0; the same seed, the same run)");
  std::filesystem::path render_dir;
  run->add_option("--render", render_dir,
                  "write DIR/demo.mp4 (top-down video), DIR/demo.png (snapshots) and "
                  "DIR/formation_error.png");
  CLI11_PARSE(app, argc, argv);

  react::experiment::ExperimentOptions options;
  options.max_duration_s = max_duration;
  options.record = !render_dir.empty();
  const auto system = react::app::start_process("react_experiment", common);
  if (!system) return 2;
  options.planner = system->planner;
  options.vehicle = system->vehicle;
  react::config::ScenarioConfig scenario;
  try {
    scenario = react::config::load_scenario(scenario_file);
  } catch (const react::config::ConfigError& e) {
    std::cerr << "react_experiment: " << e.what() << "\n";
    return 2;
  }
  const auto perturbed = react::experiment::perturb_starts(scenario, perturbation);
  if (!perturbed.ok()) {
    std::cerr << "react_experiment: " << perturbed.error().message << "\n";
    return 2;
  }
  const auto result = react::experiment::run_experiment(*perturbed, options);
  if (!result.ok()) {
    std::cerr << "react_experiment: " << scenario.name << ": " << result.error().message << "\n";
    return 1;
  }
  if (!render_dir.empty()) {
    auto written = react::render::render_run(*result->record, render_dir);
    if (!written.ok()) {
      std::cerr << "react_experiment: --render: " << written.error().message << "\n";
      return 1;
    }
    for (const auto& file : *written)
      std::cerr << "react_experiment: wrote " << file.string() << "\n";
  }
  if (json) {
    std::cout << react::sim::to_json(*result) << "\n";
  } else {
    std::cout << react::sim::to_text(*result, scenario.name);
  }
  return 0;
}
