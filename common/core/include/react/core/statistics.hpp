#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace react {

// The q-quantile (q in [0, 1]) by the nearest-rank rule: the smallest sample with at least
// q * n samples at or below it (q = 1: the maximum). 0 for no samples. Takes a copy to sort.
inline double percentile(std::vector<double> samples, double q) {
  if (samples.empty()) return 0.0;
  std::sort(samples.begin(), samples.end());
  const auto n = static_cast<double>(samples.size());
  const auto k = static_cast<std::size_t>(std::clamp(std::ceil(q * n) - 1.0, 0.0, n - 1.0));
  return samples[k];
}

}  // namespace react
