#include "react/assignment/flow_network.hpp"

#include <algorithm>
#include <cassert>
#include <limits>

namespace react::assignment {

void FlowNetwork::reset(int node_count) {
  begin_.assign(static_cast<std::size_t>(node_count) + 1, 0);
  added_.clear();
  arcs_.clear();
  capacity_.clear();
}

void FlowNetwork::add_arc(int u, int v, int capacity, Cost cost) {
  // MinCostFlow needs non-negative costs; they are stored in 32 bits.
  assert(cost >= 0 && cost < (Cost{1} << 31));
  assert(capacity >= 1);
  added_.push_back(Added{u, v, capacity, static_cast<std::int32_t>(cost)});
}

void FlowNetwork::finalize() {
  // Counting sort by tail. Within a node the arcs keep the reverse of the order they were
  // added in, as a forward-star list would hold them.
  const std::size_t nodes = begin_.size() - 1;
  std::fill(begin_.begin(), begin_.end(), 0);
  for (const Added& a : added_) {
    ++begin_[static_cast<std::size_t>(a.tail) + 1];
    ++begin_[static_cast<std::size_t>(a.head) + 1];
  }
  for (std::size_t v = 0; v < nodes; ++v) begin_[v + 1] += begin_[v];
  fill_.assign(begin_.begin() + 1, begin_.end());  // fills each node's range from its end
  arcs_.resize(2 * added_.size());
  capacity_.resize(2 * added_.size());
  for (const Added& a : added_) {
    const int forward = --fill_[static_cast<std::size_t>(a.tail)];
    const int residual = --fill_[static_cast<std::size_t>(a.head)];
    at(forward) = Arc{a.head, residual, a.capacity, a.cost};
    at(residual) = Arc{a.tail, forward, 0, -a.cost};
    capacity_[static_cast<std::size_t>(forward)] = a.capacity;
    capacity_[static_cast<std::size_t>(residual)] = 0;
  }
  added_.clear();
}

void FlowNetwork::clear_flow() {
  for (std::size_t a = 0; a < arcs_.size(); ++a) arcs_[a].residual = capacity_[a];
}

// ------------------------------------------------------------------------------------ MaxFlow

bool MaxFlow::build_levels(const FlowNetwork& network, int source, int sink) {
  level_.assign(static_cast<std::size_t>(network.node_count()), -1);
  queue_.clear();
  queue_.push_back(source);
  level_[static_cast<std::size_t>(source)] = 0;
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const int u = queue_[head];
    for (int a = network.arcs_begin(u); a < network.arcs_end(u); ++a) {
      const FlowNetwork::Arc& arc = network.at(a);
      if (arc.residual > 0 && level_[static_cast<std::size_t>(arc.head)] < 0) {
        level_[static_cast<std::size_t>(arc.head)] = level_[static_cast<std::size_t>(u)] + 1;
        queue_.push_back(arc.head);
      }
    }
  }
  return level_[static_cast<std::size_t>(sink)] >= 0;
}

int MaxFlow::push(FlowNetwork& network, int node, int sink, int amount) {
  if (node == sink) return amount;
  const int end = network.arcs_end(node);
  for (int& a = current_[static_cast<std::size_t>(node)]; a < end; ++a) {
    FlowNetwork::Arc& arc = network.at(a);
    if (arc.residual <= 0 ||
        level_[static_cast<std::size_t>(arc.head)] != level_[static_cast<std::size_t>(node)] + 1) {
      continue;
    }
    const int pushed = push(network, arc.head, sink, std::min(amount, arc.residual));
    if (pushed > 0) {
      arc.residual -= pushed;
      network.at(arc.reverse).residual += pushed;
      return pushed;
    }
  }
  return 0;
}

