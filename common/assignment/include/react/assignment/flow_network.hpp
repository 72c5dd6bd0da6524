#pragma once

#include <cstdint>
#include <vector>

// A directed flow network in forward-star form, arcs stored in pairs (arc a and its residual
// a ^ 1), with the two solvers TCF-R2T needs: a max-flow (feasibility of a horizon) and a
// min-cost max-flow with an optimality guarantee.
namespace react::assignment {

class FlowNetwork {
 public:
  using Cost = std::int64_t;

  // Removes every node and arc but keeps the memory, so a network rebuilt for another horizon
  // does not allocate again.
  void reset(int node_count);
  // Adds an arc u -> v with the capacity and cost given (0 <= cost < 2^31), and its residual
  // v -> u. Returns the arc's index (even); its residual is index + 1.
  int add_arc(int u, int v, int capacity, Cost cost);

  int node_count() const { return static_cast<int>(first_.size()); }
  int arc_count() const { return static_cast<int>(arcs_.size()); }

  int head(int arc) const { return at(arc).head; }
  int residual(int arc) const { return at(arc).residual; }
  // Flow on a forward arc (what its residual arc holds).
  int flow(int arc) const { return at(arc ^ 1).residual; }
  Cost cost(int arc) const { return at(arc).cost; }
  int capacity(int arc) const { return capacity_[static_cast<std::size_t>(arc)]; }
  int first_arc(int node) const { return first_[static_cast<std::size_t>(node)]; }
  int next_arc(int arc) const { return at(arc).next; }
  // Clears the flow on every arc.
  void clear_flow();

 private:
  friend class MaxFlow;
  friend class MinCostFlow;
  // 16 bytes, so that the arcs of a network for 100 robots stay within the caches.
  struct Arc {
    int head;           // the arc's head node
    int next;           // next arc out of the same tail, -1 at the end
    int residual;       // residual capacity
    std::int32_t cost;  // cost per unit (residual arcs: negated)
  };
  const Arc& at(int arc) const { return arcs_[static_cast<std::size_t>(arc)]; }

  std::vector<int> first_;  // first arc out of each node, -1 if none
  std::vector<Arc> arcs_;
  std::vector<int> capacity_;  // original capacity per arc (0 for residual arcs)
};

// Dinic's max-flow. Keeps its work arrays between calls.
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

// Min-cost max-flow for unit-capacity networks with non-negative costs, by the primal-dual
// method: Dijkstra on reduced costs (node potentials keep them non-negative; a bucket queue,
// since costs are small integers) finds the shortest augmenting-path length, then depth-first
// search over the arcs of reduced cost 0 pushes every shortest path of that length (a blocking
// flow, dead ends pruned). Successive shortest paths (paper Sec. III) is the special case of
// one path per Dijkstra. Optimal: among flows of maximum value (up to `limit`) the result has
// the least cost. Keeps its work arrays between calls.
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
  // Pushes one unit along an admissible path; false if none is left in this phase.
  bool augment(FlowNetwork& network, int source, int sink);

  std::vector<FlowNetwork::Cost> potential_;
  std::vector<FlowNetwork::Cost> distance_;
  std::vector<std::vector<int>> buckets_;  // Dial's bucket queue, by distance
  std::vector<int> mark_;                  // dead end or on the search stack, this phase
  std::vector<int> stack_arcs_;            // the search path, as arcs
  std::vector<int> current_;               // next arc to try per node
  int phase_mark_ = 0;
  FlowNetwork::Cost sink_distance_ = 0;  // of the current phase
};

}  // namespace react::assignment
