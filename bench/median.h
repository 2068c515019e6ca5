// The median of a sample (mean of the middle two for an even count; 0 for
// none): what every benchmark reports over its repetitions.
#pragma once

#include <algorithm>
#include <vector>

namespace strider::bench {

inline double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace strider::bench
