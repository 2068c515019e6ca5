// The ES coordinator's verification (the config's `verify`, verified_units.h)
// and what it needs to take results back: a share of each generation's units
// is computed twice, by two workers, and the two results compared; when they
// differ, or no other peer could give a second, the coordinator computes the
// unit itself (the referee, a thread of its own, one unit at a time) and every
// worker whose result differs from its own is a liar: banned, its results of
// this generation dropped (their units done again) and its CURVE key refused
// at HELLO from now on. It also stores every accepted result (Store), keeping
// what each counted, so that a liar's can be taken back.
//
// Uses the coordinator's scheduler, state, socket and peer table, and the
// run's step and episode totals, by reference. Not thread-safe (the referee's
// thread only computes).
#pragma once

#include <cstdint>
#include <deque>
#include <future>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "coordinator/es_coordinator.h"
#include "coordinator/es_state.h"
#include "coordinator/peer_table.h"
#include "coordinator/server_socket.h"
#include "coordinator/unit_scheduler.h"
#include "coordinator/verified_units.h"

namespace strider::coordinator {

// The ES coordinator's record of a worker.
struct EsWorker : Peer {
  int64_t generation_sent = -1;  // the generation whose data it holds
  int wants = 0;                 // outstanding work requests
};

// The run's counts that results add to.
struct EsTotals {
  uint64_t env_steps = 0;  // checkpointed
  uint64_t episodes = 0;   // checkpointed
  // Slower copies of backed-up or settled units, dropped as expected (this session).
  uint64_t late_backup_results = 0;
};

struct EsVerifierParts {
  const CoordinatorOptions& options;  // config (verify share, heartbeat) and referee
  UnitScheduler& scheduler;
  EsState& state;
  ServerSocket& socket;  // rejects
  PeerTable<EsWorker>& workers;
  EsTotals& totals;
};

class EsVerifier {
 public:
  explicit EsVerifier(const EsVerifierParts& parts) : p_(parts) {}

  // A new generation (the scheduler's is started): picks its verified units
  // and makes the scheduler wait for two results of each.
  void StartGeneration();
  bool verified(uint64_t unit) const { return verify_.verified(unit); }
  // A key that returned false results in this run: refused at HELLO.
  bool Banned(const std::string& key) const { return banned_keys_.count(key) > 0; }

  // An accepted result, stored and counted; `taker` (if not empty) is the
  // worker it came from unverified: dropped if it turns out a liar.
  void Store(const UnitSpec& unit, const CheckedResult& r, const std::string& taker = {});
  // A result for a verified unit, open, from a worker that was given it.
  void Handle(const std::string& identity, EsWorker& w, const UnitSpec& unit,
              const wire::UnitResult& r, const CheckedResult& checked);
  // Once per loop round: referees first results no other peer could verify,
  // and collects the referee's answer. True if it settled a unit (a liar's
  // units may be open again).
  bool Tick();

  // The metrics row's "verify" value.
  nlohmann::ordered_json Json() const;

 private:
  struct RefereeJob {
    uint64_t unit = 0;
    std::vector<std::pair<std::string, wire::UnitResult>> votes;  // worker, its result
  };
  bool Queue(RefereeJob job);  // true if Poll settled one
  bool Poll();                 // true if it settled one
  void Settle(const RefereeJob& job, const wire::UnitResult& truth);
  void Liar(const std::string& identity, uint64_t unit);
  bool RefereeUnanswered();

  EsVerifierParts p_;
  VerifiedUnits verify_;
  size_t verified_this_generation_ = 0;
  std::deque<RefereeJob> referee_queue_;
  std::optional<RefereeJob> refereeing_;
  std::future<wire::UnitResult> referee_future_;
  // This generation: units taken from one unverified result, and their worker
  // (dropped if it turns out a liar); the steps and episodes each unit counted.
  std::map<uint64_t, std::string> taken_from_;
  std::map<uint64_t, std::pair<uint64_t, uint64_t>> counted_;
  std::set<std::string> banned_keys_;  // CURVE keys of liars: refused at HELLO
  uint64_t mismatches_ = 0, liars_ = 0, refereed_ = 0;
  int64_t alone_since_ms_ = -1;  // since when at most one peer with room is connected
};

}  // namespace strider::coordinator
