// A stack of 1-D convolutions, each followed by a leaky ReLU (slope 0.1,
// common/units.h), over one block of a flat float parameter vector: the
// feature extractor an LSTM policy may put before its cell (config keys
// `conv` and `conv_kernels`; dgriff777/a3c_continuous's A3C_CONV). ConvShape
// is its geometry, shared with the A3C's double version (common/conv_net.h).
//
// Input: `channels` x `length` floats, channel-major (x[c][j] at c * length
// + j): the history-stacked observation seen as one channel per frame, oldest
// first, of 24 features each. Layer l has C_l output channels and a kernel
// of K_l, stride 1 and zero padding P_l = K_l / 2 on both sides, so
//   L_{l+1} = L_l + 2 P_l - K_l + 1          (L_l for an odd K_l, L_l + 1 for an even one)
//   y[o][j] = LeakyRelu((sum over c, k of W[o][c][k] x[c][j + k - P_l]) + b[o])
// with x outside [0, L_l) read as 0. The output is C_last x L_last floats,
// channel-major (what PyTorch's view(N, -1) of a Conv1d's output holds). With
// 4 frames and conv = [32, 32, 64, 64], conv_kernels = [3, 3, 2, 1] the
// lengths are 24, 24, 25, 25: 1600 features.
//
// Parameter layout (num_params() floats): layer by layer, W (C_out x C_in x
// K, W[o][c][k] at o C_in K + c K + k, PyTorch's Conv1d weight order), then
// b (C_out).
//
// Determinism: plain loops, every output summed in one fixed order (c, then
// k, ascending, from 0; then the bias added), -ffp-contract=off: the loops
// only vectorise across independent outputs, never within a sum, so Forward
// is the same bits on every x86-64 machine running the same build
// (tests/common/conv_stack_test.cc pins them).
//
// Thread-safety: Forward writes a per-object scratch buffer (one ConvStack
// per thread); everything else is const-safe.
#pragma once

#include <cstdint>
#include <vector>

namespace strider::common {

struct ConvShape {
  int channels = 1;               // input channels: the frames of the history
  int length = 24;                // input length: the features of a frame
  std::vector<int> filters = {};  // output channels of each layer; empty = no convolution
  std::vector<int> kernels = {};  // kernel width of each layer (as many as filters)

  int layers() const { return static_cast<int>(filters.size()); }
  int input_size() const { return channels * length; }
  // Layer l's input channels and length (l = layers() gives the output's).
  int channels_in(int l) const { return l == 0 ? channels : filters[l - 1]; }
  int length_in(int l) const {
    int n = length;
    for (int k = 0; k < l; ++k) n += 2 * (kernels[k] / 2) - kernels[k] + 1;
    return n;
  }
  int output_size() const { return channels_in(layers()) * length_in(layers()); }
  int layer_params(int l) const {
    const int out = filters[l];
    return out * channels_in(l) * kernels[l] + out;
  }
  int num_params() const {
    int n = 0;
    for (int l = 0; l < layers(); ++l) n += layer_params(l);
    return n;
  }
};

class ConvStack {
 public:
  // channels, length, every filter and kernel >= 1, as many kernels as
  // filters (asserted: shapes come from validated configs).
  explicit ConvStack(ConvShape shape);

  const ConvShape& shape() const { return shape_; }
  int num_params() const { return shape_.num_params(); }
  int output_size() const { return shape_.output_size(); }

  // params: num_params() floats; input: shape().input_size(); output:
  // output_size() floats (may not alias input). Allocates nothing. With no
  // layers, copies the input.
  void Forward(const float* params, const float* input, float* output) const;

  // Initialisation of a block p that holds N(0, 1) draws: each layer's
  // weights scaled by sqrt(2 / (C_in K)) (the float nearest; He's scale,
  // which the source reaches with its leaky-ReLU gain), biases set to 0.
  void ScaleInit(float* p) const;

 private:
  ConvShape shape_;
  int max_size_ = 0;
  mutable std::vector<float> scratch_;  // two layer outputs of max_size_
};

}  // namespace strider::common
