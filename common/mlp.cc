#include "common/mlp.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include <Eigen/Core>

#include "common/float_maps.h"
#include "common/noise.h"

namespace strider::common {

Mlp::Mlp(MlpShape shape) : shape_(std::move(shape)) {
  widths_.push_back(shape_.input);
  widths_.insert(widths_.end(), shape_.hidden.begin(), shape_.hidden.end());
  widths_.push_back(shape_.output);
  for (size_t l = 0; l < widths_.size(); ++l) {
    assert(widths_[l] >= 1);
    max_width_ = std::max(max_width_, widths_[l]);
    if (l > 0) num_params_ += widths_[l] * widths_[l - 1] + widths_[l];
  }
  scratch_.assign(2 * static_cast<size_t>(max_width_), 0.0f);
}

void Mlp::Forward(const float* params, const float* input, float* output) const {
  const float* x = input;
  const size_t n_layers = widths_.size() - 1;
  for (size_t l = 0; l < n_layers; ++l) {
    const int in = widths_[l];
    const int out = widths_[l + 1];
    // Hidden layers ping-pong between the two scratch halves; the last writes
    // the caller's output directly.
    float* y = (l + 1 == n_layers) ? output : scratch_.data() + (l % 2) * max_width_;
    const RowMajorMap w(params, out, in);
    const ConstVecMap b(params + static_cast<size_t>(out) * in, out);
    VecMap yv(y, out);
    if (out > 1) {
      yv.noalias() = w * ConstVecMap(x, in);
    } else {
      // Eigen turns a one-row product into a dot product, whose vectorised
      // reduction peels to the data's alignment: sum in index order instead.
      float acc = 0.0f;
      for (int i = 0; i < in; ++i) acc += params[i] * x[i];
      y[0] = acc;
    }
    yv += b;
    ApplyUnit(l + 1 == n_layers ? shape_.output_unit : shape_.hidden_unit, y, out);
    params += static_cast<size_t>(out) * in + out;
    x = y;
  }
}

std::vector<float> Mlp::InitParams(uint64_t seed) const {
  std::vector<float> p(static_cast<size_t>(num_params_));
  NoiseSource(seed).Fill(0, 0, p.data(), p.size());
  size_t off = 0;
  for (size_t l = 0; l + 1 < widths_.size(); ++l) {
    const size_t in = static_cast<size_t>(widths_[l]);
    const size_t out = static_cast<size_t>(widths_[l + 1]);
    const float scale = 1.0f / std::sqrt(static_cast<float>(in));  // sqrt: correctly rounded
    for (size_t k = 0; k < out * in; ++k) p[off + k] *= scale;
    std::fill(p.begin() + static_cast<std::ptrdiff_t>(off + out * in),
              p.begin() + static_cast<std::ptrdiff_t>(off + out * in + out), 0.0f);
    off += out * in + out;
  }
  return p;
}

}  // namespace strider::common
