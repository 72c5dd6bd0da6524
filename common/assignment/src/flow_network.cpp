#include "react/assignment/flow_network.hpp"

#include <algorithm>
#include <functional>
#include <limits>

namespace react::assignment {

void FlowNetwork::reset(int node_count) {
  first_.assign(static_cast<std::size_t>(node_count), -1);
  next_.clear();
  head_.clear();
  residual_.clear();
  capacity_.clear();
  cost_.clear();
}

int FlowNetwork::add_arc(int u, int v, int capacity, Cost cost) {
  const int arc = static_cast<int>(head_.size());
  head_.push_back(v);
  residual_.push_back(capacity);
  capacity_.push_back(capacity);
  cost_.push_back(cost);
  next_.push_back(first_[static_cast<std::size_t>(u)]);
  first_[static_cast<std::size_t>(u)] = arc;

  head_.push_back(u);
  residual_.push_back(0);
  capacity_.push_back(0);
  cost_.push_back(-cost);
  next_.push_back(first_[static_cast<std::size_t>(v)]);
  first_[static_cast<std::size_t>(v)] = arc + 1;
  return arc;
}

void FlowNetwork::set_capacity(int arc, int capacity) {
  capacity_[static_cast<std::size_t>(arc)] = capacity;
  residual_[static_cast<std::size_t>(arc)] = capacity;
  residual_[static_cast<std::size_t>(arc ^ 1)] = 0;
}

void FlowNetwork::clear_flow() { residual_ = capacity_; }

// ------------------------------------------------------------------------------------ MaxFlow

bool MaxFlow::build_levels(const FlowNetwork& network, int source, int sink) {
  level_.assign(static_cast<std::size_t>(network.node_count()), -1);
  queue_.clear();
  queue_.push_back(source);
  level_[static_cast<std::size_t>(source)] = 0;
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const int u = queue_[head];
    for (int a = network.first_[static_cast<std::size_t>(u)]; a >= 0;
         a = network.next_[static_cast<std::size_t>(a)]) {
      const int v = network.head_[static_cast<std::size_t>(a)];
      if (network.residual_[static_cast<std::size_t>(a)] > 0 &&
          level_[static_cast<std::size_t>(v)] < 0) {
        level_[static_cast<std::size_t>(v)] = level_[static_cast<std::size_t>(u)] + 1;
        queue_.push_back(v);
      }
    }
  }
  return level_[static_cast<std::size_t>(sink)] >= 0;
}

int MaxFlow::push(FlowNetwork& network, int node, int sink, int amount) {
  if (node == sink) return amount;
  for (int& a = current_[static_cast<std::size_t>(node)]; a >= 0;
       a = network.next_[static_cast<std::size_t>(a)]) {
    const int v = network.head_[static_cast<std::size_t>(a)];
    if (network.residual_[static_cast<std::size_t>(a)] <= 0 ||
        level_[static_cast<std::size_t>(v)] != level_[static_cast<std::size_t>(node)] + 1) {
      continue;
    }
    const int pushed =
        push(network, v, sink, std::min(amount, network.residual_[static_cast<std::size_t>(a)]));
    if (pushed > 0) {
      network.residual_[static_cast<std::size_t>(a)] -= pushed;
      network.residual_[static_cast<std::size_t>(a ^ 1)] += pushed;
      return pushed;
    }
  }
  return 0;
}

int MaxFlow::solve(FlowNetwork& network, int source, int sink, int limit) {
  int flow = 0;
  while (flow < limit && build_levels(network, source, sink)) {
    current_ = network.first_;
    while (flow < limit) {
      const int pushed = push(network, source, sink, limit - flow);
      if (pushed == 0) break;
      flow += pushed;
    }
  }
  return flow;
}

// -------------------------------------------------------------------------------- MinCostFlow

