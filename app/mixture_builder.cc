#include "app/mixture_builder.h"

#include <algorithm>
#include <memory>

#include "common/es_seeds.h"
#include "common/mixture_policy.h"
#include "common/obs_history.h"
#include "common/policy_network.h"
#include "env/walker.h"
#include "proto/checkpoint.pb.h"
#include "proto/convert.h"
#include "run/run_files.h"

namespace strider::app {
namespace {

// `p`'s parameters as an LSTM expert of `expert` (its own if it is one).
StatusOr<std::vector<float>> AsLstmExpert(const worker::CheckpointPolicy& p,
                                          const config::EsConfig& expert, uint64_t seed) {
  if (p.config.policy == common::PolicyKind::kLstm) return p.params;
  const common::PolicyNetwork mlp(p.config), lstm(expert);
  std::vector<float> out =
      common::LstmFromMlp(*lstm.lstm(), lstm.InitParams(seed), *mlp.mlp(), p.params.data());
  if (out.empty())
    return Status::InvalidArgument("the MLP expert does not fit the mixture's LSTM shape");
  return out;
}

}  // namespace

StatusOr<worker::CheckpointPolicy> MixExperts(const worker::CheckpointPolicy& a,
                                              const worker::CheckpointPolicy& b, int gate_hidden,
                                              uint64_t seed) {
  for (const worker::CheckpointPolicy* p : {&a, &b}) {
    if (p->config.policy == common::PolicyKind::kMixture)
      return Status::InvalidArgument("an expert is a mixture already; mix MLP or LSTM policies");
    const config::EsConfig& c = p->config;
    if (!c.conv.empty() || c.activation != common::Activation::kTanh ||
        c.mean_output != common::MeanOutput::kTanh ||
        c.obs_transform != common::ObsTransform::kNormalize) {
      return Status::InvalidArgument(
          "an expert (" + common::DescribePolicy(c) +
          ") has convolutions, other units or another input transform; mix "
          "tanh MLP or LSTM policies on the normalised input");
    }
  }
  if (a.config.history != b.config.history || a.config.hidden != b.config.hidden) {
    return Status::InvalidArgument(
        "the experts' networks differ (" + common::DescribePolicy(a.config) + " and " +
        common::DescribePolicy(b.config) + "); mix policies of the same history and hidden layers");
  }
  const bool a_lstm = a.config.policy == common::PolicyKind::kLstm;
  const bool b_lstm = b.config.policy == common::PolicyKind::kLstm;
  if (a_lstm && b_lstm && a.config.lstm_size != b.config.lstm_size) {
    return Status::InvalidArgument("the experts' LSTM cells differ in size (" +
                                   std::to_string(a.config.lstm_size) + " and " +
                                   std::to_string(b.config.lstm_size) + ")");
  }
  if (gate_hidden < 1 || gate_hidden > 1024)
    return Status::InvalidArgument("gate_hidden must be in [1, 1024]");
  worker::CheckpointPolicy mix;
  mix.config = a.config;
  mix.config.policy = common::PolicyKind::kMixture;
  mix.config.gate_hidden = gate_hidden;
  if (!a_lstm) mix.config.lstm_size = b_lstm ? b.config.lstm_size : a.config.lstm_size;
  config::EsConfig expert = mix.config;
  expert.policy = common::PolicyKind::kLstm;
  auto pa = AsLstmExpert(a, expert, seed);
  if (!pa.ok()) return pa.status();
  auto pb = AsLstmExpert(b, expert, common::SplitMix64(seed));
  if (!pb.ok()) return pb.status();
  const common::PolicyNetwork net(mix.config);
  const common::MixturePolicy& m = *net.mixture();
  mix.params = net.InitParams(seed);
  std::copy(pa->begin(), pa->end(), mix.params.begin());
  std::copy(pb->begin(), pb->end(), mix.params.begin() + m.b_offset());
  common::SetExpertBNormalization(m, a.normalizer.mean(), a.normalizer.std(), b.normalizer.mean(),
                                  b.normalizer.std(), mix.params.data());
  mix.normalizer = a.normalizer;
  mix.obs_totals = a.obs_totals;
  mix.generation = 0;
  mix.algorithm = "es";
  return mix;
}

bool WantExpertB(const std::vector<env::CourseObstacle>& obstacles, const GateLabel& label,
                 double hull_x) {
  auto near = [&](env::CourseFeature f) {
    return env::FeatureNear(obstacles, f, hull_x, label.behind, label.ahead);
  };
  return near(label.feature) && (label.except == env::CourseFeature::kGrass || !near(label.except));
}

std::vector<float> GateParams(const worker::CheckpointPolicy& mixture) {
  const common::PolicyNetwork net(mixture.config);
  const auto begin = mixture.params.begin() + net.mixture()->gate_offset();
  return {begin, mixture.params.end()};
}

void SetGateParams(const std::vector<float>& gate, worker::CheckpointPolicy* mixture) {
  const common::PolicyNetwork net(mixture->config);
  std::copy(gate.begin(), gate.end(), mixture->params.begin() + net.mixture()->gate_offset());
}

namespace {

// One gate-labelled episode's data.
struct GateEpisode {
  std::vector<float> inputs;
  std::vector<uint8_t> labels;
  double ret = 0;
  env::EpisodeEnd end = env::EpisodeEnd::kTimedOut;
  size_t agree = 0;
};

// One thread's walker and mixture, which run gate-labelled episodes.
class GateEpisodeRunner {
 public:
  GateEpisodeRunner(const worker::CheckpointPolicy& mixture, bool oracle)
      : mixture_(mixture),
        oracle_(oracle),
        net_(mixture.config),
        params_(mixture.params),
        history_(mixture.config.history),
        state_(static_cast<size_t>(net_.state_size())),
        normalized_(common::kPolicyObsSize),
        walker_(env::WalkerOptions{.hardcore = mixture.config.hardcore,
                                   .max_episode_steps = mixture.config.max_episode_steps}) {
    // The oracle acts through the gate's output layer: zero weights and a
    // bias of +-20, whose tanh is +-1 in float, so g is exactly 1 or 0.
    const common::MixturePolicy& m = *net_.mixture();
    const int h = m.shape().gate_hidden;
    const size_t out_w = static_cast<size_t>(m.gate_offset()) +
                         static_cast<size_t>(h) * net_.input_size() + static_cast<size_t>(h);
    if (oracle_) std::fill(params_.begin() + static_cast<long>(out_w), params_.end() - 1, 0.0f);
  }

