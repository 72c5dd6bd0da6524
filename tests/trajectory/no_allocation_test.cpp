// MincoS3's hot path (generate, evaluate, energy, gradients, propagation) must not allocate once
// reset() has sized it and the output arguments have their sizes: JSTP calls it every
// iteration. Heap allocations are counted by react_allocation_counter (tests/support).

#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include <atomic>
#include <cmath>
#include <cstddef>
#include <random>

#include "react/trajectory/minco.hpp"
#include "react/trajectory/time_map.hpp"

namespace react::trajectory {
namespace {

long allocations() { return test::heap_allocations(); }

TEST(MincoS3Allocation, HotPathDoesNotAllocate) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  const int m = 8;
  const BoundaryState head = BoundaryState::NullaryExpr([&] { return uniform(rng); });
  const BoundaryState tail = BoundaryState::NullaryExpr([&] { return uniform(rng); });
  const Eigen::Matrix2Xd q = Eigen::Matrix2Xd::NullaryExpr(2, m - 1, [&] { return uniform(rng); });
  const Eigen::VectorXd tau = Eigen::VectorXd::NullaryExpr(m, [&] { return 0.3 * uniform(rng); });
  MincoS3 minco;
  ASSERT_TRUE(minco.reset(head, tail, m).ok());
  Eigen::VectorXd durations(m), g_t(m), total_t(m), g_tau(m);
  Eigen::MatrixX2d g_c(6 * m, 2);
  Eigen::Matrix2Xd g_q(2, m - 1);
  BoundaryState g_tail;
  double sum = 0.0;
  const long before = allocations();
  for (int iteration = 0; iteration < 50; ++iteration) {
    durations_from_tau(tau, durations);
    const Result<bool> result = minco.generate(q, durations);
    sum += result.ok() ? 1.0 : 0.0;
    sum += minco.energy();
    minco.energy_gradient_c(g_c);
    minco.energy_gradient_T(g_t);
    sum += minco.propagate_gradient(g_c, g_t, g_q, total_t, &g_tail).ok() ? 1.0 : 0.0;
    sum += tau_gradient(tau, total_t, g_tau).ok() ? 1.0 : 0.0;
    sum += minco.evaluate(0.37 * iteration, iteration % 4).sum();
  }
  EXPECT_EQ(allocations(), before);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace react::trajectory
