// A fully connected network in double over one block of a flat parameter
// vector, forward and backward by hand on Eigen: the actor-critic's policy
// mean, LSTM head and value networks (common/actor_critic.h).
//
// Layout of the block (common::Mlp's): layer by layer, W (out x in,
// row-major) then b. Every hidden layer has the net's hidden unit (tanh or
// leaky ReLU, common/units.h); the output layer's unit (tanh, softsign or
// linear) the caller gives. Rows of the input are independent samples.
//
// Thread-safety: const methods only; scratch lives in the caller's vectors.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "common/noise.h"
#include "common/units.h"

namespace strider::common {

// `unit` applied to every entry of z, in double.
Eigen::MatrixXd ApplyUnit(Unit unit, const Eigen::MatrixXd& z);
// d unit(v) / d v at every entry, from the unit's output y = unit(v) (each
// of these units' slope is a function of its output): tanh 1 - y^2,
// softsign (1 - |y|)^2, leaky ReLU 1 or 0.1 by y's sign, linear 1.
Eigen::ArrayXXd UnitSlope(Unit unit, const Eigen::MatrixXd& y);

class DenseNet {
 public:
  DenseNet() = default;
  // widths: input, hidden..., output (each >= 1); the block starts at
  // `offset`; `hidden_unit` on every hidden layer.
  DenseNet(std::vector<int> widths, int offset, Unit hidden_unit = Unit::kTanh);

  const std::vector<int>& widths() const { return widths_; }
  int offset() const { return offset_; }
  int size() const { return size_; }  // parameters in the block
  int input() const { return widths_.front(); }

  // acts: the input, then every layer's output (rows x width), the last
  // through `output_unit`.
  void Forward(const std::vector<double>& p, const Eigen::MatrixXd& x, Unit output_unit,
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
  Unit hidden_unit_ = Unit::kTanh;
  int size_ = 0;
};

}  // namespace strider::common
