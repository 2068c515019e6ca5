// The actor-critic model for A3C, forward and backward by hand on Eigen:
// a Gaussian policy whose mean comes from a network of the observation x
// (hidden layers of the shape's hidden unit, tanh or leaky ReLU, and an
// output squashed by its mean unit: tanh, softsign, or linear) with a
// learned, state-independent log standard deviation per action, and a value
// function from a separate MLP (the same hidden unit, linear output). Two
// kinds:
//
// - Feed-forward (lstm_size 0): mean = MLP(x), V = MLP_v(x).
// - Recurrent (lstm_size H > 0): an LSTM cell (common/lstm_cell.h) carries a
//   state (h, c) through an episode, zero at its start;
//   h' = cell(u, h, c) with u = x, or u = Conv(x) when the shape has
//   convolutions (common/conv_net.h: 1-D, leaky ReLU, over x seen as frames
//   x 24 features), mean = Head([x ; h']) with Head an MLP over n + H
//   inputs, V = MLP_v([x ; h']). The value loss treats h' as a constant
//   (stop-gradient): the cell and the convolutions learn from the policy
//   loss only, for the same reason as the separate nets below. The gradient
//   goes back through time over each sequence of a batch, truncated at its
//   start (the initial state is a constant) and at the episode ends inside
//   it; the convolutions, which hold no state, get the sum over the steps.
// - Mixture (gate_hidden > 0, lstm_size H > 0, no convolutions): the mean is
//   ES's mixture of two recurrent experts A and B and a gate
//   (common/mixture_mean.h: both experts' cells and heads, B's input map
//   scale and shift, the gate, all learned), the state both experts' (h, c),
//   h = [hA | hB] and c = [cA | cB] (E x 2H each), V = MLP_v([x ; hA' ;
//   hB']), both h' constants in the value loss as above.
//
// With a tanh or softsign output, the policy's mean network is exactly the
// ES policy network of the same layout (common::Mlp, or the ES LSTM policy:
// the convolutions, the cell, then the Head as an Mlp, with the same units;
// or the ES MixturePolicy):
// the noise-free A3C policy is an ES policy, so `strider evaluate`, `render`
// and the ES evaluation path run it unchanged. The mean lies in [-1, 1], the
// action space; samples outside it saturate in the environment.
//
// Separate networks rather than a shared trunk: the value loss has a scale
// (returns in the hundreds) unrelated to the policy's, and with a shared
// trunk its gradient dominates the features unless the value coefficient is
// tuned per task; small separate nets cost little here (the walker's step
// dominates), and this is what reference A2C/PPO implementations default to
// for continuous control.
//
// Flat parameter layout (floats on the wire, doubles inside):
//   feed-forward: [policy MLP][log_std (action_dim)][value MLP]
//   recurrent:    [conv][Wx 4H x F][Wh 4H x H][b 4H][Head MLP][log_std][value MLP]
//   mixture:      [A][B][scale n][shift n][gate MLP][log_std][value MLP], the
//                 first five MixturePolicy's (each expert [Wx][Wh][b][Head])
// where each MLP is, layer by layer, W (out x in, row-major) then b, the
// convolutions (none, F = n, without them; else F their output size) are as
// common/conv_stack.h lays them out, and the cell's blocks as
// common/lstm_cell.h does (the gates [i|f|g|o]).
//
// Computation in double; not bit-reproducible across machines (A3C is
// asynchronous anyway), but the same inputs give the same bits on one
// machine. Thread-safety: const methods are safe to call from several
// threads on one object; scratch lives in the caller's objects.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "common/conv_net.h"
#include "common/dense_net.h"
#include "common/lstm_cell.h"
#include "common/mixture_mean.h"
#include "common/units.h"

namespace strider::common {

struct ActorCriticShape {
  int obs_dim = 24;  // n: the (history-stacked) observation's size
  int action_dim = 4;
  std::vector<int> policy_hidden = {64, 64};  // the mean MLP's, or the LSTM Head's
  std::vector<int> value_hidden = {64, 64};
  double initial_log_std = -0.5;   // sigma about 0.6 at the start
  Unit mean_unit = Unit::kTanh;    // the mean's output layer: tanh, softsign or linear
  Unit hidden_unit = Unit::kTanh;  // every hidden layer of the mean and value nets
  int lstm_size = 0;               // H: 0 = feed-forward, else the LSTM cell's state size
  // Recurrent only: convolutions before the cell (no filters: none), with
  // conv.input_size() == obs_dim.
  ConvShape conv = {};
  // > 0: the mixture, its gate's hidden units (lstm_size > 0, no convolutions;
  // policy_hidden are each expert head's, hidden_unit and mean_unit their units).
  int gate_hidden = 0;
};

// The recurrent model's state for E environments: rows are environments,
// E x state_size() each (lstm_size; 2 lstm_size for the mixture, [A | B]; E x
// 0 for the feed-forward model). Zero at an episode's start.
struct LstmState {
  Eigen::MatrixXd h, c;
  static LstmState Zero(int envs, int size) {
    return {Eigen::MatrixXd::Zero(envs, size), Eigen::MatrixXd::Zero(envs, size)};
  }
};

// Loss coefficients of one update (A2C form).
struct ActorCriticLossOptions {
  double value_coeff = 0.5;    // weight of the squared value error
  double entropy_coeff = 0.0;  // weight of the policy entropy bonus
};

// A batch of transitions: row r of each matrix is one step.
struct ActorCriticBatch {
  Eigen::MatrixXd obs;         // rows x obs_dim (already transformed and stacked)
  Eigen::MatrixXd actions;     // rows x action_dim (as sampled, before any clipping)
  Eigen::VectorXd advantages;  // rows
  Eigen::VectorXd returns;     // rows: targets for the value function
  // Recurrent models only: the rows are E = rows / steps sequences of
  // `steps` consecutive steps, environment-major (step t of sequence e at row
  // e * steps + t); the feed-forward model ignores these.
  int steps = 0;
  std::vector<bool> ends;  // per row: an episode ended at this step (the next starts at state 0)
  LstmState initial;       // E x state_size(): the state before each sequence's first step
};

struct ActorCriticLoss {
  double policy = 0;   // -mean(log pi(a|s) * A)
  double value = 0;    // mean((V(s) - R)^2)
  double entropy = 0;  // mean entropy of pi(.|s)
  double total = 0;    // policy + value_coeff * value - entropy_coeff * entropy
};

class ActorCritic {
 public:
  explicit ActorCritic(ActorCriticShape shape);

