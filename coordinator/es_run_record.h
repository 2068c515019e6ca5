// The ES run's record beside its EsState: the counters its checkpoints carry
// (env steps and episodes, seconds over all sessions, the best evaluation)
// and the parameters an evaluation ran on; the checkpoint (and best.pb) made
// of the state, the record and the socket's run id and traffic; and the two
// ways a run's state comes from a file: --resume from its own latest
// checkpoint, or a warm start from another run's.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "base/status.h"
#include "common/normalizer.h"
#include "config/es_config.h"
#include "coordinator/es_state.h"
#include "coordinator/es_verifier.h"
#include "coordinator/run_start.h"
#include "coordinator/server_socket.h"
#include "proto/checkpoint.pb.h"

namespace strider::coordinator {

struct EsRunRecord {
  EsTotals totals;            // steps and episodes (checkpointed), late results (this session)
  EsTotals generation_start;  // `totals` when the generation under way started
  double elapsed_before = 0;  // seconds from earlier sessions of this run
  double best_eval = -1e300;  // the best evaluation return so far
  // When this session started (not checkpointed: elapsed() is).
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  // The parameters of the generation being evaluated and the statistics they
  // ran under, kept before its update in case the evaluation is a new best.
  std::vector<float> evaluated_params;
  common::ObsStats evaluated_obs_totals;

  // Before the update: keeps the evaluated parameters if `state`'s generation evaluates.
  void KeepEvaluated(const EsState& state) {
    if (!state.evaluates_this_generation()) return;
    evaluated_params = state.params();
    evaluated_obs_totals = state.obs_totals();
  }

  // A stop in mid-generation: the checkpoint holds the run as of the
  // generation's start (the resumed run computes it again), so the steps and
  // episodes of its results in so far are not counted.
  void DropUnfinishedGeneration() {
    totals.env_steps = generation_start.env_steps;
    totals.episodes = generation_start.episodes;
  }

  // Seconds over all sessions of the run, now.
  double elapsed() const {
    return elapsed_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
};

// The checkpoint of the run now: `state`, `record`, and `socket`'s run id and
// wire traffic.
wire::EsCheckpoint MakeEsCheckpoint(const EsState& state, const EsRunRecord& record,
                                    const ServerSocket& socket);

// best.pb: the checkpoint of the run now (MakeEsCheckpoint) with the
// parameters evaluated in `generation` (EsRunRecord::KeepEvaluated).
wire::EsCheckpoint MakeEsBestCheckpoint(const EsState& state, const EsRunRecord& record,
                                        const ServerSocket& socket, uint64_t generation);

// --resume: `*state` (with its config), `*record` and `socket`'s run id and
// traffic from run_dir's checkpoint (latest.pb; with `fall_back`, the newest
// good one if it is damaged), and the metrics rows past it dropped; logs
// where it resumed from. `asked`, if any, is what the command asks of the
// saved configuration (ApplyResumeRequest: only generations may change). The
// error starts "cannot resume: ".
Status ResumeEsRun(const std::string& run_dir, bool fall_back, EsState* state, EsRunRecord* record,
                   ServerSocket* socket,
                   const std::optional<ResumeRequest<config::EsConfig>>& asked = std::nullopt);

// A new run of `*state`'s config: checks it, gives `socket` a new run id and,
// with `init_from` (a checkpoint path), warm-starts `*state` from it
// (EsState::WarmStartFrom); warns if that file has no checksum.
Status StartEsRun(const std::string& init_from, EsState* state, ServerSocket* socket);

}  // namespace strider::coordinator
