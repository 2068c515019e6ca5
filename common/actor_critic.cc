#include "common/actor_critic.h"

#include <cassert>
#include <cmath>
#include <utility>

#include "common/noise.h"

namespace strider::common {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;  // log(2 pi)

std::vector<int> Widths(int input, const std::vector<int>& hidden, int output) {
  std::vector<int> w{input};
  w.insert(w.end(), hidden.begin(), hidden.end());
  w.push_back(output);
  return w;
}

}  // namespace

ActorCritic::ActorCritic(ActorCriticShape shape) : shape_(std::move(shape)) {
  const int h = shape_.lstm_size;
  int offset = 0;
  if (mixture()) {
    assert(h > 0 && shape_.conv.layers() == 0);
    mixture_ = MixtureMean(MixtureMeanShape{.input = shape_.obs_dim,
                                            .cell = h,
                                            .head_hidden = shape_.policy_hidden,
                                            .output = shape_.action_dim,
                                            .gate_hidden = shape_.gate_hidden,
                                            .hidden_unit = shape_.hidden_unit,
                                            .output_unit = shape_.mean_unit},
                           0);
    policy_params_ = mixture_.size();
  } else {
    if (h > 0) {
      int cell_input = shape_.obs_dim;
      if (shape_.conv.layers() > 0) {
        assert(shape_.conv.input_size() == shape_.obs_dim);
        conv_ = ConvNet(shape_.conv, 0);
        offset = conv_.size();
        cell_input = conv_.output_size();
      }
      cell_ = LstmCell(cell_input, h, offset);
      offset += cell_.num_params();
    }
    assert(h > 0 || shape_.conv.layers() == 0);
    policy_ = DenseNet(Widths(shape_.obs_dim + h, shape_.policy_hidden, shape_.action_dim), offset,
                       shape_.hidden_unit);
    policy_params_ = offset + policy_.size();
  }
  value_ = DenseNet(Widths(shape_.obs_dim + state_size(), shape_.value_hidden, 1),
                    policy_params_ + shape_.action_dim, shape_.hidden_unit);
  num_params_ = value_.offset() + value_.size();
}

std::vector<float> ActorCritic::InitParams(uint64_t seed) const {
  std::vector<float> p(static_cast<size_t>(num_params_), 0.0f);
  const NoiseSource noise(seed);
  uint64_t block = 0;
  if (mixture()) {
    mixture_.Init(noise, &block, p.data());
  } else if (recurrent()) {
    conv_.Init(noise, &block, p.data());  // no blocks drawn without convolutions
    cell_.Init(noise, &block, p.data());
  }
  if (!mixture()) policy_.Init(noise, &block, 0.01, p.data());
  value_.Init(noise, &block, 1.0, p.data());
  for (int k = 0; k < shape_.action_dim; ++k) {
    p[static_cast<size_t>(policy_params_ + k)] = static_cast<float>(shape_.initial_log_std);
  }
  return p;
}

void ActorCritic::Forward(const std::vector<double>& params, const Eigen::MatrixXd& obs,
                          Eigen::MatrixXd* mean, Eigen::VectorXd* value) const {
  assert(static_cast<int>(params.size()) == num_params_);
  assert(!recurrent());
  std::vector<Eigen::MatrixXd> acts;
  if (mean != nullptr) {
    policy_.Forward(params, obs, shape_.mean_unit, &acts);
    *mean = acts.back();
  }
  if (value != nullptr) {
    value_.Forward(params, obs, Unit::kLinear, &acts);
    *value = acts.back().col(0);
  }
}

