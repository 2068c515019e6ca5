#include "common/lstm_policy.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include <Eigen/Core>

#include "common/detmath.h"
#include "common/es_seeds.h"
#include "common/float_maps.h"
#include "common/noise.h"

namespace strider::common {
namespace {

float Sigmoid(float v) { return 0.5f + 0.5f * DetTanh(0.5f * v); }

}  // namespace

MlpShape LstmHeadShape(const LstmShape& shape) {
  return MlpShape{.input = shape.input + shape.cell,
                  .hidden = shape.head_hidden,
                  .output = shape.output,
                  .hidden_unit = shape.hidden_unit,
                  .output_unit = shape.output_unit};
}

LstmPolicy::LstmPolicy(LstmShape shape)
    : shape_(std::move(shape)),
      conv_(shape_.conv),
      head_(LstmHeadShape(shape_)),
      cell_input_(shape_.conv.layers() > 0 ? shape_.conv.output_size() : shape_.input),
      features_(shape_.conv.layers() > 0 ? static_cast<size_t>(cell_input_) : 0),
      z_(4 * static_cast<size_t>(shape_.cell)),
      head_in_(static_cast<size_t>(shape_.input + shape_.cell)) {
  assert(shape_.input >= 1 && shape_.cell >= 1 && shape_.output >= 1);
  assert(shape_.conv.layers() == 0 || shape_.conv.input_size() == shape_.input);
  num_params_ = head_offset() + head_.num_params();
}

void LstmPolicy::Step(const float* params, const float* input, float* state, float* action) const {
  const int n = shape_.input;
  const int hs = shape_.cell;
  float* h = state;
  float* c = state + hs;
  const float* u = input;
  if (!features_.empty()) {
    conv_.Forward(params + conv_offset(), input, features_.data());
    u = features_.data();
  }
  VecMap z(z_.data(), 4 * hs);
  z.noalias() =
      RowMajorMap(params + wx_offset(), 4 * hs, cell_input_) * ConstVecMap(u, cell_input_);
  z.noalias() += RowMajorMap(params + wh_offset(), 4 * hs, hs) * ConstVecMap(h, hs);
  z += ConstVecMap(params + bias_offset(), 4 * hs);
  for (int k = 0; k < hs; ++k) {
    const float i = Sigmoid(z_[k]);
    const float f = Sigmoid(z_[hs + k]);
    const float g = DetTanh(z_[2 * hs + k]);
    const float o = Sigmoid(z_[3 * hs + k]);
    c[k] = f * c[k] + i * g;
    h[k] = o * DetTanh(c[k]);
  }
  std::copy(input, input + n, head_in_.begin());
  std::copy(h, h + hs, head_in_.begin() + n);
  head_.Forward(params + head_offset(), head_in_.data(), action);
}

std::vector<float> LstmPolicy::InitParams(uint64_t seed) const {
  std::vector<float> p(static_cast<size_t>(num_params_));
  const auto cell_weights = static_cast<size_t>(bias_offset());
  NoiseSource(seed).Fill(0, 0, p.data(), cell_weights);
  conv_.ScaleInit(p.data() + conv_offset());
  const float sx = 1.0f / std::sqrt(static_cast<float>(cell_input_));  // sqrt: correctly rounded
  const float sh = 1.0f / std::sqrt(static_cast<float>(shape_.cell));
  for (int k = wx_offset(); k < wh_offset(); ++k) p[k] *= sx;
  for (int k = wh_offset(); k < bias_offset(); ++k) p[k] *= sh;
  std::fill(p.begin() + bias_offset(), p.begin() + head_offset(), 0.0f);
  std::fill(p.begin() + bias_offset() + shape_.cell, p.begin() + bias_offset() + 2 * shape_.cell,
            1.0f);
  const std::vector<float> head = head_.InitParams(SplitMix64(seed));
  std::copy(head.begin(), head.end(), p.begin() + head_offset());
  return p;
}

std::vector<float> LstmFromMlp(const LstmPolicy& lstm, const std::vector<float>& lstm_init,
                               const Mlp& mlp, const float* mlp_params) {
  const LstmShape& s = lstm.shape();
  const MlpShape& m = mlp.shape();
  if (m.input != s.input || m.hidden != s.head_hidden || m.output != s.output ||
      m.hidden_unit != s.hidden_unit || m.output_unit != s.output_unit ||
      static_cast<int>(lstm_init.size()) != lstm.num_params()) {
    return {};
  }
  std::vector<float> p = lstm_init;
  const int n = s.input;
  const int hs = s.cell;
  const int out0 = m.hidden.empty() ? m.output : m.hidden[0];
  float* head = p.data() + lstm.head_offset();
  // First layer: W (out0 x n) becomes (out0 x (n + H)) with zero h-columns.
  for (int o = 0; o < out0; ++o) {
    std::copy(mlp_params + o * n, mlp_params + (o + 1) * n, head + o * (n + hs));
    std::fill(head + o * (n + hs) + n, head + (o + 1) * (n + hs), 0.0f);
  }
  // Its biases and every later layer are the same floats in the same order.
  const int mlp_rest = mlp.num_params() - out0 * n;
  std::copy(mlp_params + out0 * n, mlp_params + out0 * n + mlp_rest, head + out0 * (n + hs));
  return p;
}

}  // namespace strider::common
