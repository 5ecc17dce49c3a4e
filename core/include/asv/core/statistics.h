// Sample statistics used by reports and benchmarks.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace asv {

// The q-quantile (q in [0, 1]) of the samples with linear interpolation between
// closest ranks (numpy's default); 0 for no samples. Percentile(v, 0.5) is the median.
inline double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// The median (the mean of the two middle samples for an even count); 0 for no samples.
inline double Median(std::vector<double> v) { return Percentile(std::move(v), 0.5); }

}  // namespace asv
