// FormationError's evaluation must not allocate (JSTP calls it thousands of times per second).
// Heap allocations are counted by react_allocation_counter (tests/support).

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <random>

#include "allocation_counter.hpp"
#include "react/formation/formation_error.hpp"

namespace react::formation {
namespace {

long allocations() { return test::heap_allocations(); }

TEST(FormationErrorAllocation, CountingWorks) {
  const long before = allocations();
  const Eigen::MatrixXd heap = Eigen::MatrixXd::Ones(16, 16);
  EXPECT_GT(allocations(), before);
  EXPECT_EQ(heap.sum(), 256.0);
}

TEST(FormationErrorAllocation, EvaluationDoesNotAllocate) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  for (const LaplacianKind kind : {LaplacianKind::kPlain, LaplacianKind::kNormalized}) {
    for (const int n : {1, 2, 7, 30}) {
      Positions desired(2, n), p(2, n), gradient(2, n);
      for (int u = 0; u < n; ++u) {
        desired.col(u) << uniform(rng), uniform(rng);
        p.col(u) << uniform(rng), uniform(rng);
      }
      const FormationError error(desired, {kind, 1.5});
      const Positions together = Positions::Zero(2, n);
      double sum = 0.0;
      const long before = allocations();
      for (int i = 0; i < 100; ++i) {
        sum += error.value(p);
        sum += error.value_and_gradient(p, gradient);
        sum += error.value_and_gradient(together, gradient);
      }
      EXPECT_EQ(allocations(), before) << to_string(kind) << " N=" << n;
      EXPECT_TRUE(std::isfinite(sum));
    }
  }
}

}  // namespace
}  // namespace react::formation
