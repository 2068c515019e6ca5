// What the ES coordinator has seen of one peer, and how much work it lets the
// peer hold at once (its room):
//  - a new peer is on probation, with room for one unit;
//  - each accepted result makes it trusted and doubles its room, up to
//    kMaxUnitsInFlight;
//  - a miss (a lease that ran out, or a generation it slacked through while
//    holding units: UnitScheduler::Slackers) halves its room and puts it back
//    on probation: a peer that takes work and never answers is given less,
//    then nothing (room 0);
//  - a peer with no room that still answers for a unit it was given is slow,
//    not a hoarder: it gets room for one unit again;
//  - a banned peer (its results were found false) gets nothing, ever.
// Pure logic, no time, no sockets. Not thread-safe.
#pragma once

#include <cstdint>

namespace strider::coordinator {

// A peer's room never exceeds this: twice the most threads a worker runs.
inline constexpr int kMaxUnitsInFlight = 512;

class PeerStanding {
 public:
  // Units the peer may hold at once (0: it gets nothing).
  int room() const { return banned_ ? 0 : room_; }
  // Trusted peers get copies of others' units and backups (unit_scheduler.h).
  bool trusted() const { return trusted_ && room() > 0; }
  bool banned() const { return banned_; }
  uint64_t misses() const { return misses_; }

  // One of its results was accepted.
  void Accepted();
  // It answered for a unit it was given (duplicate, late or stale): alive.
  void Alive();
  // It held work and did not answer. True if this left it with no room.
  bool Miss();
  // Its results were false: no more work.
  void Ban() { banned_ = true; }

 private:
  int room_ = 1;
  bool trusted_ = false;
  bool banned_ = false;
  uint64_t misses_ = 0;
};

}  // namespace strider::coordinator
