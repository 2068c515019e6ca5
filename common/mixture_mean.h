// The mean network of the A3C mixture actor (common/actor_critic.h), in
// double, forward and backward by hand on Eigen over one block of a flat
// parameter vector: ES's MixturePolicy (common/mixture_policy.h), its layout
// float for float and its function computed in double. Rows are
// environments stepped together. One step, input x (n), state h = [hA | hB],
// c = [cA | cB] (H each per expert):
//
//   xB = clamp(x * scale + shift, -5, 5)       elementwise
//   hA', cA' = cellA(x, hA, cA)     aA = HeadA([x ; hA'])
//   hB', cB' = cellB(xB, hB, cB)    aB = HeadB([xB ; hB'])
//   t = Gate(x)  (n -> gate_hidden -> 1, tanh on every layer),  g = (1 + t) / 2
//   mean = aA + g * (aB - aA)
//
// Each expert is an LSTM cell (common/lstm_cell.h) and a DenseNet head with
// the given hidden and output units (the ES mixture's are tanh).
//
// Block layout (size() doubles from offset()), MixturePolicy's:
//   [A: Wx 4H x n][Wh 4H x H][b 4H][HeadA] [B: the same] [scale n][shift n][Gate]
// each head and the gate in common::Mlp's layout (DenseNet's).
//
// What learns: every block. scale and shift too (ES perturbs them as any
// other parameter; they map A's normalisation onto B's): d xB / d(x * scale
// + shift) is 1 strictly inside (-5, 5) and 0 where the clamp holds it. The
// gradient goes back through time over each sequence, truncated at its start
// (the initial state is a constant) and at the episode ends inside it, in
// both experts.
//
// Thread-safety: const methods only; traces live with the caller.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "common/dense_net.h"
#include "common/lstm_cell.h"
#include "common/noise.h"
#include "common/units.h"

namespace strider::common {

struct MixtureMeanShape {
  int input = 24;                           // n
  int cell = 32;                            // H: each expert's
  std::vector<int> head_hidden = {40, 40};  // each expert head's hidden layers
  int output = 4;                           // actions
  int gate_hidden = 16;                     // the gate's one hidden layer
  Unit hidden_unit = Unit::kTanh;           // the heads' hidden layers
  Unit output_unit = Unit::kTanh;           // the heads' output layers
};

class MixtureMean {
 public:
  MixtureMean() = default;
  // Every width >= 1; the block starts at `offset`.
  MixtureMean(MixtureMeanShape shape, int offset);

  const MixtureMeanShape& shape() const { return shape_; }
  int offset() const { return offset_; }
  int size() const { return size_; }
  int state_size() const { return 2 * shape_.cell; }  // columns of h (and of c): [A | B]
  int expert_size() const { return cell_a_.num_params() + head_a_.size(); }
  int b_offset() const { return offset_ + expert_size(); }  // absolute, as the rest
  int scale_offset() const { return offset_ + 2 * expert_size(); }
  int shift_offset() const { return scale_offset() + shape_.input; }
  int gate_offset() const { return shift_offset() + shape_.input; }

  // Each expert as LstmCell::Init then its head as DenseNet::Init with the
  // output layer scaled by 0.01 (A's blocks, then B's), scale 1, shift 0,
  // the gate as DenseNet::Init. p points at the whole vector.
  void Init(const NoiseSource& noise, uint64_t* block, float* p) const;

  // One step of E rows: x (E x n); h, c (E x 2H) advanced in place; mean
  // (E x output) if non-null (null: only the cells step).
  void Step(const std::vector<double>& p, const Eigen::MatrixXd& x, Eigen::MatrixXd* h,
            Eigen::MatrixXd* c, Eigen::MatrixXd* mean) const;

  // What Backward needs of a Forward.
  struct Trace {
    struct Expert {
      Eigen::MatrixXd zx;                   // rows x 4H: the input's projection by Wx
      std::vector<LstmCell::Cache> caches;  // per step, E rows
      std::vector<Eigen::MatrixXd> head;    // the head's acts: [u ; h'] (rows), ..., its output
    };
    int steps = 0;
    std::vector<bool> ends;
    Expert a, b;
    Eigen::ArrayXXd inside;             // rows x n: 1 where x * scale + shift is in (-5, 5)
    std::vector<Eigen::MatrixXd> gate;  // the gate's acts; t = gate.back()
  };

  // E = rows / steps sequences of `steps` rows each, environment-major (row
  // e * steps + t), from state (h0, c0) (E x 2H), the state 0 after a row
  // whose `ends` is set: the mean of every row (rows x output) and the h'
  // its step produced (rows x 2H, [hA' | hB'], before any reset).
  void Forward(const std::vector<double>& p, const Eigen::MatrixXd& x, int steps,
               const std::vector<bool>& ends, const Eigen::MatrixXd& h0, const Eigen::MatrixXd& c0,
               Trace* trace, Eigen::MatrixXd* mean, Eigen::MatrixXd* h_rows) const;
  // Adds d loss / d (every parameter of the block) to grad, given d loss / d
  // mean (rows x output) and the Trace of Forward on the same rows.
  void Backward(const std::vector<double>& p, const Trace& trace, const Eigen::MatrixXd& d_mean,
                std::vector<double>* grad) const;

 private:
  // B's input: clamp(x * scale + shift, -5, 5); *inside (if non-null) its mask.
  Eigen::MatrixXd InputB(const std::vector<double>& p, const Eigen::MatrixXd& x,
                         Eigen::ArrayXXd* inside) const;

  MixtureMeanShape shape_;
  int offset_ = 0, size_ = 0;
  LstmCell cell_a_, cell_b_;
  DenseNet head_a_, head_b_, gate_;
};

}  // namespace strider::common
