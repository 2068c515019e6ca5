#include "coordinator/peer_table.h"

namespace strider::coordinator {

void DepartedPeers::Keep(const std::string& identity, const PeerStanding& standing) {
  if (kept_.size() >= kMaxKept) kept_.erase(kept_.begin());
  kept_[identity] = standing;
}

bool DepartedPeers::Take(const std::string& identity, PeerStanding* standing) {
  auto it = kept_.find(identity);
  if (it == kept_.end()) return false;
  *standing = it->second;
  kept_.erase(it);
  return true;
}

bool DepartedPeers::Miss(const std::string& identity) {
  auto it = kept_.find(identity);
  if (it == kept_.end()) return false;
  CountMiss(it->second.Miss());
  return true;
}

bool DepartedPeers::Ban(const std::string& identity, bool* was_banned) {
  *was_banned = false;
  auto it = kept_.find(identity);
  if (it == kept_.end()) return false;
  if (it->second.banned()) {
    *was_banned = true;
    return false;
  }
  it->second.Ban();
  return true;
}

void PeerCounts::Add(const PeerStanding& s) {
  if (s.banned()) {
    ++banned;
  } else if (s.room() == 0) {
    ++no_room;
  } else if (s.trusted()) {
    ++trusted;
  } else {
    ++probation;
  }
}

nlohmann::ordered_json PeerCounts::Json() const {
  return {{"trusted", trusted}, {"probation", probation}, {"no_room", no_room},
          {"banned", banned},   {"misses", misses},       {"cut_off", cut_off}};
}

}  // namespace strider::coordinator