void ActorCritic::Step(const std::vector<double>& params, const Eigen::MatrixXd& obs,
                       LstmState* state, Eigen::MatrixXd* mean, Eigen::VectorXd* value) const {
  if (!recurrent()) return Forward(params, obs, mean, value);
  assert(static_cast<int>(params.size()) == num_params_);
  if (mixture()) {
    mixture_.Step(params, obs, &state->h, &state->c, mean);
    if (value != nullptr) {
      Eigen::MatrixXd in(obs.rows(), shape_.obs_dim + state_size());
      in << obs, state->h;
      std::vector<Eigen::MatrixXd> acts;
      value_.Forward(params, in, Unit::kLinear, &acts);
      *value = acts.back().col(0);
    }
    return;
  }
  Eigen::MatrixXd h, c;
  std::vector<Eigen::MatrixXd> acts;
  cell_.Step(params, CellInput(params, obs, &acts), state->h, state->c, &h, &c, nullptr);
  Eigen::MatrixXd in(obs.rows(), shape_.obs_dim + shape_.lstm_size);
  in << obs, h;
  if (mean != nullptr) {
    policy_.Forward(params, in, shape_.mean_unit, &acts);
    *mean = acts.back();
  }
  if (value != nullptr) {
    value_.Forward(params, in, Unit::kLinear, &acts);
    *value = acts.back().col(0);
  }
  state->h = std::move(h);
  state->c = std::move(c);
}

const Eigen::MatrixXd& ActorCritic::CellInput(const std::vector<double>& params,
                                              const Eigen::MatrixXd& obs,
                                              std::vector<Eigen::MatrixXd>* acts) const {
  if (conv_.layers() == 0) return obs;
  conv_.Forward(params, obs, acts);
  return acts->back();
}

Eigen::VectorXd ActorCritic::LogProb(const std::vector<double>& params, const Eigen::MatrixXd& obs,
                                     const Eigen::MatrixXd& actions) const {
  Eigen::MatrixXd mean;
  Forward(params, obs, &mean, nullptr);
  Eigen::Map<const Eigen::VectorXd> log_std(params.data() + policy_params_, shape_.action_dim);
  const Eigen::ArrayXd inv_std = (-log_std.array()).exp();
  const Eigen::ArrayXXd z = (actions - mean).array().rowwise() * inv_std.transpose();
  return (-0.5 * z.square().rowwise().sum()).matrix() -
         Eigen::VectorXd::Constant(obs.rows(), log_std.sum() + 0.5 * kLog2Pi * shape_.action_dim);
}

Eigen::MatrixXd ActorCritic::PolicyLoss(const std::vector<double>& params,
                                        const Eigen::MatrixXd& mean, const ActorCriticBatch& batch,
                                        const ActorCriticLossOptions& o, ActorCriticLoss* loss,
                                        std::vector<double>* grad) const {
  // -mean(log pi * A), and the entropy bonus.
  const auto t_count = static_cast<double>(batch.obs.rows());
  Eigen::Map<const Eigen::VectorXd> log_std(params.data() + policy_params_, shape_.action_dim);
  const Eigen::ArrayXd inv_std = (-log_std.array()).exp();
  const Eigen::ArrayXXd z = (batch.actions - mean).array().rowwise() * inv_std.transpose();
  const Eigen::VectorXd logp =
      (-0.5 * z.square().rowwise().sum()).matrix() -
      Eigen::VectorXd::Constant(batch.obs.rows(),
                                log_std.sum() + 0.5 * kLog2Pi * shape_.action_dim);
  loss->policy = -(logp.array() * batch.advantages.array()).sum() / t_count;
  loss->entropy = log_std.sum() + 0.5 * (kLog2Pi + 1.0) * shape_.action_dim;

  // d policy / d mean = -(A / T) (a - mu) / sigma^2.
  Eigen::ArrayXXd d_mean =
      (z.rowwise() * inv_std.transpose()).colwise() * (-batch.advantages.array() / t_count);
  // d policy / d log_std_k = -(1/T) sum_t A_t (z_tk^2 - 1); d entropy / d log_std_k = 1.
  for (int k = 0; k < shape_.action_dim; ++k) {
    const double g =
        -((z.col(k).square() - 1.0) * batch.advantages.array()).sum() / t_count - o.entropy_coeff;
    (*grad)[static_cast<size_t>(policy_params_ + k)] += g;
  }
  return d_mean.matrix();
}

