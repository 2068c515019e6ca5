// The unit scheduler as it was before its indexes (tests only): every
// request scans every unit. tests/coordinator/unit_scheduler_index_test.cc requires the
// indexed UnitScheduler to choose exactly as this one does.
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "coordinator/unit_scheduler.h"

namespace strider::coordinator::reference {

class ReferenceScheduler {
 public:
  void StartGeneration(uint64_t generation, std::vector<UnitSpec> units);
  void RequireTwoResults(uint64_t unit_id);

  const UnitSpec* Assign(const std::string& worker, int64_t now_ms, int64_t lease_ms,
                         Standing standing = Standing::kTrusted);

  Completion Check(uint64_t generation, uint64_t unit_id, const std::string& worker) const;
  void Returned(uint64_t unit_id, const std::string& worker);
  Completion Complete(uint64_t generation, uint64_t unit_id);
  Completion Complete(uint64_t generation, uint64_t unit_id, const std::string& worker);
  void Apply(uint64_t unit_id, const std::string& worker, Completion found);
  void Hold(uint64_t unit_id);
  void Reopen(uint64_t unit_id);

  bool BackedUpInPreviousGeneration(uint64_t generation, uint64_t unit_id,
                                    const std::string& worker) const;
  bool BackedUpInPreviousGeneration(uint64_t generation, uint64_t unit_id) const;

  int ReleaseWorker(const std::string& worker);
  int Disown(const std::string& worker);
  int ExpireLeases(int64_t now_ms, std::vector<std::string>* whose = nullptr);

  std::vector<std::string> Slackers() const;
  int Held(const std::string& worker) const;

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
  };
  struct Load {
    int live = 0;
    int64_t unanswered_since = -1;
  };
  const UnitSpec* Give(uint64_t id, const std::string& worker, int64_t now_ms, int64_t lease_ms,
                       bool trusted);
  const UnitSpec* AssignWanting(const std::string& worker, int64_t now_ms, int64_t lease_ms,
                                bool trusted);
  const UnitSpec* AssignBackup(const std::string& worker, int64_t now_ms, int64_t lease_ms);
  bool HasCopy(const Slot& s, const std::string& worker) const;
  void Lose(Copy& c);
  template <typename Pred>
  int LoseLiveCopies(Pred lose);
  void RequeueIfUncovered(uint64_t id);
  void Answered(const std::string& worker);

  uint64_t generation_ = 0;
  std::vector<UnitSpec> units_;
  std::vector<Slot> slots_;
  std::vector<std::vector<std::string>> previous_copied_;
  std::deque<uint64_t> pending_;  // in unit order, requeued ones at the front
  std::map<std::string, Load> load_;
  size_t completed_ = 0;
  int reassigned_ = 0;
  int backups_ = 0;
};

inline void ReferenceScheduler::StartGeneration(uint64_t generation, std::vector<UnitSpec> units) {
  previous_copied_.assign(slots_.size(), {});
  for (size_t id = 0; id < slots_.size(); ++id) {
    if (!slots_[id].backed_up) continue;
    for (const Copy& c : slots_[id].copies) previous_copied_[id].push_back(c.worker);
  }
  if (generation != generation_ + 1) previous_copied_.clear();
  generation_ = generation;
  units_ = std::move(units);
  slots_.assign(units_.size(), Slot{});
  pending_.clear();
  for (uint64_t id = 0; id < units_.size(); ++id) pending_.push_back(id);
  load_.clear();
  completed_ = 0;
  reassigned_ = 0;
  backups_ = 0;
}

inline void ReferenceScheduler::RequireTwoResults(uint64_t unit_id) {
  if (unit_id < slots_.size()) slots_[unit_id].needed = 2;
}

inline bool ReferenceScheduler::HasCopy(const Slot& s, const std::string& worker) const {
  return std::any_of(s.copies.begin(), s.copies.end(),
                     [&](const Copy& c) { return c.worker == worker; });
}

inline const UnitSpec* ReferenceScheduler::Give(uint64_t id, const std::string& worker,
                                                int64_t now_ms, int64_t lease_ms, bool trusted) {
  Slot& s = slots_[id];
  const bool live_copy = std::any_of(s.copies.begin(), s.copies.end(),
                                     [](const Copy& c) { return c.state == CopyState::kLive; });
  if (s.state != State::kPending) {
    ++backups_;  // an extra copy of a unit someone else has
    if (live_copy) s.backed_up = true;
  }
  s.state = State::kLeased;
  s.copies.push_back(Copy{worker, now_ms + lease_ms, trusted, CopyState::kLive});
  Load& l = load_[worker];
  ++l.live;
  if (l.unanswered_since < 0) l.unanswered_since = static_cast<int64_t>(completed_);
  return &units_[id];
}

