#include "react/experiment/montecarlo.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "react/core/statistics.hpp"

namespace react::experiment {
namespace {

// The distribution of one metric over a batch's runs (the runs where it is finite).
struct Spread {
  double min = std::numeric_limits<double>::infinity();
  double p5 = 0.0;
  double median = 0.0;
  double p95 = 0.0;
  std::size_t count = 0;
};

Spread spread_of(const std::vector<double>& values) {
  Spread s;
  std::vector<double> finite;
  for (const double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  s.count = finite.size();
  if (finite.empty()) return s;
  s.min = *std::min_element(finite.begin(), finite.end());
  s.p5 = percentile(finite, 0.05);
  s.median = percentile(finite, 0.5);
  s.p95 = percentile(finite, 0.95);
  return s;
}

// One family's (or the batch's) numbers.
struct Tally {
  int runs = 0;
  int failed = 0;
  int errors = 0;
  int collisions = 0;
  int runs_with_collisions = 0;
  int goals = 0;
  int stuck_robots = 0;
  int too_close_to_moving = 0;
  long aeb_triggers = 0;
  long fallbacks = 0;
  long cycles = 0;
  std::vector<double> separation, static_clearance, moving_clearance, moving_distance, time_ratio;

  void add(const MonteCarloRun& run, double moving_limit) {
    ++runs;
    if (run.failed()) ++failed;
    if (!run.result) {
      ++errors;
      return;
    }
    const ExperimentResult& r = *run.result;
    collisions += r.collisions;
    if (r.collisions > 0) ++runs_with_collisions;
    if (r.goal_reached) {
      ++goals;
      time_ratio.push_back(r.time_to_goal_s / run.reference_time_s);
    }
    stuck_robots += static_cast<int>(r.stuck_robots.size());
    if (r.min_moving_obstacle_distance < moving_limit) ++too_close_to_moving;
    aeb_triggers += r.aeb_triggers;
    fallbacks += r.safety_fallbacks;
    cycles += r.planning_cycles;
    separation.push_back(r.min_robot_distance);
    static_clearance.push_back(r.min_static_clearance);
    moving_clearance.push_back(r.min_moving_clearance);
    moving_distance.push_back(r.min_moving_obstacle_distance);
  }

  double goal_rate() const { return runs > 0 ? static_cast<double>(goals) / runs : 0.0; }
};

nlohmann::json to_json(const Spread& s) {
  if (s.count == 0) return nullptr;
  return {{"min", s.min}, {"p5", s.p5}, {"median", s.median}, {"p95", s.p95}, {"runs", s.count}};
}

nlohmann::json to_json(const Tally& t) {
  return {{"runs", t.runs},
          {"failed", t.failed},
          {"errors", t.errors},
          {"collisions", t.collisions},
          {"runs_with_collisions", t.runs_with_collisions},
          {"goal_success_rate", t.goal_rate()},
          {"stuck_robots", t.stuck_robots},
          {"runs_too_close_to_moving_obstacle", t.too_close_to_moving},
          {"aeb_triggers", t.aeb_triggers},
          {"safety_fallbacks", t.fallbacks},
          {"planning_cycles", t.cycles},
          {"min_robot_distance_m", to_json(spread_of(t.separation))},
          {"min_static_clearance_m", to_json(spread_of(t.static_clearance))},
          {"min_moving_clearance_m", to_json(spread_of(t.moving_clearance))},
          {"min_moving_obstacle_distance_m", to_json(spread_of(t.moving_distance))},
          {"time_to_goal_over_reference", to_json(spread_of(t.time_ratio))}};
}

std::map<std::string, Tally> tallies(const MonteCarloBatch& batch, Tally& all) {
  std::map<std::string, Tally> families;
  for (const MonteCarloRun& run : batch.runs) {
    families[std::string(name_of(run.family))].add(run, batch.moving_limit_m);
    all.add(run, batch.moving_limit_m);
  }
  return families;
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

std::string spread_text(const std::vector<double>& values) {
  const Spread s = spread_of(values);
  if (s.count == 0) return "-";
  return fixed(s.min, 3) + " / " + fixed(s.p5, 3) + " / " + fixed(s.median, 3);
}

}  // namespace

std::uint64_t run_seed(std::uint64_t batch_seed, int k) {
  std::uint64_t z = batch_seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(k + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return (z ^ (z >> 31)) & 0xFFFFFFFFULL;  // 32 bits: short to type in a replay command
}

std::vector<std::string> failures_of(const ExperimentResult& r, double moving_limit_m) {
  std::vector<std::string> why;
  if (r.collisions > 0) {
    why.push_back(std::to_string(r.collisions) + " collision(s)" +
                  (r.collision_events.empty()
                       ? ""
                       : ", first " + r.collision_events.front().what + " at " +
                             fixed(r.collision_events.front().t_s, 1) + " s"));
  }
  if (!r.goal_reached) why.push_back("goal not reached in " + fixed(r.simulated_s, 1) + " s");
  for (const StuckRobot& s : r.stuck_robots) {
    why.push_back("robot " + std::to_string(s.robot) + " stuck " + fixed(s.distance, 2) +
                  " m from its slot at " + fixed(s.t_s, 1) + " s (" + stall_summary(s) + ")");
  }
  if (r.min_moving_obstacle_distance < moving_limit_m) {
    why.push_back("a robot " + fixed(r.min_moving_obstacle_distance, 3) +
                  " m from a moving obstacle (limit " + fixed(moving_limit_m, 3) + ")");
  }
  return why;
}

Result<MonteCarloBatch> run_montecarlo(
    const MonteCarloOptions& options,
    const std::function<void(const MonteCarloRun&, int, int)>& on_run) {
  if (options.runs < 1) return Error{"montecarlo: --runs must be >= 1"};
  if (options.threads < 0) return Error{"montecarlo: threads must be >= 0"};
  if (!(std::isfinite(options.moving_tolerance_m) && options.moving_tolerance_m >= 0.0)) {
    return Error{"montecarlo: the moving-obstacle tolerance must be finite and >= 0"};
  }
  if (Result<bool> fleet = validate(options.fleet); !fleet.ok()) {
    return Error{"montecarlo: --robots: " + fleet.error().message};
  }
  MonteCarloBatch batch;
  batch.options = options;
  batch.moving_limit_m =
      options.experiment.planner.collision.d_thr_obs - options.moving_tolerance_m;
  batch.runs.resize(static_cast<std::size_t>(options.runs));
  const std::span<const Family> families = all_families();
  for (int k = 0; k < options.runs; ++k) {
    MonteCarloRun& run = batch.runs[static_cast<std::size_t>(k)];
    run.family =
        options.family ? *options.family : families[static_cast<std::size_t>(k) % families.size()];
    run.seed = run_seed(options.seed, k);
  }
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex report;
  const auto work = [&] {
    for (int k = next++; k < options.runs; k = next++) {
      MonteCarloRun& run = batch.runs[static_cast<std::size_t>(k)];
      Result<GeneratedRun> generated = generate(run.family, run.seed, options.fleet);
      if (!generated.ok()) {
        run.error = generated.error().message;
      } else {
        run.robots = static_cast<int>(generated->scenario.robots.size());
        run.reference_time_s = generated->reference_time_s;
        ExperimentOptions experiment = options.experiment;
        experiment.sensing = generated->sensing;
        experiment.record = false;
        Result<ExperimentResult> result = run_experiment(generated->scenario, experiment);
        if (result.ok()) {
          run.result = std::move(result).value();
          run.failures = failures_of(*run.result, batch.moving_limit_m);
        } else {
          run.error = result.error().message;
        }
      }
      if (!run.error.empty()) run.failures.push_back("error: " + run.error);
      const int finished = ++done;
      if (on_run) {
        const std::lock_guard lock(report);
        on_run(run, finished, options.runs);
      }
    }
  };
  const unsigned cores = std::max(1U, std::thread::hardware_concurrency());
  const auto workers =
      std::min<std::size_t>(options.threads > 0 ? static_cast<std::size_t>(options.threads) : cores,
                            static_cast<std::size_t>(options.runs));
  std::vector<std::thread> threads;
  for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  return batch;
}

std::string replay_command(const MonteCarloRun& run) {
  return "react_experiment run --generated " + std::string(name_of(run.family)) + " --seed " +
         std::to_string(run.seed) + " --robots " + std::to_string(run.robots) + " --render out/" +
         std::string(name_of(run.family)) + "-" + std::to_string(run.seed);
}

std::string to_text(const MonteCarloBatch& batch) {
  Tally all;
  const std::map<std::string, Tally> families = tallies(batch, all);
  std::ostringstream out;
  out << "montecarlo: " << batch.runs.size() << " runs, seed " << batch.options.seed
      << " (separation and clearances [m]: min / p5 / median over the runs)\n";
  out << std::left << std::setw(11) << "family" << std::right << std::setw(5) << "runs"
      << std::setw(7) << "failed" << std::setw(7) << "collis" << std::setw(7) << "goal%"
      << std::setw(6) << "stuck" << std::setw(7) << "close"
      << "  " << std::left << std::setw(24) << "robot separation" << std::setw(24)
      << "static clearance" << std::setw(24) << "moving clearance" << std::setw(24)
      << "moving distance" << std::right << std::setw(8) << "AEB/run" << std::setw(7) << "fb%"
      << std::setw(14) << "t/t_ref med"
      << "\n";
  const auto row = [&](const std::string& name, const Tally& t) {
    const Spread ratio = spread_of(t.time_ratio);
    out << std::left << std::setw(11) << name << std::right << std::setw(5) << t.runs
        << std::setw(7) << t.failed << std::setw(7) << t.collisions << std::setw(7)
        << fixed(100.0 * t.goal_rate(), 1) << std::setw(6) << t.stuck_robots << std::setw(7)
        << t.too_close_to_moving << "  " << std::left << std::setw(24) << spread_text(t.separation)
        << std::setw(24) << spread_text(t.static_clearance) << std::setw(24)
        << spread_text(t.moving_clearance) << std::setw(24) << spread_text(t.moving_distance)
        << std::right << std::setw(8)
        << fixed(t.runs > 0 ? static_cast<double>(t.aeb_triggers) / t.runs : 0.0, 2) << std::setw(7)
        << fixed(t.cycles > 0 ? 100.0 * static_cast<double>(t.fallbacks) / t.cycles : 0.0, 1)
        << std::setw(14)
        << (ratio.count > 0 ? fixed(ratio.median, 2) + " p95 " + fixed(ratio.p95, 2) : "-") << "\n";
  };
  for (const auto& [name, tally] : families) row(name, tally);
  if (families.size() > 1) row("all", all);
  out << "(close: runs where a robot came closer than " << fixed(batch.moving_limit_m, 3)
      << " m to a moving obstacle, d_thr_obs less the tolerance)\n";
  int failing = 0;
  for (const MonteCarloRun& run : batch.runs) {
    if (!run.failed()) continue;
    if (failing++ == 0) out << "failing runs:\n";
    out << "  " << name_of(run.family) << " seed " << run.seed << " (" << run.robots << " robots):";
    for (const std::string& why : run.failures) out << " " << why << ";";
    out << "\n    " << replay_command(run) << "\n";
  }
  if (failing == 0) out << "no failing run\n";
  return out.str();
}

std::string to_json(const MonteCarloBatch& batch) {
  Tally all;
  const std::map<std::string, Tally> families = tallies(batch, all);
  nlohmann::json per_family = nlohmann::json::object();
  for (const auto& [name, tally] : families) per_family[name] = to_json(tally);
  nlohmann::json failures = nlohmann::json::array();
  for (const MonteCarloRun& run : batch.runs) {
    if (!run.failed()) continue;
    failures.push_back({{"family", name_of(run.family)},
                        {"seed", run.seed},
                        {"robots", run.robots},
                        {"why", run.failures},
                        {"replay", replay_command(run)}});
  }
  const nlohmann::json j = {{"experiment", "montecarlo"}, {"runs", batch.runs.size()},
                            {"seed", batch.options.seed}, {"moving_limit_m", batch.moving_limit_m},
                            {"families", per_family},     {"all", to_json(all)},
                            {"failures", failures}};
  return j.dump(2);
}

}  // namespace react::experiment
