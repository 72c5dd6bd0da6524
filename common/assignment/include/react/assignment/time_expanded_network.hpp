#pragma once

#include <cstdint>
#include <vector>

#include "react/assignment/flow_network.hpp"
#include "react/assignment/grid_problem.hpp"

namespace react::assignment {

// How a grid edge is expanded between two time layers.
enum class EdgeExpansion {
  // The edge gadget of Fig. TCF-R2T(d): swaps are impossible by construction.
  kPaperGadget,
  // Two direct arcs "(t-1) out" A -> "t in" B and B -> A with the move's cost. Swaps become
  // possible in the network but never in an optimal flow: a swap costs 2 c(A, B) > 0 and the
  // same occupancy is reached by both robots waiting (cost 0, their wait arcs are free). So the
  // optimal cost, the feasibility of every horizon and the absence of conflicts in the decoded
  // solution are the paper's, on a network with about half the arcs and a third of the nodes.
  kDirectArcs,
};

// The T-step time-expanded network N^T of paper Sec. III, Fig. TCF-R2T(c)-(d), built from the
// grid graph G of a GridProblem:
//   - 2T + 1 layers of vertex copies: "0 out", and for t = 1..T "t in" and "t out";
//   - "t in" -> "t out" per vertex, capacity 1: at most one robot per vertex and time step
//     (no vertex conflicts; the cyan arcs of Fig. TCF-R2T(d));
//   - waiting: "(t-1) out" -> "t in" of the same vertex, cost 0;
//   - per grid edge (A, B) and step, the edge gadget (the grey box of Fig. TCF-R2T(d)):
//     "(t-1) out" of A and of B -> gadget in -> gadget out -> "t in" of A and of B, the middle
//     arc (purple) of capacity 1 carrying the move's cost, so at most one robot crosses an edge
//     per step in either direction (no swap conflicts): Delta x_max for an edge that changes
//     column, 1 for one that does not;
//   - Source -> "0 out" of every robot's start, "T out" of every target -> Sink.
// All capacities are 1 and all other costs 0. Vertex copies that cannot lie on any robot's
// route within the horizon (farther from every start than t, or from every target than T - t)
// get no arcs (their nodes are still numbered): this prunes the arcs without changing the
// network's flows.
class TimeExpandedNetwork {
 public:
  // Rebuilds the network for `horizon` steps, reusing the memory of previous builds.
  void build(const GridProblem& problem, int horizon,
             EdgeExpansion expansion = EdgeExpansion::kPaperGadget);

  // The number of nodes build() allocates for this problem and horizon.
  static std::int64_t node_count(const GridProblem& problem, int horizon, EdgeExpansion expansion);

  FlowNetwork& flow_network() { return network_; }
  const FlowNetwork& flow_network() const { return network_; }
  int source() const { return 0; }
  int sink() const { return 1; }
  int horizon() const { return horizon_; }

  // Decodes a flow of value N into assignment and paths (inverse linear indexing), filling
  // `solution` (cost and column changes by summarize()).
  void decode(const GridProblem& problem, GridSolution& solution) const;

 private:
  int out_node(int t, int v) const;
  int in_node(int t, int v) const;
  int layer_size() const;

  FlowNetwork network_;
  int horizon_ = 0;
  int vertices_ = 0;
  int edges_ = 0;
  EdgeExpansion expansion_ = EdgeExpansion::kPaperGadget;
  std::vector<std::pair<int, int>> edge_list_;  // grid edges (A, B), A < B
  std::vector<int> distance_from_robots_;
  std::vector<int> distance_to_targets_;
  std::vector<int> queue_;
};

}  // namespace react::assignment
