// The Evolution Strategies update direction from one generation's returns,
// in OpenAI-ES's form (Salimans et al. 2017, antithetic sampling, centred
// ranks, weight decay):
//
//   eps_i    = noise.Fill(generation, i, ., params.size()),   i = 0..n-1
//   returns_pos[i], returns_neg[i] = returns of theta + sigma eps_i and
//                                    theta - sigma eps_i
//   r        = CenteredRanks(returns_pos ++ returns_neg)   (2n values, pos first)
//   w_i      = r[i] - r[n + i]
//   g        = (1 / (2n)) sum_i w_i eps_i                  (ascent direction)
//   result   = -g + l2_coeff * theta                       (to MINIMISE, e.g. Adam)
//
// As in OpenAI's code, g is not divided by sigma: Adam is invariant to the
// gradient's scale, and sigma only sets the perturbation size.
//
// Determinism: everything in double, each component summed over i = 0..n-1
// in that order whatever the caller's threading, eps regenerated from the
// counter-based NoiseSource; so the same inputs give the same bits anywhere.
//
// Thread-safety: pure function of its arguments (NoiseSource is immutable).
#pragma once

#include <cstdint>
#include <vector>

#include "common/noise.h"

namespace strider::common {

struct EsOptions {
  double sigma = 0.02;  // perturbation scale (used by the workers; not in the formula above)
  double l2_coeff = 0.005;
  // Threads that share the work, each over its own range of parameters; the
  // result is the same bits for any value (each component's sum over i keeps
  // its order). The coordinator uses every core: its workers are idle while
  // it updates, waiting for the next generation.
  int threads = 1;
};

// Requires returns_pos.size() == returns_neg.size() >= 1 (asserted: the
// coordinator collects one pair of returns per index it handed out). Returns
// params.size() doubles. Costs O(n * params.size()) time and
// O(params.size()) memory.
std::vector<double> EsGradient(const NoiseSource& noise, uint64_t generation,
                               const std::vector<double>& returns_pos,
                               const std::vector<double>& returns_neg,
                               const std::vector<float>& params, const EsOptions& o);

}  // namespace strider::common
