#include "common/es.h"

#include <algorithm>
#include <cassert>
#include <thread>

#include "common/ranks.h"

namespace strider::common {

std::vector<double> EsGradient(const NoiseSource& noise, uint64_t generation,
                               const std::vector<double>& returns_pos,
                               const std::vector<double>& returns_neg,
                               const std::vector<float>& params, const EsOptions& o) {
  const size_t n = returns_pos.size();
  assert(n >= 1 && returns_neg.size() == n);
  std::vector<double> all(returns_pos);
  all.insert(all.end(), returns_neg.begin(), returns_neg.end());
  const std::vector<float> ranks = CenteredRanks(all);

  const size_t dim = params.size();
  std::vector<double> acc(dim, 0.0);
  const double count = static_cast<double>(2 * n);  // OpenAI: g /= returns.size
  // Components [begin, end): their noise slices, summed over i in order.
  auto range = [&](size_t begin, size_t end) {
    std::vector<float> eps(end - begin);
    for (size_t i = 0; i < n; ++i) {
      const double w = static_cast<double>(ranks[i]) - static_cast<double>(ranks[n + i]);
      noise.FillRange(generation, i, begin, eps.data(), end - begin);
      for (size_t j = begin; j < end; ++j) acc[j] += w * static_cast<double>(eps[j - begin]);
    }
    for (size_t j = begin; j < end; ++j) {
      acc[j] = -(acc[j] / count) + o.l2_coeff * static_cast<double>(params[j]);
    }
  };
  const size_t parts = std::clamp<size_t>(static_cast<size_t>(std::max(o.threads, 1)), 1,
                                          std::max<size_t>(1, dim / 256));
  std::vector<std::thread> pool;
  for (size_t p = 1; p < parts; ++p) {
    pool.emplace_back(range, dim * p / parts, dim * (p + 1) / parts);
  }
  range(0, dim / parts);
  for (auto& t : pool) t.join();
  return acc;
}

}  // namespace strider::common
