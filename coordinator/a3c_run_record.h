// The A3C run as its checkpoints record it: the learning state (the config,
// the network, the parameter server, the observation sums and the normaliser
// made from them) and the run's counters; a push taken into them; the
// checkpoint made of them with the socket's run id and traffic; and the two
// ways a run's state comes from a file: --resume from its own latest
// checkpoint, or a warm start from another run's parameters. Free of time
// but for the session's start (elapsed()). Not thread-safe.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "base/status.h"
#include "common/actor_critic.h"
#include "common/normalizer.h"
#include "common/policy_spec.h"
#include "config/a3c_config.h"
#include "coordinator/a3c_evaluations.h"
#include "coordinator/param_server.h"
#include "coordinator/run_start.h"
#include "coordinator/server_socket.h"
#include "proto/checkpoint.pb.h"
#include "proto/wire.pb.h"

namespace strider::coordinator {

// The run's counts (checkpointed).
struct A3cCounters {
  uint64_t env_steps = 0;        // training env steps of the pushes taken
  uint64_t episodes = 0;         // training episodes those pushes ended
  uint64_t pushes_total = 0;     // every push received, taken or refused
  uint64_t next_learner_id = 0;  // the id the next new learner gets
  double elapsed_before = 0;     // seconds from earlier sessions of this run
  double best_eval = -1e300;     // the best evaluation return so far
};

struct A3cRunRecord {
  // A new run of `config`: the initial parameters of config.seed.
  explicit A3cRunRecord(const config::A3cConfig& config);

  config::A3cConfig config;
  common::ActorCritic model;  // its shape: config::A3cShape(config)
  ParamServer ps;             // parameters, optimizer, version, staleness, push counts
  common::ObsStats obs_totals{common::kPolicyObsSize};       // every push's, merged in push order
  common::ObsNormalizer normalizer{common::kPolicyObsSize};  // made from obs_totals
  A3cCounters counters;
  // When this session started (not checkpointed: elapsed() is).
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();

  // Seconds over all sessions of the run, now.
  double elapsed() const {
    return counters.elapsed_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  // The learning-rate schedule's factor at the env steps so far.
  double LrScale() const;
  bool Done() const { return counters.env_steps >= config.total_steps; }

  // The parameter server's rules (ParamServer::Check) on a push: OK if it
  // would take it (to apply, or to drop as too stale); else the push is
  // counted, not applied, and the error (kInvalid, kDuplicate) says why.
  Status Check(const Push& p);
  // A push taken (it passed the parameter server's and the learner's rules):
  // its gradient applied (or dropped, too stale), its observation sums
  // `stats` merged, its steps and episodes counted. The rollout's steps and
  // observations are real either way; only a too-stale push's gradient is
  // dropped. While the run is within config.value_warmup_steps, the
  // gradient's policy part (the mean network and log_std) is zeroed first:
  // only the value network learns.
  PushOutcome Take(Push p, const wire::A3cPush& push, const common::ObsStats& stats);
  // Whether a push taken now has its policy part held (value warm-up).
  bool WarmingUpValue() const { return counters.env_steps < config.value_warmup_steps; }

  // The current parameters and normaliser, as a learner is sent them.
  wire::A3cParams Params() const;
  // What an evaluation runs on, now; `train_return`: the running training mean.
  A3cEvalSnapshot Snapshot(double train_return) const;
};

// The checkpoint of the run now: `run`, the next evaluation mark of
// `evals`, and `socket`'s run id and wire traffic.
wire::A3cCheckpoint MakeA3cCheckpoint(const A3cRunRecord& run, const A3cEvaluations& evals,
                                      const ServerSocket& socket);

// best.pb: the checkpoint of the run now (MakeA3cCheckpoint) with the
// parameters, observation sums, env steps and version evaluated in `s`.
wire::A3cCheckpoint MakeA3cBestCheckpoint(const A3cRunRecord& run, const A3cEvalSnapshot& s,
                                          const A3cEvaluations& evals, const ServerSocket& socket);

// --resume: `*run` (with its config), `evals`' next mark and `socket`'s
// run id and traffic from run_dir's checkpoint (latest.pb; with `fall_back`,
// the newest good one if it is damaged), and the metrics rows past it
// dropped; logs where it resumed from. `asked`, if any, is what the command
// asks of the saved configuration (ApplyResumeRequest: only total_steps may
// change). The error starts "cannot resume".
Status ResumeA3cRun(const std::string& run_dir, bool fall_back, A3cRunRecord* run,
                    A3cEvaluations* evals, ServerSocket* socket,
                    const std::optional<ResumeRequest<config::A3cConfig>>& asked = std::nullopt);

// A new run of `*run`'s config: checks it, gives `socket` a new run id and,
// with `init_from` (an A3C checkpoint path), takes that run's parameters and
// observation statistics with a fresh optimizer; its network must be this
// config's. The error says which step failed.
Status StartA3cRun(const std::string& init_from, A3cRunRecord* run, ServerSocket* socket);

}  // namespace strider::coordinator
