// The ES coordinator's dispatch: which waiting worker gets which unit, and
// the room a worker loses by holding units without answering.
//  - Every waiting worker (one that asked, and has room) gets units, one per
//    worker per round, trusted workers first; probation workers get pending
//    units only, or, while no trusted worker is connected, copies of units no
//    trusted worker holds (unit_scheduler.h). A worker's first unit of a
//    generation carries that generation's data: one encoded frame per
//    generation that every such message shares (ZeroMQ sends it by
//    reference), so ten thousand workers do not queue ten thousand copies of
//    the parameters.
//  - The workers that asked are walked when something may free or want work
//    (Wake: any message but a heartbeat, a new generation, units taken back),
//    and every 50 ms in any case, and none while the scheduler has nothing
//    to give (a generation's tail): with ten thousand peers connected, the
//    loop does not walk them all on every message.
//  - A worker that held work and did not answer (Miss) is given less, then
//    nothing (peer_standing.h); but when no connected worker has room while
//    work waits, which would stall the run for good, each gets room for one
//    unit again (a second chance, logged and counted).
// Time is passed in; units go out through `send`. Uses the coordinator's
// scheduler, state and peer table by reference. Not thread-safe.
#pragma once

#include <cstdint>
#include <functional>
#include <set>
#include <string>

#include <zmq.hpp>

#include "coordinator/es_coordinator.h"
#include "coordinator/es_state.h"
#include "coordinator/es_verifier.h"
#include "coordinator/peer_table.h"
#include "coordinator/unit_scheduler.h"
#include "proto/wire.pb.h"

namespace strider::coordinator {

struct EsDispatchParts {
  const CoordinatorOptions& options;  // config: lease_ms
  UnitScheduler& scheduler;
  const EsState& state;  // the generation's data
  PeerTable<EsWorker>& workers;
  // Sends a unit to the worker of `identity`, with `data` (null: none) as its
  // body's shared second frame (proto::Send).
  std::function<void(const std::string& identity, const wire::WorkUnit& unit, zmq::message_t* data)>
      send;
};

class EsDispatch {
 public:
  explicit EsDispatch(EsDispatchParts parts) : p_(std::move(parts)) {}

  // Something may free or want work: the next Serve walks the workers.
  void Wake() { wake_ = true; }
  // The worker of `identity` asked for work (its EsWorker::wants counts how
  // much): Serve walks only the workers that asked.
  void Asked(const std::string& identity) { asking_.insert(identity); }
  // Gives units to the waiting workers (leased from now_ms), if woken or
  // 50 ms after the last walk.
  void Serve(int64_t now_ms);

  // The worker of `identity` held work and did not answer (`why`): less room
  // for it, then none; counted on its record if it is gone. Logged, the first
  // few, then every 100th.
  void Miss(const std::string& identity, const char* why);
  // Takes back the units whose lease ran out at now_ms (UnitScheduler::
  // ExpireLeases), a miss for each worker that held one.
  void ExpireLeases(int64_t now_ms);
  // At the end of a generation: a miss for each worker that took units and
  // returned nothing while the others did it (UnitScheduler::Slackers).
  void JudgeSlackers();
  // How often every connected worker had lost its room while work waited,
  // and each got room for one unit again.
  uint64_t second_chances() const { return second_chances_; }

 private:
  void SendUnit(const std::string& identity, EsWorker& w, const UnitSpec& unit);

  EsDispatchParts p_;
  bool wake_ = true;
  int64_t served_ms_ = 0;
  // The workers that asked for work and may still want some, by identity (the
  // peer table's order); Serve drops those gone or served.
  std::set<std::string> asking_;
  uint64_t logged_misses_ = 0;
  uint64_t second_chances_ = 0;
  // The generation data's encoded WorkUnit field, and the generation it is of.
  zmq::message_t data_frame_;
  int64_t data_frame_generation_ = -1;
};

}  // namespace strider::coordinator
