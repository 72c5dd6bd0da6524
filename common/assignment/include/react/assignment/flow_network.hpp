#pragma once

#include <cstdint>
#include <vector>

// A directed flow network in forward-star form, arcs stored in pairs (arc a and its residual
// a ^ 1), with the two solvers TCF-R2T needs: a unit-capacity max-flow (feasibility of a
// horizon) and a min-cost max-flow with an optimality guarantee.
namespace react::assignment {

class FlowNetwork {
 public:
  using Cost = std::int64_t;

  // Removes every node and arc but keeps the memory, so a network rebuilt for another horizon
  // does not allocate again.
  void reset(int node_count);
  // Adds an arc u -> v with the capacity and cost given, and its residual v -> u. Returns the
  // arc's index (even); its residual is index + 1.
  int add_arc(int u, int v, int capacity, Cost cost);

  int node_count() const { return static_cast<int>(first_.size()); }
  int arc_count() const { return static_cast<int>(head_.size()); }

  int head(int arc) const { return head_[static_cast<std::size_t>(arc)]; }
  int residual(int arc) const { return residual_[static_cast<std::size_t>(arc)]; }
  // Flow on a forward arc (what its residual holds).
  int flow(int arc) const { return residual_[static_cast<std::size_t>(arc ^ 1)]; }
  Cost cost(int arc) const { return cost_[static_cast<std::size_t>(arc)]; }
  int capacity(int arc) const { return capacity_[static_cast<std::size_t>(arc)]; }
  int first_arc(int node) const { return first_[static_cast<std::size_t>(node)]; }
  int next_arc(int arc) const { return next_[static_cast<std::size_t>(arc)]; }
  // Sets a forward arc's capacity, clearing its flow.
  void set_capacity(int arc, int capacity);
  // Clears the flow on every arc.
  void clear_flow();

 private:
  friend class MaxFlow;
  friend class MinCostFlow;
  std::vector<int> first_;     // first arc out of each node, -1 if none
  std::vector<int> next_;      // next arc out of the same tail
  std::vector<int> head_;      // arc's head node
  std::vector<int> residual_;  // residual capacity
  std::vector<int> capacity_;  // original capacity (forward arcs; 0 for residual arcs)
  std::vector<Cost> cost_;     // cost per unit (residual arcs: negated)
};

// Dinic's max-flow, sized for unit capacities. Keeps its work arrays between calls.
class MaxFlow {
 public:
  // Maximum flow from `source` to `sink`, stopping once `limit` is reached. Leaves the flow in
  // the network.
  int solve(FlowNetwork& network, int source, int sink, int limit);

 private:
  bool build_levels(const FlowNetwork& network, int source, int sink);
  int push(FlowNetwork& network, int node, int sink, int amount);
  std::vector<int> level_;
  std::vector<int> current_;
  std::vector<int> queue_;
};

// Min-cost max-flow by the primal-dual method: Dijkstra on reduced costs (node potentials keep
// them non-negative) finds the shortest augmenting-path length, then a blocking flow on the
// arcs of reduced cost 0 pushes every shortest path of that length at once. With all costs
// non-negative the result is optimal: among flows of maximum value (up to `limit`) it has the
// least cost. Successive shortest paths (paper Sec. III) is the special case of one path per
// phase. Keeps its work arrays between calls.
class MinCostFlow {
 public:
  struct Outcome {
    int flow = 0;
    FlowNetwork::Cost cost = 0;
    int phases = 0;  // Dijkstra runs
  };
  Outcome solve(FlowNetwork& network, int source, int sink, int limit);

 private:
  bool dijkstra(const FlowNetwork& network, int source, int sink);
  int push(FlowNetwork& network, int node, int sink, int amount);
  std::vector<FlowNetwork::Cost> potential_;
  std::vector<FlowNetwork::Cost> distance_;
  std::vector<int> level_;
  std::vector<int> current_;
  std::vector<int> queue_;
  std::vector<std::pair<FlowNetwork::Cost, int>> heap_;
};

}  // namespace react::assignment
