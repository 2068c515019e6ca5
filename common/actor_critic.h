// The actor-critic model for A3C, forward and backward by hand on Eigen:
// a Gaussian policy whose mean comes from an MLP (tanh hidden layers, and a
// tanh output unless squash_mean is off) with a learned, state-independent log
// standard deviation per action, and a value function from a separate MLP
// (tanh hidden, linear output).
//
// With the tanh output, the policy's mean network is exactly common::Mlp
// (same layout, tanh on every layer): the noise-free A3C policy is an ES
// policy, so `strider evaluate`, `render` and the ES evaluation path run it
// unchanged. The mean lies in [-1, 1], the action space; samples outside it
// saturate in the environment.
//
// Separate networks rather than a shared trunk: the value loss has a scale
// (returns in the hundreds) unrelated to the policy's, and with a shared
// trunk its gradient dominates the features unless the value coefficient is
// tuned per task; small separate nets cost little here (the walker's step
// dominates), and this is what reference A2C/PPO implementations default to
// for continuous control.
//
// Flat parameter layout (floats on the wire, doubles inside):
//   [policy MLP][log_std (action_dim)][value MLP]
// where each MLP is, layer by layer, W (out x in, row-major) then b.
//
// Computation in double; not bit-reproducible across machines (A3C is
// asynchronous anyway). Thread-safety: const methods are safe to call from
// several threads on one object; scratch lives in the caller's Workspace.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

namespace strider::common {

struct ActorCriticShape {
  int obs_dim = 24;
  int action_dim = 4;
  std::vector<int> policy_hidden = {64, 64};
  std::vector<int> value_hidden = {64, 64};
  double initial_log_std = -0.5;  // sigma about 0.6 at the start
  bool squash_mean = true;        // tanh on the mean's output layer
};

// Loss coefficients of one update (A2C form).
struct ActorCriticLossOptions {
  double value_coeff = 0.5;    // weight of the squared value error
  double entropy_coeff = 0.0;  // weight of the policy entropy bonus
};

// A batch of transitions: row t of each matrix is one step.
struct ActorCriticBatch {
  Eigen::MatrixXd obs;         // T x obs_dim (already normalised)
  Eigen::MatrixXd actions;     // T x action_dim (as sampled, before any clipping)
  Eigen::VectorXd advantages;  // T
  Eigen::VectorXd returns;     // T: targets for the value function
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

  // Weights ~ N(0, 1/fan_in) from a counter-based generator, biases 0,
  // log_std = initial_log_std; the policy's output layer scaled by 0.01 so
  // that the initial mean is near 0.
  std::vector<float> InitParams(uint64_t seed) const;

  // Policy mean (T x action_dim) and values (T) for a batch of observations.
  void Forward(const std::vector<double>& params, const Eigen::MatrixXd& obs, Eigen::MatrixXd* mean,
               Eigen::VectorXd* value) const;

  // Loss of a batch and its gradient with respect to every parameter
  // (`grad` is resized to num_params()).
  ActorCriticLoss LossAndGradient(const std::vector<double>& params, const ActorCriticBatch& batch,
                                  const ActorCriticLossOptions& options,
                                  std::vector<double>* grad) const;

  // log pi(a|s) of each row, for tests and diagnostics.
  Eigen::VectorXd LogProb(const std::vector<double>& params, const Eigen::MatrixXd& obs,
                          const Eigen::MatrixXd& actions) const;

 private:
  struct Net {
    std::vector<int> widths;  // input, hidden..., output
    int offset = 0;           // first parameter
    int size = 0;
  };
  // Activations of every layer (input, then each layer's output).
  // tanh_output: also the last layer (the policy's mean when squash_mean).
  void NetForward(const Net& net, const std::vector<double>& p, const Eigen::MatrixXd& x,
                  bool tanh_output, std::vector<Eigen::MatrixXd>* acts) const;
  // Accumulates d loss / d params of `net` into grad, given d loss / d the
  // last layer's pre-activation.
  void NetBackward(const Net& net, const std::vector<double>& p,
                   const std::vector<Eigen::MatrixXd>& acts, Eigen::MatrixXd d_out,
                   std::vector<double>* grad) const;

  ActorCriticShape shape_;
  Net policy_, value_;
  int policy_params_ = 0;
  int num_params_ = 0;
};

}  // namespace strider::common