inline const UnitSpec* ReferenceScheduler::Assign(const std::string& worker, int64_t now_ms,
                                                  int64_t lease_ms, Standing standing) {
  const bool trusted = standing == Standing::kTrusted;
  while (!pending_.empty()) {
    const uint64_t id = pending_.front();
    pending_.pop_front();
    if (slots_[id].state != State::kPending) continue;  // completed or covered while queued
    return Give(id, worker, now_ms, lease_ms, trusted);
  }
  if (standing == Standing::kProbation) return nullptr;
  if (const UnitSpec* u = AssignWanting(worker, now_ms, lease_ms, trusted)) return u;
  return trusted ? AssignBackup(worker, now_ms, lease_ms) : nullptr;
}

// A leased unit short of trusted copies (one, or two when verified), the one
// with the fewest copies first.
inline const UnitSpec* ReferenceScheduler::AssignWanting(const std::string& worker, int64_t now_ms,
                                                         int64_t lease_ms, bool trusted) {
  size_t best = slots_.size();
  for (size_t id = 0; id < slots_.size(); ++id) {
    const Slot& s = slots_[id];
    if (s.state != State::kLeased || HasCopy(s, worker)) continue;
    int covered = 0;
    for (const Copy& c : s.copies) covered += c.trusted && c.state != CopyState::kLost;
    if (covered >= s.needed) continue;
    if (best == slots_.size() || s.copies.size() < slots_[best].copies.size()) best = id;
  }
  if (best == slots_.size()) return nullptr;
  return Give(best, worker, now_ms, lease_ms, trusted);
}

inline const UnitSpec* ReferenceScheduler::AssignBackup(const std::string& worker, int64_t now_ms,
                                                        int64_t lease_ms) {
  size_t oldest = slots_.size();
  int64_t oldest_deadline = 0;
  for (size_t id = 0; id < slots_.size(); ++id) {
    const Slot& s = slots_[id];
    if (s.state != State::kLeased || s.backed_up || HasCopy(s, worker)) continue;
    for (const Copy& c : s.copies) {
      if (c.state != CopyState::kLive) continue;
      if (oldest == slots_.size() || c.deadline_ms < oldest_deadline) {
        oldest = id;
        oldest_deadline = c.deadline_ms;
      }
    }
  }
  if (oldest == slots_.size()) return nullptr;
  return Give(oldest, worker, now_ms, lease_ms, true);
}

inline Completion ReferenceScheduler::Check(uint64_t generation, uint64_t unit_id,
                                            const std::string& worker) const {
  if (generation != generation_) return Completion::kStale;
  if (unit_id >= slots_.size()) return Completion::kUnknownUnit;
  const Slot& s = slots_[unit_id];
  if (!HasCopy(s, worker)) return Completion::kNotHolder;
  if (s.state == State::kDone) {
    return s.backed_up ? Completion::kBackupDuplicate : Completion::kDuplicate;
  }
  return Completion::kAccepted;
}

inline void ReferenceScheduler::Answered(const std::string& worker) {
  Load& l = load_[worker];
  l.unanswered_since = l.live > 0 ? static_cast<int64_t>(completed_) : -1;
}

inline void ReferenceScheduler::Returned(uint64_t unit_id, const std::string& worker) {
  if (unit_id >= slots_.size()) return;
  for (Copy& c : slots_[unit_id].copies) {
    if (c.worker == worker && c.state == CopyState::kLive) {
      c.state = CopyState::kReturned;
      --load_[worker].live;
      break;
    }
  }
  Answered(worker);
}

inline Completion ReferenceScheduler::Complete(uint64_t generation, uint64_t unit_id) {
  if (generation != generation_) return Completion::kStale;
  if (unit_id >= slots_.size()) return Completion::kUnknownUnit;
  Slot& s = slots_[unit_id];
  if (s.state == State::kDone) {
    return s.backed_up ? Completion::kBackupDuplicate : Completion::kDuplicate;
  }
  s.state = State::kDone;
  ++completed_;
  return Completion::kAccepted;
}

