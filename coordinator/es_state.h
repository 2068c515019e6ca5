// The ES run's state and its generation step, free of sockets and time:
// the parameters, Adam's moments, the observation statistics, the episode
// cap; the units a generation consists of; the results collected for it; and
// the update once every pair is in. Everything the update reads is indexed by
// pair or unit, never by arrival, so the result does not depend on which
// worker ran what, or on how many there were.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "common/adam.h"
#include "common/noise.h"
#include "common/normalizer.h"
#include "config/es_config.h"
#include "coordinator/unit_scheduler.h"
#include "proto/checkpoint.pb.h"
#include "proto/wire.pb.h"

namespace strider::coordinator {

// One generation's summary, for the status line and the metrics.
struct GenerationStats {
  uint64_t generation = 0;
  double mean_return = 0, max_return = 0, min_return = 0;  // training episodes (shaped)
  uint64_t train_steps = 0;
  uint64_t eval_steps = 0;
  std::optional<double> eval_return;  // mean over held-out episodes, when evaluated
  std::optional<double> eval_std;
  int episode_step_cap = 0;  // the cap this generation ran with
};

// A unit's result, checked against its unit and converted from the wire
// once (EsState::CheckResult): what StoreResult keeps and the coordinator counts.
struct CheckedResult {
  std::vector<double>
      returns;  // by outcome: a train unit's episode pairs (+, -), an eval unit's episodes
  std::vector<uint32_t> steps;  // the same outcomes' step counts
  common::ObsStats obs_stats;   // a train unit's observation sums (eval units: empty)
  uint64_t total_steps = 0;     // the sum of `steps`
  uint64_t episodes() const { return returns.size(); }
};

class EsState {
 public:
  explicit EsState(const config::EsConfig& config);

  const config::EsConfig& config() const { return config_; }
  uint64_t generation() const { return generation_; }
  bool finished() const { return generation_ >= static_cast<uint64_t>(config_.generations); }
  const std::vector<float>& params() const { return params_; }
  const common::ObsStats& obs_totals() const { return obs_totals_; }
  int num_pairs() const { return config_.population / 2; }
  // Episode pairs a generation trains on: each antithetic pair on each of its
  // episodes_per_candidate terrains. Episode pair q is pair q / k on terrain
  // q % k (k = episodes_per_candidate): a train unit's items.
  int num_episode_pairs() const { return num_pairs() * config_.episodes_per_candidate; }
  bool evaluates_this_generation() const;

  // The data every episode of the current generation is evaluated with.
  void FillGenerationData(wire::GenerationData* out) const;
  // The current generation's units: train units of pairs_per_unit episode
  // pairs, then,
  // when it evaluates, eval units of two episodes each.
  std::vector<UnitSpec> MakeUnits() const;

  // Checks a result against its unit (outcome count, finite returns, step
  // counts within the limit, statistics of the right size and finite) and
  // converts it; the error says which check failed.
  StatusOr<CheckedResult> CheckResult(const UnitSpec& unit, const wire::UnitResult& result) const;
  // Stores a unit's checked result.
  void StoreResult(const UnitSpec& unit, const CheckedResult& result);

  // Once every unit is stored: ranks, gradient, Adam, statistics merge, new
  // episode cap; moves to the next generation. Returns the finished one's stats.
  GenerationStats Update();

  // Checkpoint state (counters live in the coordinator).
  void SaveTo(wire::EsCheckpoint* ckpt) const;
  // Restores from a checkpoint whose config equals this state's.
  Status RestoreFrom(const wire::EsCheckpoint& ckpt);
  // A warm start: takes another run's parameters and observation statistics
  // (the same network, or an MLP into an LSTM with the same history and
  // hidden layers: common::WarmStartParams), keeps generation 0 and a fresh
  // optimizer. On an error the state is unchanged.
  Status WarmStartFrom(const wire::EsCheckpoint& ckpt);

 private:
  // No unit's observation statistics in yet: a generation's start.
  void ClearUnitStats();

  config::EsConfig config_;
  common::NoiseSource noise_;
  int num_params_;
  uint64_t generation_ = 0;
  std::vector<float> params_;
  common::Adam adam_;
  common::ObsStats obs_totals_;
  common::ObsNormalizer normalizer_;
  int episode_step_cap_ = 0;

  // The current generation's results, by episode pair and by unit.
  std::vector<double> ret_pos_, ret_neg_;
  std::vector<uint32_t> steps_pos_, steps_neg_;
  // Train units' observation sums, by unit id, merged in unit order as soon
  // as every unit before them is in: into a copy of obs_totals_ (merged_),
  // which Update makes the new total. The same additions in the same order
  // as merging them all at the end, so the same bits; only the units that
  // came before an earlier one wait here, not a whole generation's.
  std::vector<std::optional<common::ObsStats>> unit_stats_;
  std::optional<common::ObsStats> merged_;  // obs_totals_ + units [0, stats_merged_)
  size_t stats_merged_ = 0;
  std::vector<double> eval_returns_;
  std::vector<uint32_t> eval_steps_;
};

}  // namespace strider::coordinator
