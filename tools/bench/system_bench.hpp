#pragma once

#include <filesystem>
#include <ostream>
#include <vector>

// `react_bench system`: the multi-process simulation over Fast DDS, measured from outside.
// For each fleet size N it writes a fleet (N robots, each on its own user-space CAN bus named
// for this run), a react.yaml (the repository's vehicle, planner and DDS profile, a DDS domain
// of its own) and an open-space scenario (N robots in a three-column grid behind the start of
// a straight route at 0.3 m/s), launches N react_agent, react_manager and react_sim_bridge, and
// subscribes to react/formation, react/trajectory and react/agent_status itself. Once every
// robot plans and the formation reference moves (plus a warm-up) it measures a window of
// `seconds`: CPU and memory of every process (/proc), planning cycles and missed ones (from
// the trajectories' stamps and sequence numbers), and the trajectories' latency; then it stops
// the processes (SIGTERM, SIGKILL after a timeout) and adds the sim_bridge's own metrics.
// It reports; it asserts nothing.
namespace react::bench {

struct SystemBenchOptions {
  std::vector<int> robots = {7, 15, 30};  // fleet sizes N, each 1..100, run one after another
  double seconds = 30.0;                  // measurement window per N [s], > 0
  double warmup = 5.0;                    // from "all robots plan, reference moving" to the
                                          //   window [s], >= 0
  bool json = false;                      // JSON on stdout instead of the table
  std::filesystem::path bin_dir;          // react_agent, react_manager, react_sim_bridge;
                                          //   empty: the directory of this executable
  std::filesystem::path config_file;      // react.yaml (the vehicle, planner and DDS profile
                                          //   the runs use); empty: the source tree's
                                          //   config/react.yaml
  std::filesystem::path keep_dir;         // if set, the generated files and the processes'
                                          //   logs go to DIR/n<N>/ and are kept
};

// Runs the benchmark, writes the table or JSON to `out` (progress to stderr). Returns 0; 1 if
// a run could not be measured (a process failed to start or died, no trajectories: `out`
// says which); 2 for bad options; 130 if interrupted (SIGINT/SIGTERM), after stopping every
// process it started.
int run_system_bench(const SystemBenchOptions& options, std::ostream& out);

// The defaults of bin_dir and config_dir (see there).
std::filesystem::path default_bench_bin_dir();
std::filesystem::path default_bench_config_dir();

}  // namespace react::bench
