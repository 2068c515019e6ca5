// Hands out the work units of one generation and takes them back. Every unit
// keeps the list of peers it was given to in this generation (its copies), and
// a result is taken only from one of them: a result for a unit that was never
// given to its sender is refused (kNotHolder), whoever sends it first.
//
// Who gets what, by the peer's standing (coordinator/peer_standing.h):
//  - pending units (given to no one, or taken back) go to anyone who asks;
//  - a unit that no trusted peer holds (only peers on probation have it), or a
//    verified unit short of its second copy, is handed to trusted peers as if
//    it were pending, so a peer that takes units and never answers delays
//    nothing; while no trusted peer is connected (the run's start), peers on
//    probation get such copies too, so an honest newcomer is never locked out
//    by hoarders that asked first;
//  - when nothing else is left, a trusted peer gets a backup copy of the unit
//    leased longest ago to another peer (once per unit), so that the end of a
//    generation does not wait on units queued behind a slow or busy worker.
// A unit whose lease runs out, or whose peer dies, goes back to pending once
// no copy of it is live. Pure logic: time is passed in, no sockets, so every
// rule is testable on its own. Not thread-safe; the coordinator's one thread
// owns it.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace strider::coordinator {

enum class UnitKindTag { kTrain, kEval };

struct UnitSpec {
  uint64_t id = 0;  // index within the generation
  UnitKindTag kind = UnitKindTag::kTrain;
  std::vector<uint32_t> items;  // pair indices (train) or eval episode indices
};

// kBackupDuplicate: a later result of a unit that had several copies (expected,
// not an error); kDuplicate: any other repeated result; kNotHolder: the sender
// was not given the unit in this generation (a forged result).
enum class Completion { kAccepted, kDuplicate, kBackupDuplicate, kStale, kUnknownUnit, kNotHolder };

// How far the peer asking for a unit is trusted (PeerStanding decides).
enum class Standing {
  kTrusted,    // its results have been accepted: any unit, copies and backups
  kProbation,  // new, or fell back: pending units only
  // On probation while no trusted peer is connected: also copies of units
  // that no trusted peer holds.
  kProbationAlone,
};

class UnitScheduler {
 public:
  // How a request finds its unit among the leased ones, and a lease check
  // the expired copies: through the indexes below (kIndexed), or by walking
  // every unit (kScan). The walk is the definition the indexes must match
  // (tests/coordinator/unit_scheduler_index_test.cc runs both on random
  // histories); the coordinator uses the indexes.
  enum class Lookup { kIndexed, kScan };
  explicit UnitScheduler(Lookup lookup = Lookup::kIndexed) : lookup_(lookup) {}

  // Starts generation `generation` with these units, all pending.
  void StartGeneration(uint64_t generation, std::vector<UnitSpec> units);
  // `unit_id` is verified: it stays open until the coordinator completes it
  // (two matching results), and wants two copies on two different peers.
  void RequireTwoResults(uint64_t unit_id);

  // A unit for `worker` by the rules above, leased until now_ms + lease_ms;
  // nullptr if there is none for it. The pointer lives until the next
  // StartGeneration.
  const UnitSpec* Assign(const std::string& worker, int64_t now_ms, int64_t lease_ms,
                         Standing standing = Standing::kTrusted);

  // What a result for (generation, unit_id) from `worker` would be, changing
  // nothing: kStale for another generation, kUnknownUnit for an id this
  // generation does not have, kDuplicate or kBackupDuplicate if it is done,
  // kNotHolder if `worker` was never given it, else kAccepted.
  Completion Check(uint64_t generation, uint64_t unit_id, const std::string& worker) const;
  // Notes that `worker` returned its copy of `unit_id` (kept open: verified
  // units wait for their second result).
  void Returned(uint64_t unit_id, const std::string& worker);
  // Marks a unit done, whoever sent it. kStale for another generation,
  // kDuplicate if already done, kUnknownUnit for an id this generation lacks.
  Completion Complete(uint64_t generation, uint64_t unit_id);
  // Check, then Apply.
  Completion Complete(uint64_t generation, uint64_t unit_id, const std::string& worker);
  // What Check found for `worker`'s result, applied: a holder's result
  // (kAccepted, kDuplicate, kBackupDuplicate) is Returned, and an accepted one
  // marks the unit done; anything else changes nothing.
  void Apply(uint64_t unit_id, const std::string& worker, Completion found);
  // A verified unit under a third computation: handed out to no one meanwhile.
  void Hold(uint64_t unit_id);
  // A done unit whose accepted result is dropped (a liar's): open again,
  // pending unless a copy of it is still live.
  void Reopen(uint64_t unit_id);

  // Whether `worker` held `unit_id` of the generation just before this one,
  // which had several copies: its slower result then arrives late, as expected.
  bool BackedUpInPreviousGeneration(uint64_t generation, uint64_t unit_id,
                                    const std::string& worker) const;
  bool BackedUpInPreviousGeneration(uint64_t generation, uint64_t unit_id) const;