int MaxFlow::solve(FlowNetwork& network, int source, int sink, int limit) {
  int flow = 0;
  while (flow < limit && build_levels(network, source, sink)) {
    current_.assign(network.begin_.begin(), network.begin_.end() - 1);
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
  // Dial's bucket queue: reduced costs are small non-negative integers, so Dijkstra costs
  // O(arcs + largest distance). It stops once the sink is settled.
  constexpr FlowNetwork::Cost kInfinity = std::numeric_limits<FlowNetwork::Cost>::max() / 4;
  distance_.assign(static_cast<std::size_t>(network.node_count()), kInfinity);
  for (std::vector<int>& bucket : buckets_) bucket.clear();
  const auto enqueue = [this](FlowNetwork::Cost d, int v) {
    const std::size_t index = static_cast<std::size_t>(d);
    if (index >= buckets_.size()) buckets_.resize(index + 1);
    buckets_[index].push_back(v);
  };
  distance_[static_cast<std::size_t>(source)] = 0;
  enqueue(0, source);
  FlowNetwork::Cost to_sink = kInfinity;
  for (std::size_t d = 0; d < buckets_.size() && to_sink == kInfinity; ++d) {
    // Index, not reference: enqueue may grow buckets_ (and bucket d itself) meanwhile.
    for (std::size_t k = 0; k < buckets_[d].size(); ++k) {
      const int u = buckets_[d][k];
      const auto du = static_cast<FlowNetwork::Cost>(d);
      if (distance_[static_cast<std::size_t>(u)] != du) continue;  // a stale entry
      if (u == sink) {
        to_sink = du;
        break;
      }
      const FlowNetwork::Cost base = du + potential_[static_cast<std::size_t>(u)];
      const int end = network.arcs_end(u);
      for (int a = network.arcs_begin(u); a < end; ++a) {
        const FlowNetwork::Arc& arc = network.at(a);
        if (arc.residual <= 0) continue;
        const FlowNetwork::Cost candidate =
            base + arc.cost - potential_[static_cast<std::size_t>(arc.head)];
        if (candidate < distance_[static_cast<std::size_t>(arc.head)]) {
          distance_[static_cast<std::size_t>(arc.head)] = candidate;
          enqueue(candidate, arc.head);
        }
      }
    }
  }
  if (to_sink == kInfinity) return false;
  sink_distance_ = to_sink;
  // Johnson's update, capped at the sink's distance: nodes not settled below it are at least
  // that far, and the cap keeps every residual arc's reduced cost non-negative.
  for (std::size_t v = 0; v < distance_.size(); ++v) {
    potential_[v] += std::min(distance_[v], to_sink);
  }
  return true;
}

bool MinCostFlow::augment(FlowNetwork& network, int source, int sink) {
  // Iterative depth-first search over admissible arcs (residual > 0, reduced cost 0), walked
  // backwards from the sink: every node Dijkstra reached within the sink's distance has an
  // admissible arc in from its predecessor, so until paths of this phase use those arcs the
  // walk reaches the source without a dead end (forwards, most robots' cones are dead ends).
  // A node it leaves without reaching the source is not searched again in this phase. That
  // may miss a path (through a node that was on the stack, or over a reverse arc opened
  // later) but never optimality: a path missed now is found by the next phase's Dijkstra at
  // the same distance.
  stack_arcs_.clear();
  int node = sink;
  mark_[static_cast<std::size_t>(sink)] = phase_mark_;
  while (true) {
    if (node == source) {
      for (int a : stack_arcs_) {
        FlowNetwork::Arc& arc = network.at(a);
        --arc.residual;
        ++network.at(arc.reverse).residual;
        mark_[static_cast<std::size_t>(arc.head)] = 0;  // path nodes stay usable
      }
      mark_[static_cast<std::size_t>(source)] = 0;
      return true;
    }
    // The arcs into `node` are the partners of the arcs out of it.
    const FlowNetwork::Cost pv = potential_[static_cast<std::size_t>(node)];
    int& s = current_[static_cast<std::size_t>(node)];
    const int end = network.arcs_end(node);
    for (; s < end; ++s) {
      const int tail = network.at(s).head;
      const FlowNetwork::Arc& arc = network.at(network.at(s).reverse);  // tail -> node
      // Only nodes Dijkstra reached within the sink's distance can lie on a shortest path.
      if (arc.residual > 0 && mark_[static_cast<std::size_t>(tail)] != phase_mark_ &&
          distance_[static_cast<std::size_t>(tail)] <= sink_distance_ &&
          arc.cost + potential_[static_cast<std::size_t>(tail)] == pv) {
        break;
      }
    }
    if (s < end) {  // advance, to the arc's tail
      stack_arcs_.push_back(network.at(s).reverse);
      node = network.at(s).head;
      mark_[static_cast<std::size_t>(node)] = phase_mark_;
      continue;
    }
    if (stack_arcs_.empty()) return false;  // the sink itself is a dead end
    // Retreat: `node` stays marked (dead); the node after it tries its next arc.
    const int back = stack_arcs_.back();  // node -> the node after it
    stack_arcs_.pop_back();
    node = network.at(back).head;
    current_[static_cast<std::size_t>(node)] = network.at(back).reverse + 1;
  }
}

MinCostFlow::Outcome MinCostFlow::solve(FlowNetwork& network, int source, int sink, int limit) {
  Outcome outcome;
  const std::size_t n = static_cast<std::size_t>(network.node_count());
  potential_.assign(n, 0);  // costs are non-negative: zero potentials are feasible
  mark_.assign(n, 0);
  phase_mark_ = 0;
  while (outcome.flow < limit && dijkstra(network, source, sink)) {
    ++outcome.phases;
    ++phase_mark_;
    current_.assign(network.begin_.begin(), network.begin_.end() - 1);
    while (outcome.flow < limit && augment(network, source, sink)) ++outcome.flow;
  }
  outcome.cost = 0;
  for (int a = 0; a < network.arc_count(); ++a) {
    if (network.is_forward(a)) outcome.cost += network.flow(a) * network.cost(a);
  }
  return outcome;
}

}  // namespace react::assignment
