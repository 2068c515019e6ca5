#include "common/es.h"

#include <cassert>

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
  std::vector<float> eps(dim);
  for (size_t i = 0; i < n; ++i) {
    const double w = static_cast<double>(ranks[i]) - static_cast<double>(ranks[n + i]);
    noise.Fill(generation, i, eps.data(), dim);
    for (size_t j = 0; j < dim; ++j) acc[j] += w * static_cast<double>(eps[j]);
  }
  const double count = static_cast<double>(2 * n);  // OpenAI: g /= returns.size
  for (size_t j = 0; j < dim; ++j) {
    acc[j] = -(acc[j] / count) + o.l2_coeff * static_cast<double>(params[j]);
  }
  return acc;
}

}  // namespace strider::common
