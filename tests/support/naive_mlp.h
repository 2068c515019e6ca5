// common::Mlp's layout and maths written out plainly, in double, for the
// tests that check a network's head against it (tests/common/lstm_policy_test.cc,
// tests/common/conv_stack_test.cc): each layer's weights (out x in, row by
// row) then its biases.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "common/units.h"

namespace strider::testing {

inline double NaiveUnit(common::Unit u, double v) {
  switch (u) {
    case common::Unit::kTanh:
      return std::tanh(v);
    case common::Unit::kLeakyRelu:
      return v > 0 ? v : 0.1 * v;
    case common::Unit::kSoftsign:
      return v / (1 + std::abs(v));
    case common::Unit::kLinear:
      break;
  }
  return v;
}

// The layers of `widths` (the input's first) stored from p on `x`: `hidden`
// after every layer but the last, `output` after the last.
inline std::vector<double> NaiveMlp(const float* p, const std::vector<int>& widths,
                                    std::vector<double> x, common::Unit hidden,
                                    common::Unit output) {
  size_t off = 0;
  for (size_t l = 0; l + 1 < widths.size(); ++l) {
    const int in = widths[l], w = widths[l + 1];
    std::vector<double> next(static_cast<size_t>(w));
    for (int o = 0; o < w; ++o) {
      double acc = p[off + static_cast<size_t>(w * in + o)];
      for (int i = 0; i < in; ++i) acc += static_cast<double>(p[off + o * in + i]) * x[i];
      next[o] = NaiveUnit(l + 2 == widths.size() ? output : hidden, acc);
    }
    off += static_cast<size_t>(w * in + w);
    x = next;
  }
  return x;
}

}  // namespace strider::testing
