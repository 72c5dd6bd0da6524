// react_experiment: the in-process harness (simulated time, no DDS).
//   react_experiment run SCENARIO | --generated FAMILY --seed K [--robots N] [--json]
//                    [--render DIR] [--max-duration S] [--start-sigma M] [--heading-sigma RAD]
//                    [--seed N]
//   react_experiment montecarlo [--runs N] [--seed S] [--family NAME] [--robots N|MIN..MAX]
//                    [--threads T] [--json]
//   (each with --config FILE, --log-level L)

#include <CLI/CLI.hpp>
#include <charconv>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "react/app/process.hpp"
#include "react/config/error.hpp"
#include "react/experiment/experiment.hpp"
#include "react/experiment/generator.hpp"
#include "react/experiment/montecarlo.hpp"
#include "react/render/render.hpp"
#include "react/sim/run_summary.hpp"

namespace {

using react::experiment::FleetSize;

// "N" or "MIN..MAX" (the numbers' range is validate(FleetSize)'s to check).
std::optional<FleetSize> parse_fleet(const std::string& text) {
  const auto number = [](std::string_view s) -> std::optional<int> {
    int v = 0;
    const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (error != std::errc{} || end != s.data() + s.size()) return std::nullopt;
    return v;
  };
  const std::size_t dots = text.find("..");
  const auto lo = number(std::string_view(text).substr(0, dots));
  const auto hi = dots == std::string::npos ? lo : number(std::string_view(text).substr(dots + 2));
  if (!lo || !hi) return std::nullopt;
  return FleetSize{*lo, *hi};
}

int print_run(const react::experiment::ExperimentResult& result, const std::string& name, bool json,
              const std::filesystem::path& render_dir) {
  if (!render_dir.empty()) {
    auto written = react::render::render_run(*result.record, render_dir);
    if (!written.ok()) {
      std::cerr << "react_experiment: --render: " << written.error().message << "\n";
      return 1;
    }
    for (const auto& file : *written)
      std::cerr << "react_experiment: wrote " << file.string() << "\n";
  }
  std::cout << (json ? react::sim::to_json(result) + "\n" : react::sim::to_text(result, name));
  for (const auto& stuck : result.stuck_robots) {
    std::cerr << "react_experiment: robot " << stuck.robot << " stuck " << stuck.distance
              << " m from its slot at " << stuck.t_s << " s ("
              << react::experiment::stall_summary(stuck) << ")\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"REACT fleet in-process experiments: scenarios in simulated time, no DDS"};
  react::app::CommonOptions common;
  react::app::add_common_options(app, common);
  app.require_subcommand(1);
  app.fallthrough();  // the common options may follow the subcommand
  const std::string families = react::experiment::family_names();

  // run
  std::filesystem::path scenario_file;
  std::string generated;
  std::string fleet_text = "3..15";
  bool json = false;
  double max_duration = 0.0;
  CLI::App* run = app.add_subcommand("run", "run one scenario and print its metrics");
  CLI::Option* scenario_option =
      run->add_option("SCENARIO", scenario_file, "scenario file (config/scenarios/NAME.yaml)")
          ->check(CLI::ExistingFile);
  run->add_option("--generated", generated,
                  "a generated scene of this family instead of a file (" + families +
                      "), with --seed (as montecarlo prints for a failing run)")
      ->excludes(scenario_option);
  run->add_option("--robots", fleet_text,
                  "generated scenes: robots, N or MIN..MAX drawn from the seed (default 3..15)");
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
                  "the perturbation's random seed, or the generated scene's (default 0; the same "
                  "seed, the same run)");
  std::filesystem::path render_dir;
  run->add_option("--render", render_dir,
                  "write DIR/demo.mp4 (top-down video), DIR/demo.png (snapshots) and "
                  "DIR/formation_error.png");

  // montecarlo
  react::experiment::MonteCarloOptions mc;
  std::string family_text;
  std::string mc_fleet_text = "3..15";
  bool mc_json = false;
  CLI::App* montecarlo = app.add_subcommand(
      "montecarlo", "run generated scenes in parallel; print the batch's table and failing seeds");
  montecarlo->add_option("--runs", mc.runs, "runs (default 30)")->check(CLI::PositiveNumber);
  montecarlo->add_option("--seed", mc.seed, "the batch's seed (default 1)");
  montecarlo->add_option("--family", family_text,
                         "only this family (" + families + "; default all, in turn)");
  montecarlo->add_option("--robots", mc_fleet_text,
                         "robots per scene: N or MIN..MAX, drawn per run (default 3..15)");
  montecarlo->add_option("--threads", mc.threads, "workers (default 0: one per core)")
      ->check(CLI::NonNegativeNumber);
  montecarlo
      ->add_option("--moving-tolerance", mc.moving_tolerance_m,
                   "a run fails when a robot comes closer to a moving obstacle than "
                   "d_thr_obs less this [m] (default 0.10)")
      ->check(CLI::NonNegativeNumber);
  montecarlo->add_flag("--json", mc_json, "print JSON instead of the table");
  CLI11_PARSE(app, argc, argv);

  const auto system = react::app::start_process("react_experiment", common);
  if (!system) return 2;
  react::experiment::ExperimentOptions options;
  options.planner = system->planner;
  options.vehicle = system->vehicle;

  if (montecarlo->parsed()) {
    if (!family_text.empty()) {
      mc.family = react::experiment::family_named(family_text);
      if (!mc.family) {
        std::cerr << "react_experiment: --family " << family_text << ": not one of " << families
                  << "\n";
        return 2;
      }
    }
    const auto fleet = parse_fleet(mc_fleet_text);
    if (!fleet) {
      std::cerr << "react_experiment: --robots " << mc_fleet_text << ": want N or MIN..MAX\n";
      return 2;
    }
    mc.fleet = *fleet;
    mc.experiment = options;
    const auto batch = react::experiment::run_montecarlo(
        mc, [](const react::experiment::MonteCarloRun& r, int done, int total) {
          std::cerr << "react_experiment: [" << done << "/" << total << "] "
                    << react::experiment::name_of(r.family) << " seed " << r.seed << " ("
                    << r.robots << " robots): " << (r.failed() ? "FAILED" : "ok");
          for (const std::string& why : r.failures) std::cerr << "; " << why;
          std::cerr << "\n";
        });
    if (!batch.ok()) {
      std::cerr << "react_experiment: " << batch.error().message << "\n";
      return 2;
    }
    std::cout << (mc_json ? react::experiment::to_json(*batch) + "\n"
                          : react::experiment::to_text(*batch));
    return 0;
  }

  options.max_duration_s = max_duration;
  options.record = !render_dir.empty();
  react::config::ScenarioConfig scenario;
  if (!generated.empty()) {
    const auto family = react::experiment::family_named(generated);
    const auto fleet = parse_fleet(fleet_text);
    if (!family || !fleet) {
      std::cerr << "react_experiment: "
                << (!family ? "--generated " + generated + ": not one of " + families
                            : "--robots " + fleet_text + ": want N or MIN..MAX")
                << "\n";
      return 2;
    }
    auto scene = react::experiment::generate(*family, perturbation.seed, *fleet);
    if (!scene.ok()) {
      std::cerr << "react_experiment: " << scene.error().message << "\n";
      return 2;
    }
    scenario = std::move(scene->scenario);
    options.sensing = scene->sensing;
  } else if (scenario_file.empty()) {
    std::cerr << "react_experiment: run: give a SCENARIO file or --generated FAMILY\n";
    return 2;
  } else {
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
    scenario = *perturbed;
  }
  const auto result = react::experiment::run_experiment(scenario, options);
  if (!result.ok()) {
    std::cerr << "react_experiment: " << scenario.name << ": " << result.error().message << "\n";
    return 1;
  }
  return print_run(*result, scenario.name, json, render_dir);
}
