#include "coordinator/peer_standing.h"

#include <algorithm>

namespace strider::coordinator {

void PeerStanding::Accepted() {
  trusted_ = true;
  room_ = std::min(kMaxUnitsInFlight, std::max(1, 2 * room_));
}

void PeerStanding::Alive() { room_ = std::max(room_, 1); }

bool PeerStanding::Miss() {
  ++misses_;
  trusted_ = false;
  const bool had_room = room_ > 0;
  room_ /= 2;
  return had_room && room_ == 0;
}

}  // namespace strider::coordinator
