// A fully connected network over a flat float parameter vector: the policy
// that ES perturbs as one vector and that workers evaluate per step.
//
// Parameter layout (num_params() floats): for each layer l = 0..L-1 in order
// (input -> hidden[0] -> ... -> hidden[k-1] -> output), the weights W_l
// (out_l x in_l, row-major: W_l[o][i] at offset_l + o * in_l + i), then the
// biases b_l (out_l floats). y_l = u(W_l y_{l-1} + b_l), with u the shape's
// hidden unit on the hidden layers and its output unit on the last
// (common/units.h; both DetTanh by default, config keys `activation` and
// `mean_output`): with tanh or softsign the actions lie in [-1, 1].
//
// Determinism: the products are Eigen 3.4 row-major GEMV over Maps, whose
// summation order depends only on the sizes and the compile-time SIMD width
// (SSE2 on baseline x86-64), not on the data's alignment (unaligned loads, no
// peeling; tests/common/mlp_test.cc checks shifted copies agree bit for bit; a
// one-row layer, which Eigen would reduce as an alignment-peeled dot product,
// is summed in index order instead). With -ffp-contract=off and DetTanh,
// Forward is the same bits on every x86-64 machine running the same build
// (building with -march=native or another Eigen version may change them;
// tests/common/mlp_test.cc pins them; leaky ReLU and softsign are exact IEEE
// operations, so they keep this). It is not the naive loop's order, so it
// agrees with a hand-written loop only to rounding.
//
// Thread-safety: Forward writes a per-object scratch buffer, so an Mlp must
// not be used by two threads at once; give each thread its own Mlp (they are
// cheap: the parameters live outside). All other members are const-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "common/units.h"

namespace strider::common {

struct MlpShape {
  int input = 24;
  std::vector<int> hidden = {40, 40};
  int output = 4;
  Unit hidden_unit = Unit::kTanh;  // on every hidden layer
  Unit output_unit = Unit::kTanh;  // on the output layer
};

class Mlp {
 public:
  // Every width must be >= 1 (asserted: shapes come from code, not input).
  explicit Mlp(MlpShape shape);

  int num_params() const { return num_params_; }
  const MlpShape& shape() const { return shape_; }

  // params: num_params() floats in the layout above; input: shape().input
  // floats; output: shape().output floats (may not alias input). Allocates
  // nothing. Not thread-safe per object (see above).
  void Forward(const float* params, const float* input, float* output) const;

  // Deterministic initialisation: NoiseSource(seed).Fill(0, 0, ...) over all
  // num_params() slots, each weight of layer l scaled by 1/sqrt(in_l) (the
  // float nearest), biases 0. Use a seed distinct from the ES noise seed, or
  // the initial weights equal perturbation 0 of generation 0.
  std::vector<float> InitParams(uint64_t seed) const;

 private:
  MlpShape shape_;
  std::vector<int> widths_;  // input, hidden..., output
  int num_params_ = 0;
  int max_width_ = 0;
  mutable std::vector<float> scratch_;  // two activation buffers of max_width_
};

}  // namespace strider::common
