#include "common/ranks.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace strider::common {

std::vector<float> CenteredRanks(const std::vector<double>& returns) {
  const size_t n = returns.size();
  std::vector<float> out(n, 0.0f);
  if (n < 2) return out;
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  // A strict weak order even with NaNs (NaN below all); stable_sort keeps
  // equal returns in index order.
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const bool a_nan = std::isnan(returns[a]);
    const bool b_nan = std::isnan(returns[b]);
    if (a_nan || b_nan) return a_nan && !b_nan;
    return returns[a] < returns[b];
  });
  const double denom = static_cast<double>(n - 1);
  for (size_t r = 0; r < n; ++r) {
    out[order[r]] = static_cast<float>(static_cast<double>(r) / denom - 0.5);
  }
  return out;
}

}  // namespace strider::common
