// The A3C parameter server's evaluations during a run: a snapshot of the
// parameters and normaliser is taken by the push that crosses each
// eval_every_steps mark (so what is evaluated does not depend on timing),
// queued, and evaluated in order, one at a time, in a thread of its own
// while pushes go on. The server writes each result (its metrics row, and
// best.pb when it is the best so far).
#pragma once

#include <deque>
#include <functional>
#include <future>
#include <optional>

#include "common/normalizer.h"
#include "coordinator/a3c_server.h"

namespace strider::coordinator {

// What an evaluation ran on, kept until it reports: when (env steps,
// parameter version, seconds into the run, the running training return),
// the whole actor-critic vector, the observation sums and the normaliser
// built from them.
struct A3cEvalSnapshot {
  uint64_t env_steps = 0, version = 0;
  double elapsed = 0, train_return = 0;
  std::vector<float> params;
  common::ObsStats obs_totals;
  std::vector<float> obs_mean, obs_std;
};

class A3cEvaluations {
 public:
  using OnResult = std::function<void(const A3cEvalSnapshot&, const A3cEvalResult&)>;

  // `evaluate` runs one (none: there are no evaluations).
  explicit A3cEvaluations(A3cEvaluator evaluate) : evaluate_(std::move(evaluate)) {}

  // Whether a snapshot is due at `env_steps` with marks every `every_steps`
  // (never without an evaluator, or with every_steps 0).
  bool Due(uint64_t env_steps, uint64_t every_steps) const {
    return evaluate_ && every_steps > 0 && env_steps >= next_steps_;
  }
  // Queues `snap` (taken at snap.env_steps) and moves the next mark past it.
  void Take(A3cEvalSnapshot snap, uint64_t every_steps);
  // At the end of a run: makes a snapshot of the final parameters due,
  // unless the last one was taken at `env_steps`.
  void DueAtEnd(uint64_t env_steps) {
    if (last_taken_ != env_steps) next_steps_ = env_steps;
  }

  // Starts the next queued snapshot's evaluation unless one is running; the
  // first `policy_params` entries of its parameters are the policy evaluated.
  void StartNext(const config::A3cConfig& config, int policy_params);
  // If the running evaluation is done (with `wait`: once it is), hands its
  // snapshot and result to `on_result`.
  void Collect(bool wait, const OnResult& on_result);
  // Evaluates what is queued, in order, handing each result to `on_result`,
  // until `stop_writing()` says a write failed: then only the running
  // evaluation is waited for.
  void Finish(const config::A3cConfig& config, int policy_params,
              const std::function<bool()>& stop_writing, const OnResult& on_result);

  // The next mark (checkpointed, so a resumed run evaluates where it would have).
  uint64_t next_steps() const { return next_steps_; }
  void set_next_steps(uint64_t steps) { next_steps_ = steps; }
  // The mean return of the last evaluation collected, if any (the status line's).
  std::optional<double> last_mean() const { return last_mean_; }

 private:
  A3cEvaluator evaluate_;
  uint64_t next_steps_ = 0;
  std::optional<uint64_t> last_taken_;  // env steps of the last snapshot taken
  std::optional<double> last_mean_;
  std::deque<A3cEvalSnapshot> queued_;  // taken, not evaluated yet
  A3cEvalSnapshot running_;             // the one being evaluated
  std::future<A3cEvalResult> future_;
};

}  // namespace strider::coordinator
