// The peers a server knows, by ZeroMQ identity, for the ES coordinator and
// the A3C parameter server alike: each peer's name and key, when it was last
// heard from and last sent to, its standing (peer_standing.h); liveness by
// heartbeat (silent for more than three heartbeats: presumed dead); and the
// standings of peers that left or were presumed dead, kept so that a peer
// gets nothing back by saying HELLO again on the same connection.
//
// `Role` is the server's own record of a peer and derives from Peer. Time is
// passed in (milliseconds on one steady clock), never read here. Not
// thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <type_traits>
#include <utility>

#include <nlohmann/json.hpp>

#include "coordinator/peer_standing.h"

namespace strider::coordinator {

// What every server keeps of a peer.
struct Peer {
  std::string name;          // as it said in HELLO (at most 128 bytes)
  std::string key;           // its CURVE public key (Z85), if any
  int64_t last_seen_ms = 0;  // when a message from it last arrived
  int64_t last_sent_ms = 0;  // when a message to it was last sent
  PeerStanding standing;     // kept when it leaves and says HELLO again
};

// The part of the table that does not depend on the role: the departed
// peers' standings and the miss counters.
class DepartedPeers {
 public:
  // At most this many departed standings are kept (the oldest go first).
  static constexpr size_t kMaxKept = 100000;

  void Keep(const std::string& identity, const PeerStanding& standing);
  // Takes the standing kept for `identity` out, if any (false: none kept).
  bool Take(const std::string& identity, PeerStanding* standing);
  // A miss by a departed peer, on the record it would come back to.
  // False if none is kept.
  bool Miss(const std::string& identity);
  // Bans a departed peer's record. False if none is kept or it is banned already.
  bool Ban(const std::string& identity, bool* was_banned);

  // Counts one miss; `cut` when it left the peer with no room.
  void CountMiss(bool cut) {
    ++misses_;
    if (cut) ++cut_off_;
  }
  uint64_t misses() const { return misses_; }
  uint64_t cut_off() const { return cut_off_; }
  size_t size() const { return kept_.size(); }

 private:
  std::map<std::string, PeerStanding> kept_;
  uint64_t misses_ = 0;   // peers' misses this session (connected or not)
  uint64_t cut_off_ = 0;  // misses that left a peer with no room, this session
};

// The counts of a metrics row's "peers" object: connected peers by standing,
// and the session's misses: {"trusted", "probation", "no_room", "banned",
// "misses", "cut_off"}.
struct PeerCounts {
  int trusted = 0, probation = 0, no_room = 0, banned = 0;
  uint64_t misses = 0, cut_off = 0;
  void Add(const PeerStanding& s);
  nlohmann::ordered_json Json() const;
};

template <typename Role>
class PeerTable {
  static_assert(std::is_base_of_v<Peer, Role>, "a peer table's Role derives from Peer");

 public:
  using Map = std::map<std::string, Role>;
  using iterator = typename Map::iterator;
  using const_iterator = typename Map::const_iterator;

  // A HELLO from `identity` at `now_ms`: a new peer is made from `args`
  // (Role's constructor); a known one keeps its record, for the server to
  // reset what a new registration resets. Either way it keeps the standing
  // it had, connected or departed. Returns the peer and whether it is new.
  template <typename... Args>
  std::pair<Role&, bool> Join(const std::string& identity, std::string name, std::string key,
                              int64_t now_ms, Args&&... args) {
    auto [it, inserted] = peers_.try_emplace(identity, std::forward<Args>(args)...);
    Role& peer = it->second;
    departed_.Take(identity, &peer.standing);
    peer.name = std::move(name);
    peer.key = std::move(key);
    peer.last_seen_ms = now_ms;
    return {peer, inserted};
  }

