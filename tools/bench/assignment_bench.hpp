#pragma once

#include <ostream>
#include <string>
#include <vector>

// `react_bench assignment`: the paper's Table I scenario (Sec. V "Formation Generation
// Efficiency"): a transition from an interlaced four-column formation to an interlaced
// two-column formation caused by a narrowing, for each formation size N, solved by TCF-R2T and
// by the Hungarian-based baseline on the same grid with the same cost model.
namespace react::bench {

struct AssignmentBenchOptions {
  std::vector<int> sizes = {8, 16, 18, 20, 22, 24, 26, 28, 30};  // N, each 1..200
  int repeat = 20;            // timed solves per size and method, >= 1
  bool json = false;          // JSON on stdout instead of the table
  std::string dump_file;      // if set, every instance and both solutions as JSON
  int hungarian_cap = 10000;  // most assignments the baseline tries (Murty), >= 1
};

// Runs the benchmark, writes the table or JSON to `out`. Returns 0, or 1 if a solver failed
// or a solution had conflicts (then `out` says which).
int run_assignment_bench(const AssignmentBenchOptions& options, std::ostream& out);

}  // namespace react::bench
