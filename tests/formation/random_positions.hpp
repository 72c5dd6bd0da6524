#pragma once

#include <random>

#include "react/formation/laplacian.hpp"

namespace react::formation::testing {

// n positions uniform in [-half_extent, half_extent]^2.
inline Positions random_positions(int n, std::mt19937& rng, double half_extent) {
  std::uniform_real_distribution<double> uniform(-half_extent, half_extent);
  Positions p(2, n);
  for (int u = 0; u < n; ++u) {
    p(0, u) = uniform(rng);
    p(1, u) = uniform(rng);
  }
  return p;
}

}  // namespace react::formation::testing
