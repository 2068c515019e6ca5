// The convolutions of common/conv_stack.h (the same ConvShape, layout and
// function) in double, forward and backward by hand on Eigen, over one block
// of a flat parameter vector: the A3C recurrent actor's feature extractor
// before its LSTM cell (common/actor_critic.h). Rows of the input are
// independent samples (every step of every sequence of a batch at once: the
// convolutions hold no state, so their gradient through time is the sum of
// each step's).
//
// Each layer is one matrix product: the input's patches (rows * L_out x
// C_in K, patch (r, j) holding x_r[c][j + k - P] at column c K + k, zeros
// outside) times W^T (C_in K x C_out), so W's row-major block is used as it
// is laid out; the backward pass multiplies the same patches by the output's
// gradient and scatters the patches' gradient back onto the input.
//
// Thread-safety: const methods only; scratch lives in the caller's vectors.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "common/conv_stack.h"
#include "common/noise.h"

namespace strider::common {

class ConvNet {
 public:
  ConvNet() = default;
  // `shape` as ConvStack's; its block starts at `offset`.
  ConvNet(ConvShape shape, int offset);

  const ConvShape& shape() const { return shape_; }
  int layers() const { return shape_.layers(); }
  int offset() const { return offset_; }
  int size() const { return shape_.num_params(); }
  int output_size() const { return shape_.output_size(); }

  // acts: the input (rows x input_size()), then every layer's output after
  // its leaky ReLU (rows x C_l L_l, channel-major).
  void Forward(const std::vector<double>& p, const Eigen::MatrixXd& x,
               std::vector<Eigen::MatrixXd>* acts) const;
  // Adds d loss / d (the block's parameters) to grad (all num_params), given
  // d loss / d the last layer's output (rows x output_size()) and Forward's
  // `acts`. The input's own gradient is not needed (it is the observation).
  void Backward(const std::vector<double>& p, const std::vector<Eigen::MatrixXd>& acts,
                Eigen::MatrixXd d_out, std::vector<double>* grad) const;

  // Weights ~ N(0, 2 / (C_in K)) from noise.Fill(0, *block, ...), one block
  // number per layer (incremented), biases 0. p points at the whole vector.
  void Init(const NoiseSource& noise, uint64_t* block, float* p) const;

 private:
  int LayerOffset(int l) const;

  ConvShape shape_;
  int offset_ = 0;
};

}  // namespace strider::common
