// Hands out the work units of one generation and takes them back: pending
// units go to workers that ask, a unit whose lease runs out or whose worker
// dies goes back to pending, and the first result for a unit wins. When
// nothing is pending, an idle worker gets a backup copy of the unit leased
// longest ago to another worker (once per unit), so that the end of a
// generation does not wait on units queued behind a slow or busy worker. Pure logic:
// time is passed in, no sockets, so every rule is testable on its own.
// Not thread-safe; the coordinator's one thread owns it.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace strider::coordinator {

enum class UnitKindTag { kTrain, kEval };

struct UnitSpec {
  uint64_t id = 0;  // index within the generation
  UnitKindTag kind = UnitKindTag::kTrain;
  std::vector<uint32_t> items;  // pair indices (train) or eval episode indices
};

// kBackupDuplicate: the second result of a unit that was backed up (expected,
// not an error); kDuplicate: any other repeated result.
enum class Completion { kAccepted, kDuplicate, kBackupDuplicate, kStale, kUnknownUnit };

class UnitScheduler {
 public:
  // Starts generation `generation` with these units, all pending.
  void StartGeneration(uint64_t generation, std::vector<UnitSpec> units);

  // A pending unit for `worker`, leased until now_ms + lease_ms; else a backup
  // copy of another worker's oldest lease; nullptr if neither exists. The
  // pointer lives until the next StartGeneration.
  const UnitSpec* Assign(const std::string& worker, int64_t now_ms, int64_t lease_ms);

  // Marks a unit done. kStale for another generation, kDuplicate if already
  // done, kUnknownUnit for an id this generation does not have.
  Completion Complete(uint64_t generation, uint64_t unit_id);

  // Whether `unit_id` of the generation just before this one had a backup
  // copy: its slower result then arrives late, as expected.
  bool BackedUpInPreviousGeneration(uint64_t generation, uint64_t unit_id) const;

  // The units leased to `worker` go back to pending (it died or left).
  int ReleaseWorker(const std::string& worker);
  // Units whose lease ran out go back to pending. Returns how many.
  int ExpireLeases(int64_t now_ms);

  uint64_t generation() const { return generation_; }
  const UnitSpec& unit(uint64_t id) const { return units_[id]; }
  bool done() const { return completed_ == units_.size(); }
  size_t num_units() const { return units_.size(); }
  size_t num_pending() const { return pending_.size(); }
  size_t num_completed() const { return completed_; }
  int reassigned() const { return reassigned_; }  // this generation, so far
  int backups() const { return backups_; }        // this generation, so far

 private:
  enum class State { kPending, kLeased, kDone };
  struct Slot {
    State state = State::kPending;
    std::string worker;
    int64_t deadline_ms = 0;
    bool backed_up = false;
  };
  const UnitSpec* AssignBackup(const std::string& worker);
  void Requeue(uint64_t id);

  uint64_t generation_ = 0;
  std::vector<UnitSpec> units_;
  std::vector<Slot> slots_;
  std::vector<bool> previous_backed_up_;  // by unit id, generation_ - 1
  std::deque<uint64_t> pending_;          // in unit order, requeued ones at the front
  size_t completed_ = 0;
  int reassigned_ = 0;
  int backups_ = 0;
};

}  // namespace strider::coordinator
