// The A3C parameter server's rules, free of sockets and time: it holds the
// parameters and the optimizer, applies pushed gradients one at a time, and
// bumps the version with each applied push. Every push carries (worker,
// sequence number, parameter version it was computed on):
//  - staleness = current version - that version; pushes staler than
//    max_staleness are dropped, the others applied with weight 1 or
//    1 / (1 + staleness) (StaleWeighting::kInverse);
//  - a sequence number not above the worker's last one is a duplicate;
//  - a gradient of the wrong size, with a non-finite entry, or computed on a
//    version from the future is invalid.
// Staleness is counted in a histogram (bins 0..max_staleness, then one for
// all beyond), for the metrics. Not thread-safe: the server's thread owns it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "base/status.h"
#include "common/rmsprop.h"
#include "config/a3c_config.h"

namespace strider::coordinator {

enum class StaleWeighting { kNone, kInverse };

struct ParamServerOptions {
  int max_staleness = 8;                             // pushes staler than this are dropped
  StaleWeighting weighting = StaleWeighting::kNone;  // down-weighting of stale pushes
  double max_grad_norm = 0.5;                        // clip each push to this L2 norm (0 = off)
  common::RmsPropOptions optimizer;
};

// The rules an A3C run's configuration sets (staleness bound and weighting,
// clipping, RMSProp's step size, rho and epsilon).
ParamServerOptions RulesOf(const config::A3cConfig& config);

struct Push {
  std::string worker;
  uint64_t seq = 0;      // the worker's push counter, increasing from 1
  uint64_t version = 0;  // the parameter version the gradient was computed on
  std::vector<double> gradient;
};

enum class PushOutcome { kApplied, kDroppedStale, kDuplicate, kInvalid };

class ParamServer {
 public:
  ParamServer(std::vector<float> params, ParamServerOptions options);

  // step_scale multiplies the optimizer's step (the learning-rate schedule).
  PushOutcome Apply(const Push& push, double step_scale = 1.0);
  // What Apply would make of `push`, changing and counting nothing: kInvalid,
  // kDuplicate, or kApplied for a push it would take (applied or too stale).
  PushOutcome Check(const Push& push) const;
  // A worker that left or died: its sequence numbers are forgotten, so a new
  // connection under the same name starts from 1 again.
  void ForgetWorker(const std::string& worker) { last_seq_.erase(worker); }

  // Resume from a checkpoint: the version, the optimizer's state, the
  // histogram and the outcome counts. Fails, changing nothing, on a size
  // mismatch or a bad optimizer state.
  Status Restore(uint64_t version, std::vector<double> optimizer_state,
                 const std::vector<uint64_t>& histogram, const std::vector<uint64_t>& counts);
  const std::vector<double>& optimizer_state() const { return optimizer_.v(); }

  uint64_t version() const { return version_; }
  const std::vector<float>& params() const { return params_; }
  // counts[s] = applied or dropped pushes of staleness s; the last bin holds
  // every staleness above max_staleness.
  const std::vector<uint64_t>& staleness_histogram() const { return histogram_; }
  uint64_t count(PushOutcome o) const { return outcomes_[static_cast<int>(o)]; }

 private:
  ParamServerOptions options_;
  std::vector<float> params_;
  common::RmsProp optimizer_;
  uint64_t version_ = 0;
  std::map<std::string, uint64_t> last_seq_;
  std::vector<uint64_t> histogram_;
  uint64_t outcomes_[4] = {0, 0, 0, 0};
};

}  // namespace strider::coordinator