ActorCriticLoss ActorCritic::LossAndGradient(const std::vector<double>& params,
                                             const ActorCriticBatch& batch,
                                             const ActorCriticLossOptions& o,
                                             std::vector<double>* grad) const {
  assert(static_cast<int>(params.size()) == num_params_);
  grad->assign(static_cast<size_t>(num_params_), 0.0);
  if (mixture()) return MixtureLossAndGradient(params, batch, o, grad);
  if (recurrent()) return RecurrentLossAndGradient(params, batch, o, grad);
  ActorCriticLoss loss;

  std::vector<Eigen::MatrixXd> acts;
  policy_.Forward(params, batch.obs, shape_.mean_unit, &acts);
  const Eigen::MatrixXd d_mean = PolicyLoss(params, acts.back(), batch, o, &loss, grad);
  policy_.Backward(params, acts,
                   (d_mean.array() * UnitSlope(shape_.mean_unit, acts.back())).matrix(), grad,
                   nullptr);
  ValueLoss(params, batch.obs, batch, o, &loss, grad);
  loss.total = loss.policy + o.value_coeff * loss.value - o.entropy_coeff * loss.entropy;
  return loss;
}

void ActorCritic::ValueLoss(const std::vector<double>& params, const Eigen::MatrixXd& in,
                            const ActorCriticBatch& batch, const ActorCriticLossOptions& o,
                            ActorCriticLoss* loss, std::vector<double>* grad) const {
  // mean((V - R)^2).
  const auto t_count = static_cast<double>(batch.obs.rows());
  std::vector<Eigen::MatrixXd> acts;
  value_.Forward(params, in, Unit::kLinear, &acts);
  const Eigen::VectorXd err = acts.back().col(0) - batch.returns;
  loss->value = err.squaredNorm() / t_count;
  const Eigen::MatrixXd d_value = (2.0 * o.value_coeff / t_count) * err;
  value_.Backward(params, acts, d_value, grad, nullptr);
}

ActorCriticLoss ActorCritic::MixtureLossAndGradient(const std::vector<double>& params,
                                                    const ActorCriticBatch& batch,
                                                    const ActorCriticLossOptions& o,
                                                    std::vector<double>* grad) const {
  const int rows = static_cast<int>(batch.obs.rows()), steps = batch.steps;
  assert(steps > 0 && rows % steps == 0 && static_cast<int>(batch.ends.size()) == rows);
  assert(batch.initial.h.rows() == rows / steps && batch.initial.h.cols() == state_size());
  assert(batch.initial.c.rows() == rows / steps && batch.initial.c.cols() == state_size());
  ActorCriticLoss loss;
  MixtureMean::Trace trace;
  Eigen::MatrixXd mean, h;
  mixture_.Forward(params, batch.obs, steps, batch.ends, batch.initial.h, batch.initial.c, &trace,
                   &mean, &h);
  mixture_.Backward(params, trace, PolicyLoss(params, mean, batch, o, &loss, grad), grad);
  // The value net reads [x ; hA' ; hB'], both h' constants (no gradient into the cells).
  Eigen::MatrixXd in(rows, shape_.obs_dim + state_size());
  in << batch.obs, h;
  ValueLoss(params, in, batch, o, &loss, grad);
  loss.total = loss.policy + o.value_coeff * loss.value - o.entropy_coeff * loss.entropy;
  return loss;
}

