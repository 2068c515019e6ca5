#include "common/conv_stack.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include "common/units.h"

namespace strider::common {

ConvStack::ConvStack(ConvShape shape) : shape_(std::move(shape)) {
  assert(shape_.channels >= 1 && shape_.length >= 1 &&
         shape_.kernels.size() == shape_.filters.size());
  for (int l = 0; l <= shape_.layers(); ++l) {
    if (l < shape_.layers()) assert(shape_.filters[l] >= 1 && shape_.kernels[l] >= 1);
    max_size_ = std::max(max_size_, shape_.channels_in(l) * shape_.length_in(l));
  }
  scratch_.assign(2 * static_cast<size_t>(max_size_), 0.0f);
}

void ConvStack::Forward(const float* params, const float* input, float* output) const {
  const int layers = shape_.layers();
  if (layers == 0) {
    std::copy(input, input + shape_.input_size(), output);
    return;
  }
  const float* x = input;
  for (int l = 0; l < layers; ++l) {
    const int cin = shape_.channels_in(l), lin = shape_.length_in(l);
    const int cout = shape_.filters[l], kw = shape_.kernels[l];
    const int lout = shape_.length_in(l + 1), pad = kw / 2;
    float* y = l + 1 == layers ? output : scratch_.data() + static_cast<size_t>(l % 2) * max_size_;
    const float* w = params;
    const float* b = params + static_cast<size_t>(cout) * cin * kw;
    for (int o = 0; o < cout; ++o) {
      float* yo = y + static_cast<size_t>(o) * lout;
      std::fill(yo, yo + lout, 0.0f);
      for (int c = 0; c < cin; ++c) {
        const float* xc = x + static_cast<size_t>(c) * lin;
        for (int k = 0; k < kw; ++k) {
          const float wk = w[(static_cast<size_t>(o) * cin + c) * kw + k];
          // Output j reads input j + k - pad; only the j that land in [0, lin).
          const int lo = std::max(0, pad - k), hi = std::min(lout, lin + pad - k);
          for (int j = lo; j < hi; ++j) yo[j] += wk * xc[j + k - pad];
        }
      }
      for (int j = 0; j < lout; ++j) yo[j] = LeakyRelu(yo[j] + b[o]);
    }
    params += shape_.layer_params(l);
    x = y;
  }
}

void ConvStack::ScaleInit(float* p) const {
  for (int l = 0; l < shape_.layers(); ++l) {
    const int fan_in = shape_.channels_in(l) * shape_.kernels[l];
    const int weights = shape_.filters[l] * fan_in;
    const float scale = std::sqrt(2.0f / static_cast<float>(fan_in));  // sqrt: correctly rounded
    for (int k = 0; k < weights; ++k) p[k] *= scale;
    std::fill(p + weights, p + shape_.layer_params(l), 0.0f);
    p += shape_.layer_params(l);
  }
}

}  // namespace strider::common
