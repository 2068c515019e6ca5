// Verified results (the config's `verify`, a share from 0 to 1): ES results
// are a deterministic function of the generation's data and the unit, so two
// honest workers return the same bits for a unit. This picks which units of a
// generation are computed twice (at random, from a generator of the
// coordinator's own, so a worker cannot tell which of its units are checked),
// keeps the first result of each until a second one, from another worker,
// arrives, and says whether the two agree bit for bit. A disagreement is
// settled by the coordinator computing the unit itself (es_coordinator.cc).
// Pure logic, no sockets, no time. Not thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "proto/wire.pb.h"

namespace strider::coordinator {

// Whether two results of a unit are the same bits: every outcome's return
// and steps, and the observation sums.
bool SameResult(const wire::UnitResult& a, const wire::UnitResult& b);

class VerifiedUnits {
 public:
  VerifiedUnits();  // seeds its generator from std::random_device

  // A new generation of `num_units` units, each verified with probability
  // `share` (all of them at 1, none at 0). Returns the verified units' ids.
  std::vector<uint64_t> StartGeneration(size_t num_units, double share);
  bool verified(uint64_t unit) const { return unit < verified_.size() && verified_[unit]; }

  enum class Vote {
    kFirst,       // the first result: kept until a second one
    kAgree,       // a second, from another worker, the same bits: the unit is done
    kDisagree,    // a second that differs: settle it (Settling)
    kSameWorker,  // the first result's worker again: a duplicate
    kSettled,     // the unit is being settled or done: nothing to add
  };
  // A (validated) result for a verified unit from a worker it was given to.
  Vote Add(uint64_t unit, const std::string& worker, const wire::UnitResult& result);

  // The first result kept for `unit` and its worker (nullptr if none).
  const wire::UnitResult* first(uint64_t unit) const;
  const std::string* first_worker(uint64_t unit) const;
  // The unit is being settled (or computed by the coordinator): no more votes.
  void Settle(uint64_t unit) { settled_[unit] = true; }
  // Drops `worker`'s first results (a liar's): those units wait for two again.
  void Forget(const std::string& worker);
  // Units whose first result is in, not settled.
  std::vector<uint64_t> Waiting() const;

 private:
  struct First {
    std::string worker;
    wire::UnitResult result;
  };
  std::mt19937_64 rng_;
  std::vector<bool> verified_;
  std::map<uint64_t, First> first_;
  std::map<uint64_t, bool> settled_;
};

}  // namespace strider::coordinator