  Role* Find(const std::string& identity) {
    auto it = peers_.find(identity);
    return it == peers_.end() ? nullptr : &it->second;
  }
  const Role* Find(const std::string& identity) const {
    auto it = peers_.find(identity);
    return it == peers_.end() ? nullptr : &it->second;
  }
  // Its name for a log line; "(gone)" if it is not connected.
  std::string NameOf(const std::string& identity) const {
    const Role* p = Find(identity);
    return p == nullptr ? "(gone)" : p->name;
  }

  // A message from the peer arrived, or one was sent to it.
  void Seen(Role& peer, int64_t now_ms) { peer.last_seen_ms = now_ms; }
  void Sent(const std::string& identity, int64_t now_ms) {
    if (Role* p = Find(identity)) p->last_sent_ms = now_ms;
  }

  // The peer left (BYE) or is presumed dead: removed, its standing kept.
  // Returns the next entry.
  iterator Depart(iterator it) {
    departed_.Keep(it->first, it->second.standing);
    return peers_.erase(it);
  }
  void Depart(const std::string& identity) {
    if (auto it = peers_.find(identity); it != peers_.end()) Depart(it);
  }

  // Liveness at `now_ms` with heartbeats every `heartbeat_ms`: a peer silent
  // for more than three heartbeats is presumed dead (`dead(identity, peer,
  // silent_ms)` is called, then it departs); to each other one that was sent
  // nothing for a heartbeat, `beat(identity)` sends a heartbeat.
  template <typename Dead, typename Beat>
  void Tick(int64_t now_ms, int64_t heartbeat_ms, Dead&& dead, Beat&& beat) {
    for (auto it = peers_.begin(); it != peers_.end();) {
      const int64_t silent = now_ms - it->second.last_seen_ms;
      if (silent > 3 * heartbeat_ms) {
        dead(it->first, it->second, silent);
        it = Depart(it);
        continue;
      }
      if (now_ms - it->second.last_sent_ms >= heartbeat_ms) beat(it->first);
      ++it;
    }
  }

  // A peer held work and did not answer (PeerStanding::Miss), connected or
  // departed. Returns the connected peer (nullptr: gone) and sets `cut` when
  // the miss left it with no room.
  Role* Miss(const std::string& identity, bool* cut) {
    *cut = false;
    Role* p = Find(identity);
    if (p == nullptr) {
      departed_.Miss(identity);
      return nullptr;
    }
    *cut = p->standing.Miss();
    departed_.CountMiss(*cut);
    return p;
  }

  // The peer's results were false: banned, connected or departed (if it
  // comes back on the same connection). False if it was banned already.
  bool Ban(const std::string& identity) {
    if (Role* p = Find(identity)) {
      if (p->standing.banned()) return false;
      p->standing.Ban();
      return true;
    }
    bool was_banned = false;
    departed_.Ban(identity, &was_banned);
    return !was_banned;
  }

  // Connected peers with room for work, and whether any of them is trusted.
  int WithRoom() const {
    int n = 0;
    for (const auto& [identity, p] : peers_) n += p.standing.room() > 0;
    return n;
  }
  bool AnyTrusted() const {
    for (const auto& [identity, p] : peers_) {
      if (p.standing.trusted()) return true;
    }
    return false;
  }
  // The "peers" object of a metrics row (PeerCounts).
  nlohmann::ordered_json Json() const {
    PeerCounts c;
    for (const auto& [identity, p] : peers_) c.Add(p.standing);
    c.misses = departed_.misses();
    c.cut_off = departed_.cut_off();
    return c.Json();
  }

  size_t size() const { return peers_.size(); }
  bool empty() const { return peers_.empty(); }
  iterator begin() { return peers_.begin(); }
  iterator end() { return peers_.end(); }
  const_iterator begin() const { return peers_.begin(); }
  const_iterator end() const { return peers_.end(); }
  const DepartedPeers& departed() const { return departed_; }

 private:
  Map peers_;
  DepartedPeers departed_;
};

}  // namespace strider::coordinator
