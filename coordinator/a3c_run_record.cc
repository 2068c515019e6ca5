#include "coordinator/a3c_run_record.h"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "common/policy_network.h"
#include "config/a3c_settings.h"
#include "config/a3c_shape.h"
#include "coordinator/run_start.h"
#include "proto/codec.h"
#include "proto/convert.h"
#include "run/a3c_checkpoint.h"
#include "run/config_file.h"
#include "run/run_files.h"
#include "run/settings_toml.h"

namespace strider::coordinator {
namespace {

constexpr const char* kModelKeys =
    "history, policy, lstm_size, hidden, gate_hidden, conv, conv_kernels, activation, "
    "mean_output, obs_transform";

// A warm start from an ES checkpoint whose policy is this run's mean network
// (common/actor_critic.h: the same layout, float for float; an MLP, an LSTM
// or a mixture): the mean network takes its parameters, log_std and the
// value network keep this run's own initial ones, the observation statistics
// are the ES run's.
Status WarmStartFromEs(const run::CheckpointBytes& file, A3cRunRecord* run) {
  auto init = run::ParseCheckpoint(file.bytes, file.path);
  if (!init.ok()) return init.status();
  auto es = proto::FromWire(init->config());
  if (!es.ok()) return Status::CorruptData("its configuration: " + es.status().message());
  const std::string theirs = common::DescribePolicy(*es);
  const std::string ours = common::DescribePolicy(config::PolicyConfigOf(run->config));
  if (theirs != ours) {
    return Status::InvalidArgument(
        "its ES policy is " + theirs + ", this run's mean network " + ours +
        "; warm-start from an ES run whose policy has this run's model keys (" + kModelKeys + ")");
  }
  auto stats = proto::FromWire(init->obs_totals(), common::kPolicyObsSize);
  if (!stats.ok()) return Status::CorruptData("its " + stats.status().message());
  std::vector<float> params = run->ps.params();
  const int n = run->model.policy_params();
  if (init->params_size() != n) {
    return Status::CorruptData("it holds " + std::to_string(init->params_size()) +
                               " parameters, this run's mean network has " + std::to_string(n));
  }
  std::copy(init->params().begin(), init->params().end(), params.begin());
  run->ps = ParamServer(std::move(params), RulesOf(run->config));
  run->obs_totals = *stats;
  run->normalizer.Update(run->obs_totals);
  return Status::Ok();
}

// A warm start's parameters and observation statistics from the checkpoint at
// `path` (an A3C run's: all of them; an ES run's: the mean network's), with a
// fresh optimizer.
Status WarmStart(const std::string& path, A3cRunRecord* run) {
  auto file = run::ReadCheckpointBytes(path);
  if (!file.ok()) return file.status();
  auto kind = run::CheckpointAlgorithm(file->bytes, file->path);
  if (!kind.ok()) return kind.status();
  if (*kind == run::CheckpointKind::kEs) return WarmStartFromEs(*file, run);
  auto init = run::ParseA3cCheckpoint(file->bytes, file->path);
  if (!init.ok()) return init.status();
  // The same model keys give the same networks (A3cShape), so the
  // parameters fit; the description names every key that shapes them.
  const std::string theirs = common::DescribePolicy(config::PolicyConfigOf(init->config));
  const std::string ours = common::DescribePolicy(config::PolicyConfigOf(run->config));
  if (theirs != ours) {
    return Status::InvalidArgument("its policy is " + theirs + ", this run's " + ours +
                                   "; warm-start from a run with the same model keys (" +
                                   kModelKeys + ")");
  }
  const auto& p = init->message.params();
  run->ps = ParamServer({p.begin(), p.end()}, RulesOf(run->config));
  run->obs_totals = init->obs_totals;
  run->normalizer.Update(run->obs_totals);
  return Status::Ok();
}

}  // namespace

A3cRunRecord::A3cRunRecord(const config::A3cConfig& c)
    : config(c), model(config::A3cShape(c)), ps(model.InitParams(c.seed), RulesOf(c)) {}

double A3cRunRecord::LrScale() const {
  if (!config.lr_decay) return 1.0;
  return std::max(
      0.0, 1.0 - static_cast<double>(counters.env_steps) / static_cast<double>(config.total_steps));
}

Status A3cRunRecord::Check(const Push& p) {
  switch (ps.Check(p)) {
    case PushOutcome::kInvalid:
      ps.Apply(p);  // counted, not applied
      return proto::Rejected(proto::Reject::kInvalid,
                             "gradient not finite, or computed on version " +
                                 std::to_string(p.version) + " (the server is at " +
                                 std::to_string(ps.version()) + ")");
    case PushOutcome::kDuplicate:
      ps.Apply(p);  // counted, not applied
      return proto::Rejected(proto::Reject::kDuplicate, "seen already");
    case PushOutcome::kApplied:
    case PushOutcome::kDroppedStale:
      break;
  }
  return Status::Ok();
}

PushOutcome A3cRunRecord::Take(Push p, const wire::A3cPush& push, const common::ObsStats& stats) {
  if (WarmingUpValue()) {
    std::fill(p.gradient.begin(), p.gradient.begin() + model.value_offset(), 0.0);
  }
  const PushOutcome outcome = ps.Apply(p, LrScale());
  obs_totals.Merge(stats);
  normalizer.Update(obs_totals);
  counters.env_steps += push.steps();
  counters.episodes += static_cast<uint64_t>(push.episodes_size());
  return outcome;
}

wire::A3cParams A3cRunRecord::Params() const {
  wire::A3cParams p;
  p.set_version(ps.version());
  p.mutable_params()->Assign(ps.params().begin(), ps.params().end());
  p.mutable_obs_mean()->Assign(normalizer.mean().begin(), normalizer.mean().end());
  p.mutable_obs_std()->Assign(normalizer.std().begin(), normalizer.std().end());
  return p;
}

A3cEvalSnapshot A3cRunRecord::Snapshot(double train_return) const {
  return {.env_steps = counters.env_steps,
          .version = ps.version(),
          .elapsed = elapsed(),
          .train_return = train_return,
          .params = ps.params(),
          .obs_totals = obs_totals,
          .obs_mean = normalizer.mean(),
          .obs_std = normalizer.std()};
}

wire::A3cCheckpoint MakeA3cCheckpoint(const A3cRunRecord& run, const A3cEvaluations& evals,
                                      const ServerSocket& socket) {
  const ParamServer& ps = run.ps;
  wire::A3cCheckpoint c;
  c.set_format_version(run::kA3cCheckpointFormat);
  c.set_run_id(socket.run_id());
  proto::ToWire(run.config, c.mutable_config());
  c.set_version(ps.version());
  c.mutable_params()->Assign(ps.params().begin(), ps.params().end());
  c.mutable_rmsprop_v()->Assign(ps.optimizer_state().begin(), ps.optimizer_state().end());
  proto::ToWire(run.obs_totals, c.mutable_obs_totals());
  c.set_env_steps(run.counters.env_steps);
  c.set_episodes(run.counters.episodes);
  c.set_elapsed_seconds(run.elapsed());
  c.set_best_eval_return(run.counters.best_eval);
  c.set_wire_bytes_in(socket.bytes_in());
  c.set_wire_bytes_out(socket.bytes_out());
  c.set_next_eval_steps(evals.next_steps());
  c.set_next_learner_id(run.counters.next_learner_id);
  const auto& hist = ps.staleness_histogram();
  c.mutable_staleness_histogram()->Assign(hist.begin(), hist.end());
  c.set_pushes_applied(ps.count(PushOutcome::kApplied));
  c.set_pushes_stale(ps.count(PushOutcome::kDroppedStale));
  c.set_pushes_duplicate(ps.count(PushOutcome::kDuplicate));
  c.set_pushes_invalid(ps.count(PushOutcome::kInvalid));
  c.set_pushes_total(run.counters.pushes_total);
  return c;
}

wire::A3cCheckpoint MakeA3cBestCheckpoint(const A3cRunRecord& run, const A3cEvalSnapshot& s,
                                          const A3cEvaluations& evals, const ServerSocket& socket) {
  wire::A3cCheckpoint c = MakeA3cCheckpoint(run, evals, socket);
  c.mutable_params()->Assign(s.params.begin(), s.params.end());
  proto::ToWire(s.obs_totals, c.mutable_obs_totals());
  c.set_env_steps(s.env_steps);
  c.set_version(s.version);
  return c;
}

Status ResumeA3cRun(const std::string& run_dir, bool fall_back, A3cRunRecord* run,
                    A3cEvaluations* evals, ServerSocket* socket,
                    const std::optional<ResumeRequest<config::A3cConfig>>& asked) {
  std::string from;
  auto ckpt = LoadResumePoint(run_dir, "steps-", fall_back, run::ParseA3cCheckpoint,
                              run::LoadA3cCheckpoint, &from);
  if (!ckpt.ok()) return ckpt.status();
  const wire::A3cCheckpoint& m = ckpt->message;
  run->config = ckpt->config;
  if (asked) {
    const uint64_t saved_length = run->config.total_steps;
    if (Status s = ApplyResumeRequest(*asked, config::A3cSettings(), "total_steps",
                                      &config::A3cConfig::total_steps, m.env_steps(), run_dir,
                                      run::ConfigToToml<config::A3cConfig>, &run->config);
        !s.ok()) {
      return s;
    }
    if (run->config.lr_decay && run->config.total_steps != saved_length) {
      spdlog::warn(
          "lr_decay is on: the learning rate now decays to 0 at the new total_steps, from {:.3f} "
          "of its start now",
          1.0 - static_cast<double>(m.env_steps()) / static_cast<double>(run->config.total_steps));
    }
  }
  run->model = common::ActorCritic(config::A3cShape(run->config));
  run->ps = ParamServer({m.params().begin(), m.params().end()}, RulesOf(run->config));
  const std::vector<uint64_t> counts = {m.pushes_applied(), m.pushes_stale(), m.pushes_duplicate(),
                                        m.pushes_invalid()};
  if (Status s =
          run->ps.Restore(m.version(), {m.rmsprop_v().begin(), m.rmsprop_v().end()},
                          {m.staleness_histogram().begin(), m.staleness_histogram().end()}, counts);
      !s.ok()) {
    return s.Context("cannot resume from " + run_dir);
  }
  run->obs_totals = ckpt->obs_totals;
  run->normalizer.Update(run->obs_totals);
  socket->set_run_id(m.run_id());
  socket->RestoreTraffic(m.wire_bytes_in(), m.wire_bytes_out());
  run->counters = {.env_steps = m.env_steps(),
                   .episodes = m.episodes(),
                   .pushes_total = m.pushes_total(),
                   .next_learner_id = m.next_learner_id(),
                   .elapsed_before = m.elapsed_seconds(),
                   .best_eval = m.best_eval_return()};
  evals->set_next_steps(m.next_eval_steps());
  if (Status s = run::TruncateA3cMetrics(run_dir, run->counters.env_steps); !s.ok()) {
    return s.Context("cannot resume");
  }
  spdlog::info("resumed A3C run {} at {} env steps (version {}) from {}", socket->run_id(),
               run->counters.env_steps, run->ps.version(), from);
  spdlog::info("config: {}", run::toml_keys::DescribeSettings(run->config, config::A3cSettings()));
  return Status::Ok();
}

Status StartA3cRun(const std::string& init_from, A3cRunRecord* run, ServerSocket* socket) {
  if (Status s = config::ValidateA3cConfig(run->config); !s.ok()) return s;
  socket->set_run_id(run::NewRunId());
  spdlog::info("config: {}", run::toml_keys::DescribeSettings(run->config, config::A3cSettings()));
  if (init_from.empty()) return Status::Ok();
  if (Status s = WarmStart(init_from, run); !s.ok()) {
    return s.Context("cannot warm-start from " + init_from);
  }
  spdlog::info("warm start from {}", init_from);
  return Status::Ok();
}

}  // namespace strider::coordinator
