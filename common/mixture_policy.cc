#include "common/mixture_policy.h"

#include <algorithm>
#include <cassert>
#include <utility>

#include "common/es_seeds.h"

namespace strider::common {

MlpShape MixtureGateShape(const MixtureShape& shape) {
  return MlpShape{.input = shape.expert.input, .hidden = {shape.gate_hidden}, .output = 1};
}

MixturePolicy::MixturePolicy(MixtureShape shape)
    : shape_(std::move(shape)),
      expert_(shape_.expert),
      gate_(MixtureGateShape(shape_)),
      xb_(static_cast<size_t>(shape_.expert.input)),
      actions_(2 * static_cast<size_t>(shape_.expert.output)) {
  assert(shape_.gate_hidden >= 1);
  num_params_ = gate_offset() + gate_.num_params();
}

float MixturePolicy::Gate(const float* params, const float* input) const {
  float t = 0;
  gate_.Forward(params + gate_offset(), input, &t);
  return 0.5f + 0.5f * t;
}

void MixturePolicy::Step(const float* params, const float* input, float* state,
                         float* action) const {
  const int n = shape_.expert.input;
  const int m = shape_.expert.output;
  const float* scale = params + scale_offset();
  const float* shift = params + shift_offset();
  for (int i = 0; i < n; ++i) xb_[i] = std::clamp(input[i] * scale[i] + shift[i], -5.0f, 5.0f);
  float* a = actions_.data();
  float* b = actions_.data() + m;
  expert_.Step(params, input, state, a);
  expert_.Step(params + b_offset(), xb_.data(), state + expert_.state_size(), b);
  const float g = Gate(params, input);
  for (int k = 0; k < m; ++k) action[k] = a[k] + g * (b[k] - a[k]);
}

std::vector<float> MixturePolicy::InitParams(uint64_t seed) const {
  std::vector<float> p(static_cast<size_t>(num_params_));
  const std::vector<float> a = expert_.InitParams(seed);
  const std::vector<float> b = expert_.InitParams(SplitMix64(seed));
  const std::vector<float> g = gate_.InitParams(SplitMix64(seed ^ 0x6761746500000000ull));
  std::copy(a.begin(), a.end(), p.begin());
  std::copy(b.begin(), b.end(), p.begin() + b_offset());
  std::fill(p.begin() + scale_offset(), p.begin() + shift_offset(), 1.0f);
  std::fill(p.begin() + shift_offset(), p.begin() + gate_offset(), 0.0f);
  std::copy(g.begin(), g.end(), p.begin() + gate_offset());
  return p;
}

void SetExpertBNormalization(const MixturePolicy& mixture, const std::vector<float>& mean_a,
                             const std::vector<float>& std_a, const std::vector<float>& mean_b,
                             const std::vector<float>& std_b, float* params) {
  const int n = mixture.shape().expert.input;
  const size_t d = mean_a.size();
  assert(d > 0 && n % static_cast<int>(d) == 0 && std_a.size() == d && mean_b.size() == d &&
         std_b.size() == d);
  // A history input stacks n / d observations: the same transform for each.
  for (int i = 0; i < n; ++i) {
    const size_t j = static_cast<size_t>(i) % d;
    params[mixture.scale_offset() + i] = std_a[j] / std_b[j];
    params[mixture.shift_offset() + i] = (mean_a[j] - mean_b[j]) / std_b[j];
  }
}

}  // namespace strider::common
