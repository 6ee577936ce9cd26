#pragma once
// The one percentile rule of every timing summary (metrics.json's solve-time keys, the CLI's
// bench JSON): nearest rank on the sorted samples, the sample at index min(n − 1, ⌊p·n⌋). So the
// median is t[n/2] (the upper one for even n), p99 is t[⌊0.99 n⌋] and p = 1 gives the maximum.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace mocca {

/// The p-quantile (p in [0, 1]) of samples sorted ascending, by the rule above; `sorted` must
/// not be empty.
inline double percentileOfSorted(const std::vector<double>& sorted, double p) {
  const std::size_t n = sorted.size();
  return sorted[std::min(n - 1, static_cast<std::size_t>(p * static_cast<double>(n)))];
}

}  // namespace mocca
