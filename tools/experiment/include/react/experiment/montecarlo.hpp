#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "react/core/result.hpp"
#include "react/experiment/experiment.hpp"
#include "react/experiment/generator.hpp"

// Monte Carlo over generated scenes (react_experiment montecarlo): N runs of the in-process
// harness, each on the scene its family and seed generate, in parallel on every core; per run
// whether it failed and why, per batch and family the distributions (to_text, to_json).
namespace react::experiment {

struct MonteCarloOptions {
  int runs = 30;                 // >= 1
  std::uint64_t seed = 1;        // the batch's seed: run k's seed is run_seed(seed, k)
  std::optional<Family> family;  // none: the families in turn (run k: all_families()[k % 6])
  FleetSize fleet;               // robots per scene; default 3..15
  int threads = 0;               // workers, >= 0; 0: one per core
  // A run fails when a robot's reference point comes closer to a moving obstacle than the
  // planner's d_thr_obs less this [m], >= 0; default 0.10 (sensing noise, track lag and the
  // controller's tracking error: a few centimetres each).
  double moving_tolerance_m = 0.10;
  ExperimentOptions experiment;  // planner and vehicle; sensing is each scene's own
};

// The seed of run k of a batch seeded with `batch_seed` (a SplitMix64 step: neighbouring runs
// get unrelated scenes).
std::uint64_t run_seed(std::uint64_t batch_seed, int k);

struct MonteCarloRun {
  Family family = Family::kField;
  std::uint64_t seed = 0;
  int robots = 0;
  double reference_time_s = 0.0;
  std::optional<ExperimentResult> result;  // none when the run could not be set up (error)
  std::string error;
  std::vector<std::string> failures;  // why it failed (failures_of, or "error: ...")
  bool failed() const { return !failures.empty(); }
};

struct MonteCarloBatch {
  MonteCarloOptions options;
  double moving_limit_m = 0.0;      // d_thr_obs - moving_tolerance_m
  std::vector<MonteCarloRun> runs;  // in run order
};

// The failures of one run's result (none: it passed).
std::vector<std::string> failures_of(const ExperimentResult& result, double moving_limit_m);

// Runs the batch; `on_run` (optional) is called after each run, from the worker that ran it,
// one call at a time. Errors: bad options (runs, threads, tolerance, validate(fleet)).
Result<MonteCarloBatch> run_montecarlo(
    const MonteCarloOptions& options,
    const std::function<void(const MonteCarloRun&, int done, int total)>& on_run = {});

// The command that replays a run: "react_experiment run --generated FAMILY --seed K
// --robots N --render DIR".
std::string replay_command(const MonteCarloRun& run);

// Per family and overall: runs, collisions, goal success rate, stuck robots, the minimum
// separation and clearance distributions (min, 5th percentile, median), AEB triggers, safety
// fallbacks, time to goal over the reference's time; then every failing run with its replay
// command.
std::string to_text(const MonteCarloBatch& batch);
// {"experiment":"montecarlo","runs":..,"seed":..,"families":{"field":{...},...},"all":{...},
//  "failures":[{"family":..,"seed":..,"robots":..,"why":[...],"replay":".."}]}
std::string to_json(const MonteCarloBatch& batch);

}  // namespace react::experiment