bool MinCostFlow::dijkstra(const FlowNetwork& network, int source, int sink) {
  constexpr FlowNetwork::Cost kInfinity = std::numeric_limits<FlowNetwork::Cost>::max() / 4;
  distance_.assign(static_cast<std::size_t>(network.node_count()), kInfinity);
  heap_.clear();
  distance_[static_cast<std::size_t>(source)] = 0;
  heap_.emplace_back(0, source);
  const auto greater = std::greater<std::pair<FlowNetwork::Cost, int>>();
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), greater);
    const auto [d, u] = heap_.back();
    heap_.pop_back();
    if (d > distance_[static_cast<std::size_t>(u)]) continue;
    const FlowNetwork::Cost pu = potential_[static_cast<std::size_t>(u)];
    for (int a = network.first_[static_cast<std::size_t>(u)]; a >= 0;
         a = network.next_[static_cast<std::size_t>(a)]) {
      if (network.residual_[static_cast<std::size_t>(a)] <= 0) continue;
      const int v = network.head_[static_cast<std::size_t>(a)];
      const FlowNetwork::Cost reduced =
          network.cost_[static_cast<std::size_t>(a)] + pu - potential_[static_cast<std::size_t>(v)];
      const FlowNetwork::Cost candidate = d + reduced;
      if (candidate < distance_[static_cast<std::size_t>(v)]) {
        distance_[static_cast<std::size_t>(v)] = candidate;
        heap_.emplace_back(candidate, v);
        std::push_heap(heap_.begin(), heap_.end(), greater);
      }
    }
  }
  const FlowNetwork::Cost to_sink = distance_[static_cast<std::size_t>(sink)];
  if (to_sink >= kInfinity) return false;
  // Johnson's update, capped at the sink's distance so reduced costs stay non-negative for
  // nodes Dijkstra did not settle below it.
  for (std::size_t v = 0; v < distance_.size(); ++v) {
    potential_[v] += std::min(distance_[v], to_sink);
  }
  return true;
}

int MinCostFlow::push(FlowNetwork& network, int node, int sink, int amount) {
  if (node == sink) return amount;
  const FlowNetwork::Cost pu = potential_[static_cast<std::size_t>(node)];
  for (int& a = current_[static_cast<std::size_t>(node)]; a >= 0;
       a = network.next_[static_cast<std::size_t>(a)]) {
    if (network.residual_[static_cast<std::size_t>(a)] <= 0) continue;
    const int v = network.head_[static_cast<std::size_t>(a)];
    // Admissible: reduced cost 0 and one BFS level further (no zero-cost cycles).
    if (level_[static_cast<std::size_t>(v)] != level_[static_cast<std::size_t>(node)] + 1 ||
        network.cost_[static_cast<std::size_t>(a)] + pu - potential_[static_cast<std::size_t>(v)] !=
            0) {
      continue;
    }
    const int pushed =
        push(network, v, sink, std::min(amount, network.residual_[static_cast<std::size_t>(a)]));
    if (pushed > 0) {
      network.residual_[static_cast<std::size_t>(a)] -= pushed;
      network.residual_[static_cast<std::size_t>(a ^ 1)] += pushed;
      return pushed;
    }
  }
  return 0;
}

MinCostFlow::Outcome MinCostFlow::solve(FlowNetwork& network, int source, int sink, int limit) {
  Outcome outcome;
  const std::size_t n = static_cast<std::size_t>(network.node_count());
  potential_.assign(n, 0);  // costs are non-negative: zero potentials are feasible
  while (outcome.flow < limit && dijkstra(network, source, sink)) {
    ++outcome.phases;
    // Blocking flow on the admissible subgraph, level by level (Dinic).
    while (outcome.flow < limit) {
      level_.assign(n, -1);
      queue_.clear();
      queue_.push_back(source);
      level_[static_cast<std::size_t>(source)] = 0;
      for (std::size_t head = 0; head < queue_.size(); ++head) {
        const int u = queue_[head];
        const FlowNetwork::Cost pu = potential_[static_cast<std::size_t>(u)];
        for (int a = network.first_[static_cast<std::size_t>(u)]; a >= 0;
             a = network.next_[static_cast<std::size_t>(a)]) {
          const int v = network.head_[static_cast<std::size_t>(a)];
          if (network.residual_[static_cast<std::size_t>(a)] > 0 &&
              level_[static_cast<std::size_t>(v)] < 0 &&
              network.cost_[static_cast<std::size_t>(a)] + pu -
                      potential_[static_cast<std::size_t>(v)] ==
                  0) {
            level_[static_cast<std::size_t>(v)] = level_[static_cast<std::size_t>(u)] + 1;
            queue_.push_back(v);
          }
        }
      }
      if (level_[static_cast<std::size_t>(sink)] < 0) break;
      current_ = network.first_;
      int phase_flow = 0;
      while (outcome.flow < limit) {
        const int pushed = push(network, source, sink, limit - outcome.flow);
        if (pushed == 0) break;
        outcome.flow += pushed;
        phase_flow += pushed;
      }
      if (phase_flow == 0) break;
    }
  }
  outcome.cost = 0;
  for (int a = 0; a < network.arc_count(); a += 2) {
    outcome.cost += network.flow(a) * network.cost(a);
  }
  return outcome;
}

}  // namespace react::assignment
