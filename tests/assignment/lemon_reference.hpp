#pragma once

#include <cstdint>
#include <optional>

#include "react/assignment/flow_network.hpp"

// A second, independent min-cost-flow solver for the tests: LEMON's network simplex and
// preflow on the same network (its forward arcs, capacities and costs; the flow is ignored).
namespace react::assignment::testing {

// The least cost of sending `amount` units from source to sink, or nullopt if impossible.
std::optional<std::int64_t> lemon_min_cost(const FlowNetwork& network, int source, int sink,
                                           int amount);
// The maximum flow value from source to sink.
int lemon_max_flow(const FlowNetwork& network, int source, int sink);

}  // namespace react::assignment::testing
