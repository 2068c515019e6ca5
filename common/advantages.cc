#include "common/advantages.h"

#include <cassert>
#include <cmath>

namespace strider::common {

Advantages ComputeAdvantages(const std::vector<double>& rewards, const std::vector<double>& values,
                             const std::vector<bool>& dones, double bootstrap_value,
                             const AdvantageOptions& o) {
  const size_t n = rewards.size();
  assert(values.size() == n && dones.size() == n);
  Advantages out;
  out.advantages.assign(n, 0.0);
  out.returns.assign(n, 0.0);
  double next_value = bootstrap_value;
  double next_adv = 0.0;
  for (size_t t = n; t-- > 0;) {
    const double live = dones[t] ? 0.0 : 1.0;
    const double delta = rewards[t] + o.gamma * next_value * live - values[t];
    next_adv = delta + o.gamma * o.lambda * live * next_adv;
    out.advantages[t] = next_adv;
    out.returns[t] = next_adv + values[t];
    next_value = values[t];
  }
  return out;
}

void NormalizeAdvantages(std::vector<double>& a) {
  if (a.empty()) return;
  double mean = 0;
  for (double x : a) mean += x;
  mean /= static_cast<double>(a.size());
  double var = 0;
  for (double x : a) var += (x - mean) * (x - mean);
  const double sd = std::sqrt(var / static_cast<double>(a.size()));
  if (sd < 1e-8) return;
  for (double& x : a) x = (x - mean) / sd;
}

}  // namespace strider::common
