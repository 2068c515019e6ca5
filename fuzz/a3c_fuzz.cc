// Fuzz target: every A3C decoder of untrusted input. The first byte picks
// which; the rest is the input:
//   0  an A3C checkpoint's bytes (ParseA3cCheckpoint, then what --resume
//      does with them: ParamServer::Restore);
//   1  an A3C config file's text (run::ParseConfig);
//   2  a push's body as the parameter server gets it (DecodeBody,
//      ValidateA3cPush, then the ParamServer's rules);
//   3  a parameters message as a learner gets it (DecodeBody,
//      ValidateA3cParams, then a rollout on those parameters).
// Invariants: a refusal is an error with a message; what is accepted keeps
// the server's parameters and normaliser finite, a saved config reads back
// the same, and accepted parameters give a finite gradient.
#include <cmath>
#include <memory>
#include <string>

#include "config/a3c_shape.h"
#include "coordinator/param_server.h"
#include "fuzz/fuzz_support.h"
#include "proto/a3c_messages.h"
#include "proto/codec.h"
#include "proto/convert.h"
#include "run/a3c_checkpoint.h"
#include "run/config_file.h"
#include "worker/a3c_learner.h"

namespace strider::fuzz {
namespace {

// The run pushes and parameters belong to: a small network (217
// parameters), one walker per learner, 4-step rollouts.
config::A3cConfig SmallRun() {
  config::A3cConfig c;
  c.hidden = {4};
  c.envs_per_learner = 1;
  c.n_steps = 4;
  return c;
}

void CheckFinite(const std::vector<float>& v) {
  for (float x : v) STRIDER_FUZZ_CHECK(std::isfinite(x));
}

void Checkpoint(std::string_view bytes) {
  auto ckpt = run::ParseA3cCheckpoint(bytes, "fuzz.pb");
  if (!ckpt.ok()) {
    STRIDER_FUZZ_CHECK(!ckpt.status().message().empty());
    return;
  }
  const auto& m = ckpt->message;
  const int n = common::ActorCritic(config::A3cShape(ckpt->config)).num_params();
  STRIDER_FUZZ_CHECK(m.params_size() == n);
  if (n > 200000) return;  // legitimate, only slow
  coordinator::ParamServer ps({m.params().begin(), m.params().end()},
                              coordinator::RulesOf(ckpt->config));
  const Status s =
      ps.Restore(m.version(), {m.rmsprop_v().begin(), m.rmsprop_v().end()},
                 {m.staleness_histogram().begin(), m.staleness_histogram().end()},
                 {m.pushes_applied(), m.pushes_stale(), m.pushes_duplicate(), m.pushes_invalid()});
  if (!s.ok()) {
    STRIDER_FUZZ_CHECK(!s.message().empty());
    return;
  }
  // A resumed server's first update keeps the parameters finite.
  std::vector<double> g(static_cast<size_t>(n), 1e-3);
  ps.Apply(coordinator::Push{"fuzz", 1, ps.version(), g});
  CheckFinite(ps.params());
  common::ObsNormalizer norm(common::kPolicyObsSize);
  norm.Update(ckpt->obs_totals);
  CheckFinite(norm.mean());
  CheckFinite(norm.std());
}

void Config(std::string_view text) {
  auto c = run::ParseConfig<config::A3cConfig>(text, "fuzz.toml", config::A3cConfig{});
  if (!c.ok()) {
    STRIDER_FUZZ_CHECK(!c.status().message().empty());
    return;
  }
  STRIDER_FUZZ_CHECK(config::ValidateA3cConfig(*c).ok());
  auto again =
      run::ParseConfig<config::A3cConfig>(run::ConfigToToml(*c), "saved.toml", config::A3cConfig{});
  STRIDER_FUZZ_CHECK(again.ok());
  STRIDER_FUZZ_CHECK(proto::SameConfig(*c, *again));
}

void Push(std::string_view body) {
  static const config::A3cConfig run = SmallRun();
  static const int n = common::ActorCritic(config::A3cShape(run)).num_params();
  wire::A3cPush push;
  if (Status rej = proto::DecodeBody(body, proto::WireLimits{}, &push); !rej.ok()) {
    STRIDER_FUZZ_CHECK(!rej.message().empty());
    return;
  }
  auto stats = proto::ValidateA3cPush(run, n, push);
  if (!stats.ok()) {
    STRIDER_FUZZ_CHECK(!stats.status().message().empty());
    return;
  }
  STRIDER_FUZZ_CHECK(stats->count == push.steps());
  // Merged into a server's totals, the normaliser stays finite.
  common::ObsStats total(common::kPolicyObsSize);
  total.Merge(*stats);
  common::ObsNormalizer norm(common::kPolicyObsSize);
  norm.Update(total);
  CheckFinite(norm.mean());
  CheckFinite(norm.std());
  // The rules: a non-finite gradient is refused; anything applied keeps the
  // parameters finite (pushes are clipped).
  coordinator::ParamServer ps(common::ActorCritic(config::A3cShape(run)).InitParams(1),
                              coordinator::RulesOf(run));
  const std::vector<double> g(push.gradient().begin(), push.gradient().end());
  bool finite = true;
  for (double x : g) finite = finite && std::isfinite(x);
  const auto outcome = ps.Apply(coordinator::Push{"fuzz", push.push_seq(), push.version(), g});
  if (!finite) STRIDER_FUZZ_CHECK(outcome == coordinator::PushOutcome::kInvalid);
  CheckFinite(ps.params());
}

void Params(std::string_view body) {
  static const config::A3cConfig run = SmallRun();
  static worker::A3cLearner* learner = new worker::A3cLearner(run, 0);
  wire::A3cParams p;
  if (Status rej = proto::DecodeBody(body, proto::WireLimits{}, &p); !rej.ok()) {
    STRIDER_FUZZ_CHECK(!rej.message().empty());
    return;
  }
  if (Status err = proto::ValidateA3cParams(p, learner->model().num_params()); !err.ok()) {
    STRIDER_FUZZ_CHECK(!err.message().empty());
    return;
  }
  learner->SetNormalizer({p.obs_mean().begin(), p.obs_mean().end()},
                         {p.obs_std().begin(), p.obs_std().end()});
  const auto r = learner->Rollout({p.params().begin(), p.params().end()});
  STRIDER_FUZZ_CHECK(r.steps == run.n_steps);
  for (double g : r.gradient) STRIDER_FUZZ_CHECK(std::isfinite(g));
}

}  // namespace

void OneInput(const uint8_t* data, size_t size) {
  if (size == 0) return;
  const std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 4) {
    case 0:
      Checkpoint(rest);
      break;
    case 1:
      Config(rest);
      break;
    case 2:
      Push(rest);
      break;
    default:
      Params(rest);
      break;
  }
}

}  // namespace strider::fuzz
