#include "common/actor_critic.h"

#include <cassert>
#include <cmath>

#include "common/noise.h"

namespace strider::common {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
constexpr double kLog2Pi = 1.8378770664093453;  // log(2 pi)

int NetSize(const std::vector<int>& widths) {
  int n = 0;
  for (size_t l = 0; l + 1 < widths.size(); ++l) n += widths[l + 1] * widths[l] + widths[l + 1];
  return n;
}

}  // namespace

ActorCritic::ActorCritic(ActorCriticShape shape) : shape_(std::move(shape)) {
  policy_.widths.push_back(shape_.obs_dim);
  for (int h : shape_.policy_hidden) policy_.widths.push_back(h);
  policy_.widths.push_back(shape_.action_dim);
  policy_.offset = 0;
  policy_.size = NetSize(policy_.widths);
  policy_params_ = policy_.size;
  value_.widths.push_back(shape_.obs_dim);
  for (int h : shape_.value_hidden) value_.widths.push_back(h);
  value_.widths.push_back(1);
  value_.offset = policy_params_ + shape_.action_dim;
  value_.size = NetSize(value_.widths);
  num_params_ = value_.offset + value_.size;
}

std::vector<float> ActorCritic::InitParams(uint64_t seed) const {
  std::vector<float> p(static_cast<size_t>(num_params_), 0.0f);
  const NoiseSource noise(seed);
  uint64_t block = 0;
  for (const Net* net : {&policy_, &value_}) {
    int off = net->offset;
    for (size_t l = 0; l + 1 < net->widths.size(); ++l) {
      const int in = net->widths[l], out = net->widths[l + 1];
      noise.Fill(0, block++, &p[static_cast<size_t>(off)], static_cast<size_t>(out * in));
      double scale = 1.0 / std::sqrt(static_cast<double>(in));
      if (net == &policy_ && l + 2 == net->widths.size()) scale *= 0.01;
      for (int k = 0; k < out * in; ++k) {
        p[static_cast<size_t>(off + k)] =
            static_cast<float>(p[static_cast<size_t>(off + k)] * scale);
      }
      off += out * in + out;  // biases stay 0
    }
  }
  for (int k = 0; k < shape_.action_dim; ++k) {
    p[static_cast<size_t>(policy_params_ + k)] = static_cast<float>(shape_.initial_log_std);
  }
  return p;
}

void ActorCritic::NetForward(const Net& net, const std::vector<double>& p, const Eigen::MatrixXd& x,
                             bool tanh_output, std::vector<Eigen::MatrixXd>* acts) const {
  acts->resize(net.widths.size());
  (*acts)[0] = x;
  int off = net.offset;
  const size_t layers = net.widths.size() - 1;
  for (size_t l = 0; l < layers; ++l) {
    const int in = net.widths[l], out = net.widths[l + 1];
    Eigen::Map<const RowMajor> w(p.data() + off, out, in);
    Eigen::Map<const Eigen::VectorXd> b(p.data() + off + out * in, out);
    Eigen::MatrixXd z = (*acts)[l] * w.transpose();
    z.rowwise() += b.transpose();
    (*acts)[l + 1] = l + 1 < layers || tanh_output ? Eigen::MatrixXd(z.array().tanh()) : z;
    off += out * in + out;
  }
}

void ActorCritic::NetBackward(const Net& net, const std::vector<double>& p,
                              const std::vector<Eigen::MatrixXd>& acts, Eigen::MatrixXd d,
                              std::vector<double>* grad) const {
  const size_t layers = net.widths.size() - 1;
  std::vector<int> offsets(layers);
  int off = net.offset;
  for (size_t l = 0; l < layers; ++l) {
    offsets[l] = off;
    off += net.widths[l + 1] * net.widths[l] + net.widths[l + 1];
  }
  for (size_t l = layers; l-- > 0;) {
    const int in = net.widths[l], out = net.widths[l + 1];
    Eigen::Map<RowMajor> gw(grad->data() + offsets[l], out, in);
    Eigen::Map<Eigen::VectorXd> gb(grad->data() + offsets[l] + out * in, out);
    gw += d.transpose() * acts[l];
    gb += d.colwise().sum().transpose();
    if (l == 0) break;
    Eigen::Map<const RowMajor> w(p.data() + offsets[l], out, in);
    const Eigen::MatrixXd da = d * w;  // through the layer's input, a tanh output
    d = (da.array() * (1.0 - acts[l].array().square())).matrix();
  }
}

