// A fully connected tanh network in double over one block of a flat
// parameter vector, forward and backward by hand on Eigen: the actor-critic's
// policy mean, LSTM head and value networks (common/actor_critic.h).
//
// Layout of the block (common::Mlp's): layer by layer, W (out x in,
// row-major) then b. Every hidden layer is tanh; the output layer is tanh or
// linear (the caller says which). Rows of the input are independent samples.
//
// Thread-safety: const methods only; scratch lives in the caller's vectors.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "common/noise.h"

namespace strider::common {

class DenseNet {
 public:
  DenseNet() = default;
  // widths: input, hidden..., output (each >= 1); the block starts at `offset`.
  DenseNet(std::vector<int> widths, int offset);

  const std::vector<int>& widths() const { return widths_; }
  int offset() const { return offset_; }
  int size() const { return size_; }  // parameters in the block
  int input() const { return widths_.front(); }

  // acts: the input, then every layer's output (rows x width).
  void Forward(const std::vector<double>& p, const Eigen::MatrixXd& x, bool tanh_output,
               std::vector<Eigen::MatrixXd>* acts) const;
  // Adds d loss / d (the block's parameters) to grad (all num_params), given
  // d loss / d the output layer's pre-activation and Forward's `acts`. With
  // d_input non-null, also d loss / d the input (rows x input()).
  void Backward(const std::vector<double>& p, const std::vector<Eigen::MatrixXd>& acts,
                Eigen::MatrixXd d_out, std::vector<double>* grad, Eigen::MatrixXd* d_input) const;

  // Weights ~ N(0, 1/fan_in) from noise.Fill(0, *block, ...), one block
  // number per layer (incremented), biases 0, the output layer's weights
  // also scaled by output_scale. p points at the whole vector.
  void Init(const NoiseSource& noise, uint64_t* block, double output_scale, float* p) const;

 private:
  std::vector<int> widths_;
  int offset_ = 0;
  int size_ = 0;
};

}  // namespace strider::common