inline Completion ReferenceScheduler::Complete(uint64_t generation, uint64_t unit_id,
                                               const std::string& worker) {
  const Completion c = Check(generation, unit_id, worker);
  Apply(unit_id, worker, c);
  return c;
}

inline void ReferenceScheduler::Apply(uint64_t unit_id, const std::string& worker,
                                      Completion found) {
  if (found == Completion::kAccepted || found == Completion::kDuplicate ||
      found == Completion::kBackupDuplicate) {
    Returned(unit_id, worker);
  }
  if (found == Completion::kAccepted) Complete(generation_, unit_id);
}

inline void ReferenceScheduler::Hold(uint64_t unit_id) {
  if (unit_id < slots_.size() && slots_[unit_id].state != State::kDone) {
    slots_[unit_id].state = State::kHeld;
  }
}

inline void ReferenceScheduler::Reopen(uint64_t unit_id) {
  if (unit_id >= slots_.size() || slots_[unit_id].state != State::kDone) return;
  --completed_;
  slots_[unit_id].state = State::kLeased;
  RequeueIfUncovered(unit_id);
}

inline void ReferenceScheduler::Lose(Copy& c) {
  if (c.state == CopyState::kLive) --load_[c.worker].live;
  c.state = CopyState::kLost;
}

// A leased unit with no live copy and no result in hand goes back to pending.
inline void ReferenceScheduler::RequeueIfUncovered(uint64_t id) {
  Slot& s = slots_[id];
  if (s.state != State::kLeased) return;
  for (const Copy& c : s.copies) {
    if (c.state != CopyState::kLost) return;
  }
  s.state = State::kPending;
  pending_.push_front(id);
  ++reassigned_;
}

inline bool ReferenceScheduler::BackedUpInPreviousGeneration(uint64_t generation, uint64_t unit_id,
                                                             const std::string& worker) const {
  if (generation + 1 != generation_ || unit_id >= previous_copied_.size()) return false;
  const auto& w = previous_copied_[unit_id];
  return std::find(w.begin(), w.end(), worker) != w.end();
}

inline bool ReferenceScheduler::BackedUpInPreviousGeneration(uint64_t generation,
                                                             uint64_t unit_id) const {
  return generation + 1 == generation_ && unit_id < previous_copied_.size() &&
         !previous_copied_[unit_id].empty();
}

template <typename Pred>
inline int ReferenceScheduler::LoseLiveCopies(Pred lose) {
  int n = 0;
  for (uint64_t id = slots_.size(); id-- > 0;) {
    Slot& s = slots_[id];
    bool lost = false;
    for (Copy& c : s.copies) {
      if (c.state == CopyState::kLive && lose(c)) {
        Lose(c);
        lost = true;
      }
    }
    if (!lost) continue;
    const int before = reassigned_;
    RequeueIfUncovered(id);
    n += reassigned_ - before;
  }
  return n;
}

inline int ReferenceScheduler::ReleaseWorker(const std::string& worker) {
  return LoseLiveCopies([&](const Copy& c) { return c.worker == worker; });
}

inline int ReferenceScheduler::Disown(const std::string& worker) {
  const int n = ReleaseWorker(worker);
  int requeued = 0;
  for (uint64_t id = slots_.size(); id-- > 0;) {
    Slot& s = slots_[id];
    const auto end = std::remove_if(s.copies.begin(), s.copies.end(),
                                    [&](const Copy& c) { return c.worker == worker; });
    if (end == s.copies.end()) continue;
    s.copies.erase(end, s.copies.end());
    const int before = reassigned_;
    RequeueIfUncovered(id);
    requeued += reassigned_ - before;
  }
  load_.erase(worker);
  return n + requeued;
}

inline int ReferenceScheduler::ExpireLeases(int64_t now_ms, std::vector<std::string>* whose) {
  return LoseLiveCopies([&](const Copy& c) {
    if (c.deadline_ms > now_ms) return false;
    if (whose != nullptr) whose->push_back(c.worker);
    return true;
  });
}

inline std::vector<std::string> ReferenceScheduler::Slackers() const {
  std::vector<std::string> out;
  const auto n = static_cast<int64_t>(units_.size());
  for (const auto& [worker, l] : load_) {
    if (l.unanswered_since >= 0 && 2 * (n - l.unanswered_since) >= n) out.push_back(worker);
  }
  return out;
}

inline int ReferenceScheduler::Held(const std::string& worker) const {
  auto it = load_.find(worker);
  return it == load_.end() ? 0 : it->second.live;
}

}  // namespace strider::coordinator::reference