void ActorCritic::Forward(const std::vector<double>& params, const Eigen::MatrixXd& obs,
                          Eigen::MatrixXd* mean, Eigen::VectorXd* value) const {
  assert(static_cast<int>(params.size()) == num_params_);
  std::vector<Eigen::MatrixXd> acts;
  if (mean != nullptr) {
    NetForward(policy_, params, obs, shape_.squash_mean, &acts);
    *mean = acts.back();
  }
  if (value != nullptr) {
    NetForward(value_, params, obs, false, &acts);
    *value = acts.back().col(0);
  }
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

ActorCriticLoss ActorCritic::LossAndGradient(const std::vector<double>& params,
                                             const ActorCriticBatch& batch,
                                             const ActorCriticLossOptions& o,
                                             std::vector<double>* grad) const {
  assert(static_cast<int>(params.size()) == num_params_);
  const auto t_count = static_cast<double>(batch.obs.rows());
  grad->assign(static_cast<size_t>(num_params_), 0.0);
  ActorCriticLoss loss;

  // Policy: -mean(log pi * A), and the entropy bonus.
  std::vector<Eigen::MatrixXd> acts;
  NetForward(policy_, params, batch.obs, shape_.squash_mean, &acts);
  const Eigen::MatrixXd& mean = acts.back();
  Eigen::Map<const Eigen::VectorXd> log_std(params.data() + policy_params_, shape_.action_dim);
  const Eigen::ArrayXd inv_std = (-log_std.array()).exp();
  const Eigen::ArrayXXd z = (batch.actions - mean).array().rowwise() * inv_std.transpose();
  const Eigen::VectorXd logp =
      (-0.5 * z.square().rowwise().sum()).matrix() -
      Eigen::VectorXd::Constant(batch.obs.rows(),
                                log_std.sum() + 0.5 * kLog2Pi * shape_.action_dim);
  loss.policy = -(logp.array() * batch.advantages.array()).sum() / t_count;
  loss.entropy = log_std.sum() + 0.5 * (kLog2Pi + 1.0) * shape_.action_dim;

  // d policy / d mean = -(A / T) (a - mu) / sigma^2.
  Eigen::ArrayXXd d_mean =
      (z.rowwise() * inv_std.transpose()).colwise() * (-batch.advantages.array() / t_count);
  if (shape_.squash_mean) d_mean *= 1.0 - mean.array().square();  // through the output tanh
  NetBackward(policy_, params, acts, d_mean.matrix(), grad);
  // d policy / d log_std_k = -(1/T) sum_t A_t (z_tk^2 - 1); d entropy / d log_std_k = 1.
  for (int k = 0; k < shape_.action_dim; ++k) {
    const double g =
        -((z.col(k).square() - 1.0) * batch.advantages.array()).sum() / t_count - o.entropy_coeff;
    (*grad)[static_cast<size_t>(policy_params_ + k)] += g;
  }

  // Value: mean((V - R)^2).
  NetForward(value_, params, batch.obs, false, &acts);
  const Eigen::VectorXd err = acts.back().col(0) - batch.returns;
  loss.value = err.squaredNorm() / t_count;
  const Eigen::MatrixXd d_value = (2.0 * o.value_coeff / t_count) * err;
  NetBackward(value_, params, acts, d_value, grad);

  loss.total = loss.policy + o.value_coeff * loss.value - o.entropy_coeff * loss.entropy;
  return loss;
}

}  // namespace strider::common
