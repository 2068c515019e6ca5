// Returns and advantages of an n-step rollout for actor-critic updates:
// generalised advantage estimation (Schulman et al. 2016), which with
// lambda = 1 is the plain n-step return minus the value.
//
//   delta_t = r_t + gamma * V(s_{t+1}) * (1 - done_t) - V(s_t)
//   A_t     = delta_t + gamma * lambda * (1 - done_t) * A_{t+1}
//   R_t     = A_t + V(s_t)                         (the value target)
//
// where V(s_T) is `bootstrap_value`, the value of the state after the last
// step (ignored when that step ended the episode). A time-limit truncation
// is not an end: pass done_t = false for it and bootstrap from the value.
#pragma once

#include <vector>

namespace strider::common {

struct AdvantageOptions {
  double gamma = 0.99;   // discount
  double lambda = 0.95;  // GAE; 1 = n-step returns, 0 = one-step TD
};

struct Advantages {
  std::vector<double> advantages;  // A_t
  std::vector<double> returns;     // R_t = A_t + V(s_t)
};

// rewards, values and dones have one entry per step (same length).
Advantages ComputeAdvantages(const std::vector<double>& rewards, const std::vector<double>& values,
                             const std::vector<bool>& dones, double bootstrap_value,
                             const AdvantageOptions& options);

// Shifts and scales to mean 0 and standard deviation 1 (unchanged if the
// spread is below 1e-8).
void NormalizeAdvantages(std::vector<double>& advantages);

}  // namespace strider::common