  // The units leased to `worker` go back to pending (it died or left) unless
  // another copy is live; it stays their holder. Returns how many went back.
  int ReleaseWorker(const std::string& worker);
  // As ReleaseWorker, and `worker` is no holder of anything any more: its
  // results of this generation are refused (a liar's).
  int Disown(const std::string& worker);
  // Copies whose lease ran out are taken back; their units go back to pending
  // once no copy is live. Returns how many units went back; `whose` (if
  // given) gets the peer of each copy taken back.
  int ExpireLeases(int64_t now_ms, std::vector<std::string>* whose = nullptr);

  // Peers that were given a unit of this generation while at least half of
  // it was still to do, and returned nothing since: they let the others do
  // the generation (hoarders, or peers far slower than the rest).
  std::vector<std::string> Slackers() const;
  // Live copies `worker` holds in this generation.
  int Held(const std::string& worker) const;
  // False when Assign would give nothing to anyone (no pending unit, none
  // short of copies, none to back up): the dispatch stops walking workers.
  bool HasWork() const { return !pending_.empty() || !wanting_.empty() || !backup_.empty(); }

  uint64_t generation() const { return generation_; }
  const UnitSpec& unit(uint64_t id) const { return units_[id]; }
  bool done() const { return completed_ == units_.size(); }
  size_t num_units() const { return units_.size(); }
  size_t num_pending() const { return pending_.size(); }
  size_t num_completed() const { return completed_; }
  int reassigned() const { return reassigned_; }  // this generation, so far
  int backups() const { return backups_; }        // extra copies, this generation, so far

 private:
  enum class State { kPending, kLeased, kHeld, kDone };
  enum class CopyState { kLive, kReturned, kLost };
  struct Copy {
    std::string worker;
    int64_t deadline_ms = 0;
    bool trusted = false;  // the peer's standing when it got the copy
    CopyState state = CopyState::kLive;
  };
  struct Slot {
    State state = State::kPending;
    std::vector<Copy> copies;  // every peer given the unit, in order
    int needed = 1;            // trusted copies wanted (2: verified)
    bool backed_up = false;    // had a tail backup
    // Its keys in wanting_ and backup_, if it is there (Reindex).
    bool in_wanting = false, in_backup = false;
    size_t wanting_key = 0;  // copies.size() when indexed
    int64_t backup_key = 0;  // its oldest live deadline when indexed
  };
  struct Load {
    int live = 0;
    // num_completed() when it got its oldest unanswered copy; -1: none.
    int64_t unanswered_since = -1;
  };
  const UnitSpec* Give(uint64_t id, const std::string& worker, int64_t now_ms, int64_t lease_ms,
                       bool trusted);
  const UnitSpec* AssignWanting(const std::string& worker, int64_t now_ms, int64_t lease_ms,
                                bool trusted);
  const UnitSpec* AssignBackup(const std::string& worker, int64_t now_ms, int64_t lease_ms);
  // The walks over every unit (Lookup::kScan): the leased unit short of
  // trusted copies with the fewest copies, and the one not backed up whose
  // oldest live copy was leased first, each not held by `worker` (ties to the
  // lowest id), or slots_.size() for none.
  uint64_t ScanWanting(const std::string& worker) const;
  uint64_t ScanBackup(const std::string& worker) const;
  bool HasCopy(const Slot& s, const std::string& worker) const;
  // Puts slot `id` in the indexes below, or takes it out, by its state now;
  // called after every change of a slot's state or copies.
  void Reindex(uint64_t id);
  void Lose(uint64_t id, Copy& c);
  // Loses the live copies of slot `id` that `lose(copy)` picks, and requeues
  // it if left without a live copy; 1 if it was requeued.
  template <typename Pred>
  int LoseLiveCopiesOf(uint64_t id, Pred lose);
  // Loses every live copy that `lose(copy)` picks, and requeues each unit
  // left without a live copy; how many were requeued.
  template <typename Pred>
  int LoseLiveCopies(Pred lose);
  void RequeueIfUncovered(uint64_t id);
  void Answered(const std::string& worker);

  Lookup lookup_;
  uint64_t generation_ = 0;
  std::vector<UnitSpec> units_;
  std::vector<Slot> slots_;
  // By unit id, generation_ - 1: the peers of units that had several copies.
  std::vector<std::vector<std::string>> previous_copied_;
  std::deque<uint64_t> pending_;  // in unit order, requeued ones at the front
  std::map<std::string, Load> load_;
  // Indexes, so that a request at a generation's tail does not scan every
  // unit (the choice is the scan's: same order, ties to the lowest id).
  // Leased units short of trusted copies, by (copies, id): AssignWanting.
  std::set<std::pair<size_t, uint64_t>> wanting_;
  // Leased units not backed up with a live copy, by (oldest live deadline,
  // id): AssignBackup.
  std::set<std::pair<int64_t, uint64_t>> backup_;
  // Every live copy, by (deadline, unit id): ExpireLeases.
  std::multiset<std::pair<int64_t, uint64_t>> live_;
  size_t completed_ = 0;
  int reassigned_ = 0;
  int backups_ = 0;
};

}  // namespace strider::coordinator
