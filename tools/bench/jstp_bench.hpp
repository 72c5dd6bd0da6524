#pragma once

#include <ostream>

// `react_bench jstp`: the paper's formation-maintenance scenario (Sec. V-B "Formation
// Maintenance Performance"): N robots in an interlaced formation drive along +x at 0.3 m/s past
// two consecutive static obstacles (one between the two left columns, one in front of the
// right column). Every robot is replanned at 20 Hz with RobotPlanner against the others' plans
// of the previous cycle (warm-started) and then follows its chosen trajectory exactly.
namespace react::bench {

struct JstpBenchOptions {
  int robots = 7;        // N, 1..64
  int cycles = 200;      // 20 Hz cycles, >= 1
  bool spatial = false;  // JSTP-Spatial (durations fixed) instead of JSTP
  bool json = false;     // JSON on stdout instead of the table
};

// Runs the benchmark, writes the table or JSON to `out`. Returns 0, or 1 if a robot-cycle
// produced no trajectory (then `out` says which).
int run_jstp_bench(const JstpBenchOptions& options, std::ostream& out);

}  // namespace react::bench
