#include "coordinator/unit_scheduler.h"

#include <algorithm>
#include <functional>

namespace strider::coordinator {

void UnitScheduler::StartGeneration(uint64_t generation, std::vector<UnitSpec> units) {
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
  wanting_.clear();
  backup_.clear();
  live_.clear();
  load_.clear();
  completed_ = 0;
  reassigned_ = 0;
  backups_ = 0;
}

void UnitScheduler::RequireTwoResults(uint64_t unit_id) {
  if (unit_id >= slots_.size()) return;
  slots_[unit_id].needed = 2;
  Reindex(unit_id);
}

void UnitScheduler::Reindex(uint64_t id) {
  Slot& s = slots_[id];
  if (s.in_wanting) wanting_.erase({s.wanting_key, id});
  if (s.in_backup) backup_.erase({s.backup_key, id});
  s.in_wanting = s.in_backup = false;
  if (s.state != State::kLeased) return;
  int covered = 0;
  bool live = false;
  int64_t oldest = 0;
  for (const Copy& c : s.copies) {
    covered += c.trusted && c.state != CopyState::kLost;
    if (c.state != CopyState::kLive) continue;
    if (!live || c.deadline_ms < oldest) oldest = c.deadline_ms;
    live = true;
  }
  if (covered < s.needed) {
    s.in_wanting = true;
    s.wanting_key = s.copies.size();
    wanting_.emplace(s.wanting_key, id);
  }
  if (!s.backed_up && live) {
    s.in_backup = true;
    s.backup_key = oldest;
    backup_.emplace(oldest, id);
  }
}

bool UnitScheduler::HasCopy(const Slot& s, const std::string& worker) const {
  return std::any_of(s.copies.begin(), s.copies.end(),
                     [&](const Copy& c) { return c.worker == worker; });
}

const UnitSpec* UnitScheduler::Give(uint64_t id, const std::string& worker, int64_t now_ms,
                                    int64_t lease_ms, bool trusted) {
  Slot& s = slots_[id];
  const bool live_copy = std::any_of(s.copies.begin(), s.copies.end(),
                                     [](const Copy& c) { return c.state == CopyState::kLive; });
  if (s.state != State::kPending) {
    ++backups_;  // an extra copy of a unit someone else has
    if (live_copy) s.backed_up = true;
  }
  s.state = State::kLeased;
  s.copies.push_back(Copy{worker, now_ms + lease_ms, trusted, CopyState::kLive});
  live_.emplace(now_ms + lease_ms, id);
  Reindex(id);
  Load& l = load_[worker];
  ++l.live;
  if (l.unanswered_since < 0) l.unanswered_since = static_cast<int64_t>(completed_);
  return &units_[id];
}

const UnitSpec* UnitScheduler::Assign(const std::string& worker, int64_t now_ms, int64_t lease_ms,
                                      Standing standing) {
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
const UnitSpec* UnitScheduler::AssignWanting(const std::string& worker, int64_t now_ms,
                                             int64_t lease_ms, bool trusted) {
  if (lookup_ == Lookup::kScan) {
    const uint64_t id = ScanWanting(worker);
    return id == slots_.size() ? nullptr : Give(id, worker, now_ms, lease_ms, trusted);
  }
  for (const auto& [copies, id] : wanting_) {
    if (HasCopy(slots_[id], worker)) continue;
    const uint64_t chosen = id;  // Give re-indexes it
    return Give(chosen, worker, now_ms, lease_ms, trusted);
  }
  return nullptr;
}

// A leased unit not backed up yet, the one whose oldest live copy was leased
// first.
const UnitSpec* UnitScheduler::AssignBackup(const std::string& worker, int64_t now_ms,
                                            int64_t lease_ms) {
  if (lookup_ == Lookup::kScan) {
    const uint64_t id = ScanBackup(worker);
    return id == slots_.size() ? nullptr : Give(id, worker, now_ms, lease_ms, true);
  }
  for (const auto& [deadline, id] : backup_) {
    if (HasCopy(slots_[id], worker)) continue;
    const uint64_t chosen = id;
    return Give(chosen, worker, now_ms, lease_ms, true);
  }
  return nullptr;
}

uint64_t UnitScheduler::ScanWanting(const std::string& worker) const {
  uint64_t best = slots_.size();
  for (uint64_t id = 0; id < slots_.size(); ++id) {
    const Slot& s = slots_[id];
    if (s.state != State::kLeased || HasCopy(s, worker)) continue;
    int covered = 0;
    for (const Copy& c : s.copies) covered += c.trusted && c.state != CopyState::kLost;
    if (covered >= s.needed) continue;
    if (best == slots_.size() || s.copies.size() < slots_[best].copies.size()) best = id;
  }
  return best;
}

uint64_t UnitScheduler::ScanBackup(const std::string& worker) const {
  uint64_t oldest = slots_.size();
  int64_t oldest_deadline = 0;
  for (uint64_t id = 0; id < slots_.size(); ++id) {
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
  return oldest;
}

Completion UnitScheduler::Check(uint64_t generation, uint64_t unit_id,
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

void UnitScheduler::Answered(const std::string& worker) {
  Load& l = load_[worker];
  l.unanswered_since = l.live > 0 ? static_cast<int64_t>(completed_) : -1;
}

void UnitScheduler::Returned(uint64_t unit_id, const std::string& worker) {
  if (unit_id >= slots_.size()) return;
  for (Copy& c : slots_[unit_id].copies) {
    if (c.worker == worker && c.state == CopyState::kLive) {
      live_.erase(live_.find({c.deadline_ms, unit_id}));
      c.state = CopyState::kReturned;
      --load_[worker].live;
      Reindex(unit_id);
      break;
    }
  }
  Answered(worker);
}

Completion UnitScheduler::Complete(uint64_t generation, uint64_t unit_id) {
  if (generation != generation_) return Completion::kStale;
  if (unit_id >= slots_.size()) return Completion::kUnknownUnit;
  Slot& s = slots_[unit_id];
  if (s.state == State::kDone) {
    return s.backed_up ? Completion::kBackupDuplicate : Completion::kDuplicate;
  }
  s.state = State::kDone;
  Reindex(unit_id);
  ++completed_;
  return Completion::kAccepted;
}

Completion UnitScheduler::Complete(uint64_t generation, uint64_t unit_id,
                                   const std::string& worker) {
  const Completion c = Check(generation, unit_id, worker);
  Apply(unit_id, worker, c);
  return c;
}

void UnitScheduler::Apply(uint64_t unit_id, const std::string& worker, Completion found) {
  if (found == Completion::kAccepted || found == Completion::kDuplicate ||
      found == Completion::kBackupDuplicate) {
    Returned(unit_id, worker);
  }
  if (found == Completion::kAccepted) Complete(generation_, unit_id);
}

void UnitScheduler::Hold(uint64_t unit_id) {
  if (unit_id < slots_.size() && slots_[unit_id].state != State::kDone) {
    slots_[unit_id].state = State::kHeld;
    Reindex(unit_id);
  }
}

void UnitScheduler::Reopen(uint64_t unit_id) {
  if (unit_id >= slots_.size() || slots_[unit_id].state != State::kDone) return;
  --completed_;
  slots_[unit_id].state = State::kLeased;
  Reindex(unit_id);
  RequeueIfUncovered(unit_id);
}

void UnitScheduler::Lose(uint64_t id, Copy& c) {
  if (c.state == CopyState::kLive) {
    --load_[c.worker].live;
    live_.erase(live_.find({c.deadline_ms, id}));
  }
  c.state = CopyState::kLost;
}

// A leased unit with no live copy and no result in hand goes back to pending.
void UnitScheduler::RequeueIfUncovered(uint64_t id) {
  Slot& s = slots_[id];
  if (s.state != State::kLeased) return;
  for (const Copy& c : s.copies) {
    if (c.state != CopyState::kLost) return;
  }
  s.state = State::kPending;
  Reindex(id);
  pending_.push_front(id);
  ++reassigned_;
}

bool UnitScheduler::BackedUpInPreviousGeneration(uint64_t generation, uint64_t unit_id,
                                                 const std::string& worker) const {
  if (generation + 1 != generation_ || unit_id >= previous_copied_.size()) return false;
  const auto& w = previous_copied_[unit_id];
  return std::find(w.begin(), w.end(), worker) != w.end();
}

bool UnitScheduler::BackedUpInPreviousGeneration(uint64_t generation, uint64_t unit_id) const {
  return generation + 1 == generation_ && unit_id < previous_copied_.size() &&
         !previous_copied_[unit_id].empty();
}

template <typename Pred>
int UnitScheduler::LoseLiveCopiesOf(uint64_t id, Pred lose) {
  Slot& s = slots_[id];
  bool lost = false;
  for (Copy& c : s.copies) {
    if (c.state == CopyState::kLive && lose(c)) {
      Lose(id, c);
      lost = true;
    }
  }
  if (!lost) return 0;
  Reindex(id);
  const int before = reassigned_;
  RequeueIfUncovered(id);
  return reassigned_ - before;
}

template <typename Pred>
int UnitScheduler::LoseLiveCopies(Pred lose) {
  int n = 0;
  for (uint64_t id = slots_.size(); id-- > 0;) n += LoseLiveCopiesOf(id, lose);
  return n;
}

int UnitScheduler::ReleaseWorker(const std::string& worker) {
  return LoseLiveCopies([&](const Copy& c) { return c.worker == worker; });
}

int UnitScheduler::Disown(const std::string& worker) {
  const int n = ReleaseWorker(worker);
  int requeued = 0;
  for (uint64_t id = slots_.size(); id-- > 0;) {
    Slot& s = slots_[id];
    const auto end = std::remove_if(s.copies.begin(), s.copies.end(),
                                    [&](const Copy& c) { return c.worker == worker; });
    if (end == s.copies.end()) continue;
    s.copies.erase(end, s.copies.end());
    Reindex(id);
    const int before = reassigned_;
    RequeueIfUncovered(id);
    requeued += reassigned_ - before;
  }
  load_.erase(worker);
  return n + requeued;
}

// Only the units with a copy past its deadline are visited (live_), in the
// order a walk over every unit would take them: highest id first.
int UnitScheduler::ExpireLeases(int64_t now_ms, std::vector<std::string>* whose) {
  const auto expired = [&](const Copy& c) {
    if (c.deadline_ms > now_ms) return false;
    if (whose != nullptr) whose->push_back(c.worker);
    return true;
  };
  if (lookup_ == Lookup::kScan) return LoseLiveCopies(expired);
  if (live_.empty() || live_.begin()->first > now_ms) return 0;
  std::vector<uint64_t> ids;
  for (auto it = live_.begin(); it != live_.end() && it->first <= now_ms; ++it) {
    ids.push_back(it->second);
  }
  std::sort(ids.begin(), ids.end(), std::greater<>());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  int n = 0;
  for (const uint64_t id : ids) n += LoseLiveCopiesOf(id, expired);
  return n;
}

std::vector<std::string> UnitScheduler::Slackers() const {
  std::vector<std::string> out;
  const auto n = static_cast<int64_t>(units_.size());
  for (const auto& [worker, l] : load_) {
    if (l.unanswered_since >= 0 && 2 * (n - l.unanswered_since) >= n) out.push_back(worker);
  }
  return out;
}

int UnitScheduler::Held(const std::string& worker) const {
  auto it = load_.find(worker);
  return it == load_.end() ? 0 : it->second.live;
}

}  // namespace strider::coordinator