ActorCriticLoss ActorCritic::RecurrentLossAndGradient(const std::vector<double>& params,
                                                      const ActorCriticBatch& batch,
                                                      const ActorCriticLossOptions& o,
                                                      std::vector<double>* grad) const {
  const int rows = static_cast<int>(batch.obs.rows()), steps = batch.steps;
  const int hs = shape_.lstm_size, n = shape_.obs_dim, f = cell_.input();
  assert(steps > 0 && rows % steps == 0 && static_cast<int>(batch.ends.size()) == rows);
  const int envs = rows / steps;
  assert(batch.initial.h.rows() == envs && batch.initial.h.cols() == hs);
  assert(batch.initial.c.rows() == envs && batch.initial.c.cols() == hs);
  auto row = [steps](int e, int t) { return e * steps + t; };
  ActorCriticLoss loss;

  // The convolutions of every row at once (they hold no state), and then
  // their wide output's projection by Wx too, in one product rather than one
  // per step; then forward through time, all sequences side by side:
  // in = [x ; h'] per row.
  const bool conv = conv_.layers() > 0;
  std::vector<Eigen::MatrixXd> conv_acts;
  const Eigen::MatrixXd& u = CellInput(params, batch.obs, &conv_acts);
  const Eigen::MatrixXd zx = conv ? cell_.ProjectInput(params, u) : Eigen::MatrixXd();
  Eigen::MatrixXd in(rows, n + hs);
  in.leftCols(n) = batch.obs;
  std::vector<LstmCell::Cache> caches(static_cast<size_t>(steps));
  Eigen::MatrixXd h = batch.initial.h, c = batch.initial.c, h_next, c_next;
  Eigen::MatrixXd x(envs, conv ? 4 * hs : f);
  for (int t = 0; t < steps; ++t) {
    LstmCell::Cache& cache = caches[static_cast<size_t>(t)];
    if (conv) {
      for (int e = 0; e < envs; ++e) x.row(e) = zx.row(row(e, t));
      cell_.StepFromProjection(params, x, h, c, &h_next, &c_next, &cache);
    } else {
      for (int e = 0; e < envs; ++e) x.row(e) = u.row(row(e, t));
      cell_.Step(params, x, h, c, &h_next, &c_next, &cache);
    }
    for (int e = 0; e < envs; ++e) {
      in.row(row(e, t)).tail(hs) = h_next.row(e);
      if (batch.ends[static_cast<size_t>(row(e, t))]) {  // the next episode starts at 0
        h_next.row(e).setZero();
        c_next.row(e).setZero();
      }
    }
    std::swap(h, h_next);
    std::swap(c, c_next);
  }

  std::vector<Eigen::MatrixXd> acts;
  policy_.Forward(params, in, shape_.mean_unit, &acts);
  const Eigen::MatrixXd d_mean = PolicyLoss(params, acts.back(), batch, o, &loss, grad);
  Eigen::MatrixXd d_in;
  policy_.Backward(params, acts,
                   (d_mean.array() * UnitSlope(shape_.mean_unit, acts.back())).matrix(), grad,
                   &d_in);
  // The value, with h' a constant (no gradient into the cell).
  ValueLoss(params, in, batch, o, &loss, grad);

  // Backward through time: d h'_t = the Head's + the next step's (unless an
  // episode ended at t: the next step started from a constant 0). With
  // convolutions, each step's d z is kept for Wx's part and their backward
  // pass, done for every row at once after the loop.
  Eigen::MatrixXd dh = Eigen::MatrixXd::Zero(envs, hs), dc = dh, dh_out(envs, hs), dh_prev, dc_prev;
  Eigen::MatrixXd dz_all = conv ? Eigen::MatrixXd(rows, 4 * hs) : Eigen::MatrixXd(), dz;
  for (int t = steps; t-- > 0;) {
    for (int e = 0; e < envs; ++e) dh_out.row(e) = d_in.row(row(e, t)).tail(hs) + dh.row(e);
    cell_.Backward(params, caches[static_cast<size_t>(t)], dh_out, dc, grad, &dh_prev, &dc_prev,
                   conv ? &dz : nullptr);
    if (conv) {
      for (int e = 0; e < envs; ++e) dz_all.row(row(e, t)) = dz.row(e);
    }
    if (t == 0) break;  // the initial state is a constant
    for (int e = 0; e < envs; ++e) {
      if (batch.ends[static_cast<size_t>(row(e, t - 1))]) {
        dh_prev.row(e).setZero();
        dc_prev.row(e).setZero();
      }
    }
    std::swap(dh, dh_prev);
    std::swap(dc, dc_prev);
  }
  if (conv) {
    Eigen::MatrixXd du;
    cell_.BackwardInput(params, u, dz_all, grad, &du);
    conv_.Backward(params, conv_acts, std::move(du), grad);
  }

  loss.total = loss.policy + o.value_coeff * loss.value - o.entropy_coeff * loss.entropy;
  return loss;
}

}  // namespace strider::common