  void Run(uint64_t seed, const GateLabel& label, GateEpisode* e) {
    const int n = net_.input_size();
    const env::Observation first = walker_.Reset(seed);
    const auto obstacles = env::CourseObstacles(walker_.terrain());
    std::fill(state_.begin(), state_.end(), 0.0f);
    mixture_.normalizer.Apply(first.data(), normalized_.data());
    history_.Reset(normalized_.data());
    bool terminated = false;
    for (;;) {
      const float* x = history_.stacked().data();
      const bool want_b = WantExpertB(obstacles, label, walker_.body_states()[0].x);
      e->inputs.insert(e->inputs.end(), x, x + n);
      e->labels.push_back(want_b ? 1 : 0);
      if (oracle_) params_.back() = want_b ? 20.0f : -20.0f;
      e->agree += (net_.mixture()->Gate(params_.data(), x) >= 0.5f) == want_b;
      std::array<float, common::kPolicyActionSize> a{};
      net_.Step(params_.data(), x, state_.data(), a.data());
      const auto r = walker_.Step(env::Action{a[0], a[1], a[2], a[3]});
      e->ret += r->reward;
      terminated = r->terminated;
      if (r->terminated || r->truncated) break;
      mixture_.normalizer.Apply(r->obs.data(), normalized_.data());
      history_.Push(normalized_.data());
    }
    e->end = env::EndOf(terminated, walker_.game_over(), walker_.body_states()[0].x);
  }

 private:
  const worker::CheckpointPolicy& mixture_;
  bool oracle_;
  common::PolicyNetwork net_;
  std::vector<float> params_;
  common::ObservationHistory history_;
  std::vector<float> state_;
  std::vector<float> normalized_;
  env::BipedalWalker walker_;
};

}  // namespace

GateRollouts RollOutGate(const worker::CheckpointPolicy& mixture,
                         const std::vector<uint64_t>& seeds, bool oracle, const GateLabel& label,
                         int threads, const std::function<void(size_t done)>& progress) {
  std::vector<GateEpisode> episodes(seeds.size());
  worker::ForEachEpisode(
      seeds.size(), threads,
      [&]() -> std::function<void(size_t)> {
        auto runner = std::make_shared<GateEpisodeRunner>(mixture, oracle);
        return [&, runner](size_t k) { runner->Run(seeds[k], label, &episodes[k]); };
      },
      progress);
  GateRollouts out;
  size_t steps = 0, agree = 0;
  for (const GateEpisode& e : episodes) {
    out.inputs.insert(out.inputs.end(), e.inputs.begin(), e.inputs.end());
    out.labels.insert(out.labels.end(), e.labels.begin(), e.labels.end());
    out.returns.push_back(e.ret);
    out.finished += e.end == env::EpisodeEnd::kFinished;
    out.fallen += e.end == env::EpisodeEnd::kFallen;
    steps += e.labels.size();
    agree += e.agree;
  }
  out.gate_agreement = steps ? static_cast<double>(agree) / static_cast<double>(steps) : 0;
  return out;
}

Status WriteMixtureCheckpoint(const worker::CheckpointPolicy& policy, const std::string& path) {
  wire::EsCheckpoint c;
  c.set_format_version(1);
  c.set_run_id("mix");
  proto::ToWire(policy.config, c.mutable_config());
  c.set_generation(0);
  c.mutable_params()->Assign(policy.params.begin(), policy.params.end());
  c.set_adam_t(0);
  c.mutable_adam_m()->Resize(static_cast<int>(policy.params.size()), 0.0);
  c.mutable_adam_v()->Resize(static_cast<int>(policy.params.size()), 0.0);
  proto::ToWire(policy.obs_totals, c.mutable_obs_totals());
  return run::WriteCheckpointFile(path, c);
}

}  // namespace strider::app
