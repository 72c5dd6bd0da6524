#include "lemon_reference.hpp"

#include <lemon/list_graph.h>
#include <lemon/network_simplex.h>
#include <lemon/preflow.h>

#include <vector>

namespace react::assignment::testing {
namespace {

struct LemonCopy {
  lemon::ListDigraph graph;
  std::vector<lemon::ListDigraph::Node> nodes;
  lemon::ListDigraph::ArcMap<int> capacity{graph};
  lemon::ListDigraph::ArcMap<long long> cost{graph};

  explicit LemonCopy(const FlowNetwork& network) {
    for (int v = 0; v < network.node_count(); ++v) nodes.push_back(graph.addNode());
    for (int tail = 0; tail < network.node_count(); ++tail) {
      for (int a = network.arcs_begin(tail); a < network.arcs_end(tail); ++a) {
        if (!network.is_forward(a)) continue;  // residual arcs are not part of the network
        const lemon::ListDigraph::Arc arc =
            graph.addArc(nodes[static_cast<std::size_t>(tail)],
                         nodes[static_cast<std::size_t>(network.head(a))]);
        capacity[arc] = network.capacity(a);
        cost[arc] = network.cost(a);
      }
    }
  }
};

}  // namespace

std::optional<std::int64_t> lemon_min_cost(const FlowNetwork& network, int source, int sink,
                                           int amount) {
  LemonCopy copy(network);
  lemon::NetworkSimplex<lemon::ListDigraph, int, long long> simplex(copy.graph);
  simplex.upperMap(copy.capacity)
      .costMap(copy.cost)
      .stSupply(copy.nodes[static_cast<std::size_t>(source)],
                copy.nodes[static_cast<std::size_t>(sink)], amount);
  if (simplex.run() != simplex.OPTIMAL) return std::nullopt;
  return static_cast<std::int64_t>(simplex.totalCost());
}

int lemon_max_flow(const FlowNetwork& network, int source, int sink) {
  LemonCopy copy(network);
  lemon::Preflow<lemon::ListDigraph, lemon::ListDigraph::ArcMap<int>> preflow(
      copy.graph, copy.capacity, copy.nodes[static_cast<std::size_t>(source)],
      copy.nodes[static_cast<std::size_t>(sink)]);
  preflow.runMinCut();
  return preflow.flowValue();
}

}  // namespace react::assignment::testing