  const ActorCriticShape& shape() const { return shape_; }
  int num_params() const { return num_params_; }
  int policy_params() const { return policy_params_; }  // offset of log_std
  int value_offset() const { return policy_params_ + shape_.action_dim; }
  bool recurrent() const { return shape_.lstm_size > 0; }
  bool mixture() const { return shape_.gate_hidden > 0; }
  // Columns of LstmState's h and c: H, 2H for the mixture (0: feed-forward).
  int state_size() const { return mixture() ? 2 * shape_.lstm_size : shape_.lstm_size; }

  // Weights ~ N(0, 1/fan_in) from a counter-based generator, biases 0,
  // log_std = initial_log_std; the policy's output layer scaled by 0.01 so
  // that the initial mean is near 0. Recurrent: the convolutions as
  // ConvNet::Init, then the cell as LstmCell::Init. Mixture: MixtureMean::Init.
  std::vector<float> InitParams(uint64_t seed) const;

  // Feed-forward models: policy mean (rows x action_dim) and values (rows)
  // for a batch of observations.
  void Forward(const std::vector<double>& params, const Eigen::MatrixXd& obs, Eigen::MatrixXd* mean,
               Eigen::VectorXd* value) const;

  // One step of E environments (rows of obs), either kind: the mean and the
  // value (either may be null) of each, and, recurrent, the state advanced
  // (state: E x H each, updated in place; the feed-forward model leaves it
  // alone and computes exactly Forward).
  void Step(const std::vector<double>& params, const Eigen::MatrixXd& obs, LstmState* state,
            Eigen::MatrixXd* mean, Eigen::VectorXd* value) const;

  // Loss of a batch and its gradient with respect to every parameter
  // (`grad` is resized to num_params()). Recurrent models read the batch's
  // sequences (steps, ends, initial).
  ActorCriticLoss LossAndGradient(const std::vector<double>& params, const ActorCriticBatch& batch,
                                  const ActorCriticLossOptions& options,
                                  std::vector<double>* grad) const;

  // Feed-forward models: log pi(a|s) of each row, for tests and diagnostics.
  Eigen::VectorXd LogProb(const std::vector<double>& params, const Eigen::MatrixXd& obs,
                          const Eigen::MatrixXd& actions) const;

 private:
  // The policy part of the loss (and the entropy) given the mean network's
  // output: adds the log_std gradient to grad and returns d loss / d mean.
  Eigen::MatrixXd PolicyLoss(const std::vector<double>& params, const Eigen::MatrixXd& mean,
                             const ActorCriticBatch& batch, const ActorCriticLossOptions& o,
                             ActorCriticLoss* loss, std::vector<double>* grad) const;
  // The cell's input for the rows of obs: obs itself, or the convolutions'
  // output (their activations kept in *acts for the backward pass).
  const Eigen::MatrixXd& CellInput(const std::vector<double>& params, const Eigen::MatrixXd& obs,
                                   std::vector<Eigen::MatrixXd>* acts) const;
  // The value part of the loss: the value net on `in`, its gradient added.
  void ValueLoss(const std::vector<double>& params, const Eigen::MatrixXd& in,
                 const ActorCriticBatch& batch, const ActorCriticLossOptions& o,
                 ActorCriticLoss* loss, std::vector<double>* grad) const;
  ActorCriticLoss MixtureLossAndGradient(const std::vector<double>& params,
                                         const ActorCriticBatch& batch,
                                         const ActorCriticLossOptions& o,
                                         std::vector<double>* grad) const;
  ActorCriticLoss RecurrentLossAndGradient(const std::vector<double>& params,
                                           const ActorCriticBatch& batch,
                                           const ActorCriticLossOptions& o,
                                           std::vector<double>* grad) const;

  ActorCriticShape shape_;
  ConvNet conv_;             // recurrent with convolutions only: at offset 0
  LstmCell cell_;            // recurrent only: after the convolutions
  MixtureMean mixture_;      // mixture only: the whole mean network, at offset 0
  DenseNet policy_, value_;  // the mean MLP (or Head; unused by the mixture), the value MLP
  int policy_params_ = 0;
  int num_params_ = 0;
};

}  // namespace strider::common
