#include "coordinator/unit_scheduler.h"

namespace strider::coordinator {

void UnitScheduler::StartGeneration(uint64_t generation, std::vector<UnitSpec> units) {
  previous_backed_up_.assign(slots_.size(), false);
  for (size_t id = 0; id < slots_.size(); ++id) previous_backed_up_[id] = slots_[id].backed_up;
  if (generation != generation_ + 1) previous_backed_up_.clear();
  generation_ = generation;
  units_ = std::move(units);
  slots_.assign(units_.size(), Slot{});
  pending_.clear();
  for (uint64_t id = 0; id < units_.size(); ++id) pending_.push_back(id);
  completed_ = 0;
  reassigned_ = 0;
  backups_ = 0;
}

const UnitSpec* UnitScheduler::Assign(const std::string& worker, int64_t now_ms, int64_t lease_ms) {
  while (!pending_.empty()) {
    const uint64_t id = pending_.front();
    pending_.pop_front();
    Slot& s = slots_[id];
    if (s.state != State::kPending) continue;  // completed while queued
    s.state = State::kLeased;
    s.worker = worker;
    s.deadline_ms = now_ms + lease_ms;
    return &units_[id];
  }
  return AssignBackup(worker);
}

const UnitSpec* UnitScheduler::AssignBackup(const std::string& worker) {
  const Slot* oldest = nullptr;
  uint64_t oldest_id = 0;
  for (uint64_t id = 0; id < slots_.size(); ++id) {
    const Slot& s = slots_[id];
    if (s.state != State::kLeased || s.backed_up || s.worker == worker) continue;
    if (oldest == nullptr || s.deadline_ms < oldest->deadline_ms) {
      oldest = &s;
      oldest_id = id;
    }
  }
  if (oldest == nullptr) return nullptr;
  slots_[oldest_id].backed_up = true;
  ++backups_;
  return &units_[oldest_id];
}

Completion UnitScheduler::Complete(uint64_t generation, uint64_t unit_id) {
  if (generation != generation_) return Completion::kStale;
  if (unit_id >= slots_.size()) return Completion::kUnknownUnit;
  Slot& s = slots_[unit_id];
  if (s.state == State::kDone) {
    return s.backed_up ? Completion::kBackupDuplicate : Completion::kDuplicate;
  }
  s.state = State::kDone;
  s.worker.clear();
  ++completed_;
  return Completion::kAccepted;
}

void UnitScheduler::Requeue(uint64_t id) {
  slots_[id].state = State::kPending;
  slots_[id].worker.clear();
  pending_.push_front(id);
  ++reassigned_;
}

bool UnitScheduler::BackedUpInPreviousGeneration(uint64_t generation, uint64_t unit_id) const {
  return generation + 1 == generation_ && unit_id < previous_backed_up_.size() &&
         previous_backed_up_[unit_id];
}

int UnitScheduler::ReleaseWorker(const std::string& worker) {
  int n = 0;
  for (uint64_t id = slots_.size(); id-- > 0;) {
    if (slots_[id].state == State::kLeased && slots_[id].worker == worker) {
      Requeue(id);
      ++n;
    }
  }
  return n;
}

int UnitScheduler::ExpireLeases(int64_t now_ms) {
  int n = 0;
  for (uint64_t id = slots_.size(); id-- > 0;) {
    if (slots_[id].state == State::kLeased && slots_[id].deadline_ms <= now_ms) {
      Requeue(id);
      ++n;
    }
  }
  return n;
}

}  // namespace strider::coordinator
