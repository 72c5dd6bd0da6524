#pragma once

#include <cstdint>
#include <vector>

// A directed flow network with the two solvers TCF-R2T needs: a max-flow (feasibility of a
// horizon) and a min-cost max-flow with an optimality guarantee. Arcs are added, then
// `finalize()` stores them in compressed-sparse-row form: the arcs out of a node, its residual
// arcs included, lie next to each other in memory, which is what the solvers' inner loops scan.
namespace react::assignment {

class FlowNetwork {
 public:
  using Cost = std::int64_t;

  // Removes every node and arc but keeps the memory, so a network rebuilt for another horizon
  // does not allocate again.
  void reset(int node_count);
  // Adds an arc u -> v with the capacity (>= 1) and cost (0 <= cost < 2^31) given; its
  // residual v -> u is added with it. Only before finalize().
  void add_arc(int u, int v, int capacity, Cost cost);
  // Lays the arcs out by tail node. Arc indices below are valid from here until reset().
  void finalize();

  int node_count() const { return static_cast<int>(begin_.size()) - 1; }
  // Arcs, residual ones included.
  int arc_count() const { return static_cast<int>(arcs_.size()); }
  // The arcs out of `node` are [arcs_begin(node), arcs_end(node)).
  int arcs_begin(int node) const { return begin_[static_cast<std::size_t>(node)]; }
  int arcs_end(int node) const { return begin_[static_cast<std::size_t>(node) + 1]; }

  bool is_forward(int arc) const { return capacity(arc) > 0; }
  int head(int arc) const { return at(arc).head; }
  int reverse(int arc) const { return at(arc).reverse; }
  int residual(int arc) const { return at(arc).residual; }
  // Flow on a forward arc.
  int flow(int arc) const { return capacity(arc) - residual(arc); }
  Cost cost(int arc) const { return at(arc).cost; }
  // Original capacity; 0 for residual arcs.
  int capacity(int arc) const { return capacity_[static_cast<std::size_t>(arc)]; }
  // Clears the flow on every arc.
  void clear_flow();

 private:
  friend class MaxFlow;
  friend class MinCostFlow;
  // 16 bytes, so that the arcs of a network for 100 robots stay within the caches.
  struct Arc {
    int head;           // the arc's head node
    int reverse;        // the index of its partner (residual of a forward arc, and back)
    int residual;       // residual capacity
    std::int32_t cost;  // cost per unit (residual arcs: negated)
  };
  struct Added {
    int tail, head, capacity;
    std::int32_t cost;
  };
  const Arc& at(int arc) const { return arcs_[static_cast<std::size_t>(arc)]; }
  Arc& at(int arc) { return arcs_[static_cast<std::size_t>(arc)]; }

  std::vector<Added> added_;  // arcs as added, until finalize()
  std::vector<int> begin_;    // node_count + 1 offsets into arcs_
  std::vector<Arc> arcs_;
  std::vector<int> capacity_;  // original capacity per arc (0 for residual arcs)
  std::vector<int> fill_;      // finalize()'s work array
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
