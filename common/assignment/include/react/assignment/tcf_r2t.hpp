#pragma once

#include <Eigen/Core>
#include <vector>

#include "react/assignment/grid_problem.hpp"
#include "react/assignment/time_expanded_network.hpp"
#include "react/core/result.hpp"

namespace react::assignment {

// How TCF-R2T searches the horizon T (paper Algorithm 1).
enum class HorizonSearch {
  kLinear,             // the paper: T = T_min, T_min + 1, ... until the flow reaches N
  kDoublingBisection,  // T_min, then steps of 1, 2, 4, ... past it, then bisection
};

struct TcfR2tOptions {
  HorizonSearch search = HorizonSearch::kDoublingBisection;
  // Start the search at the bottleneck-matching lower bound (no robot reaches a target sooner
  // than its distance; the best assignment's longest distance bounds the makespan) instead of
  // the paper's T_min = 0. The result does not change; fewer horizons are tried.
  bool bottleneck_lower_bound = true;
  // Direct arcs (the default: same optimum and conflict-freedom on a smaller network, see
  // EdgeExpansion) or the paper's edge gadget of Fig. TCF-R2T(d).
  EdgeExpansion expansion = EdgeExpansion::kDirectArcs;
};

struct TcfR2tStatistics {
  int lower_bound = 0;     // T_min the search started from
  int horizons_tried = 0;  // feasibility checks (max-flow) run
  int mcmf_phases = 0;     // Dijkstra runs of the final min-cost max-flow
  int network_nodes = 0;   // of the final network N^T
  int network_arcs = 0;    // forward arcs of the final network
};

struct TcfR2tResult {
  GridSolution solution;  // assignment A*, grid trajectories T*, makespan, cost, changes
  TcfR2tStatistics statistics;
};

// Trajectory-conflict-free robot-to-target assignment (paper Sec. III, Algorithm 1): the
// smallest horizon T whose time-expanded network carries a flow of N, then the min-cost
// max-flow on N^T, decoded. Optimal for its horizon: no conflict-free plan of T steps costs
// less. Refuses invalid problems with a reason.
class TcfR2tSolver {
 public:
  explicit TcfR2tSolver(TcfR2tOptions options = {}) : options_(options) {}

  Result<TcfR2tResult> solve(const GridProblem& problem);

 private:
  bool feasible(const GridProblem& problem, int horizon);

  TcfR2tOptions options_;
  TimeExpandedNetwork network_;
  MaxFlow max_flow_;
  MinCostFlow min_cost_flow_;
};

// The smallest T such that a perfect matching of robots to targets exists using only pairs at
// Manhattan distance <= T: a lower bound on any conflict-free plan's makespan.
int bottleneck_lower_bound(const GridProblem& problem);

// The solution's grid paths in metric coordinates (for seeding JSTP).
std::vector<std::vector<Eigen::Vector2d>> metric_paths(const GridFrame& frame,
                                                       const GridSolution& solution);

}  // namespace react::assignment
