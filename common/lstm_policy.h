// A recurrent policy over a flat float parameter vector: optionally a stack
// of 1-D convolutions, then one LSTM cell whose output feeds an MLP head, for
// ES (which perturbs the whole vector) and for the A3C actor's mean (which
// mirrors this layout in double).
//
// One step, input x (n floats), state (h, c) (H floats each, zero at an
// episode's start):
//   u  = Conv(x) (F floats; common/conv_stack.h), or u = x (F = n) without one
//   z  = Wx u + Wh h + b          4H floats, gate blocks in the order [i | f | g | o]
//   i = sig(z_i)  f = sig(z_f)  g = tanh(z_g)  o = sig(z_o)
//   c' = f * c + i * g ;  h' = o * tanh(c')
//   action = Head([x ; h'])       Head: common::Mlp, input n + H
// with sig(v) = 0.5 + 0.5 * DetTanh(0.5 * v) and tanh = DetTanh (no libm).
// The head reads the raw (stacked) input x, not the convolutions' features:
// so an MLP of the same input still fits it (LstmFromMlp), and the head's
// input stays small whatever the convolutions make. Its units are the shape's
// (tanh on every layer by default; common/units.h).
//
// Parameter layout (num_params() floats), offsets in floats:
//   conv_offset() = 0                the convolutions (conv.num_params() floats,
//                                    conv_stack.h's layout; none without them)
//   wx_offset()   = conv params      Wx: 4H x F, row-major: Wx[r][j] at wx_offset() + r * F + j
//   wh_offset()   = wx_offset() + 4H F   Wh: 4H x H, row-major: Wh[r][k] at wh_offset() + r * H + k
//   bias_offset() = wh_offset() + 4H H   b: 4H
//   head_offset() = bias_offset() + 4H, then head().num_params() floats in
//                   common::Mlp's layout (mlp.h); its first layer's columns
//                   0..n-1 read x, columns n..n+H-1 read h'.
// Row r of block q (q = 0 i, 1 f, 2 g, 3 o) is gate q of unit r - q H.
// Without convolutions this is, float for float, the layout (and the bits)
// of the LSTM policy before they existed.
//
// Determinism: as common::Mlp (mlp.h): Eigen row-major GEMV over Maps, whose
// summation order depends only on the sizes (4H >= 4 rows, so never the
// alignment-peeled one-row case), -ffp-contract=off, DetTanh; the
// convolutions as conv_stack.h says. z is summed as (Wx u) + (Wh h) + b in
// that order. The same inputs give the same bits on any thread, copy or
// alignment of the data; tests/common/lstm_policy_test.cc pins them.
//
// Thread-safety: Step writes a per-object scratch buffer, so an LstmPolicy
// must not be used by two threads at once (give each thread its own; the
// parameters and the state live outside). All other members are const-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "common/conv_stack.h"
#include "common/mlp.h"
#include "common/units.h"

namespace strider::common {

struct LstmShape {
  int input = 24;                           // n: floats in x (24 * history)
  int cell = 32;                            // H: floats in h and in c
  std::vector<int> head_hidden = {40, 40};  // the head's hidden layers
  int output = 4;                           // actions
  // Convolutions before the cell: conv.input_size() == input when it has
  // layers; none (the default) feeds x to the cell itself.
  ConvShape conv = {};
  Unit hidden_unit = Unit::kTanh;  // the head's hidden layers
  Unit output_unit = Unit::kTanh;  // the head's output layer
};

class LstmPolicy {
 public:
  // Every width must be >= 1 (asserted: shapes come from code, not input).
  explicit LstmPolicy(LstmShape shape);

  const LstmShape& shape() const { return shape_; }
  int num_params() const { return num_params_; }
  // Floats of the recurrent state: [h (H) | c (H)].
  int state_size() const { return 2 * shape_.cell; }
  // F: the cell's input, the convolutions' output (or n without them).
  int cell_input() const { return cell_input_; }
  int conv_offset() const { return 0; }
  int wx_offset() const { return shape_.conv.num_params(); }
  int wh_offset() const { return wx_offset() + 4 * shape_.cell * cell_input_; }
  int bias_offset() const { return wh_offset() + 4 * shape_.cell * shape_.cell; }
  int head_offset() const { return bias_offset() + 4 * shape_.cell; }
  // The head network (input n + H); its parameters start at head_offset().
  const Mlp& head() const { return head_; }

  // One step. params: num_params() floats; input: n floats; state:
  // state_size() floats [h | c], read and replaced by [h' | c'] (all zero at
  // an episode's start); action: output floats (may not alias the others).
  // Allocates nothing. Not thread-safe per object (see above).
  void Step(const float* params, const float* input, float* state, float* action) const;

  // Deterministic initialisation: NoiseSource(seed).Fill(0, 0, ...) over the
  // convolutions' parameters and the cell's 4H (F + H) weights, one block
  // from offset 0, the convolutions as ConvStack::ScaleInit, Wx scaled by
  // 1/sqrt(F), Wh by 1/sqrt(H) (the floats nearest); b = 0 except the forget block f, which is 1
  // (so that the cell keeps its memory at first); the head is Mlp::InitParams(SplitMix64(seed)) of
  // its shape (another key, so its weights are not the cell's).
  std::vector<float> InitParams(uint64_t seed) const;

 private:
  LstmShape shape_;
  ConvStack conv_;
  Mlp head_;
  int cell_input_ = 0;
  int num_params_ = 0;
  mutable std::vector<float> features_;  // F: the convolutions' output (empty without)
  mutable std::vector<float> z_;         // 4H gate pre-activations
  mutable std::vector<float> head_in_;   // [x ; h'], n + H
};

// MlpShape of the head of `shape`.
MlpShape LstmHeadShape(const LstmShape& shape);

// The parameters of an LSTM policy that acts exactly as the MLP `mlp_params`
// whose shape is LstmHeadShape(lstm.shape()) less the H inputs of h' (same
// input n, hidden layers, output and units): the head's first layer takes the
// MLP's first layer in its x-columns and 0 in its h-columns, the other head
// layers are the MLP's, and the convolutions' and the cell's parameters are
// `lstm_init`'s (num_params() floats, e.g. InitParams). The head then ignores h', so
// every action is the MLP's, bit for bit (tests/common/lstm_policy_test.cc).
// Returns an empty vector if the shapes do not fit.
std::vector<float> LstmFromMlp(const LstmPolicy& lstm, const std::vector<float>& lstm_init,
                               const Mlp& mlp, const float* mlp_params);

}  // namespace strider::common
