#include "coordinator/farewell.h"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "common/clock.h"
#include "proto/transport.h"

namespace strider::coordinator {

FarewellCounts SayFarewell(ServerSocket& socket, const std::set<std::string>& peers,
                           int64_t window_ms, const std::string& what) {
  FarewellCounts counts;
  std::set<std::string> waiting = peers;
  for (const std::string& identity : peers) socket.Send(identity, wire::BYE, wire::Bye{});
  counts.told = peers.size();
  const int64_t end = common::NowMs() + window_ms;
  for (int64_t now = common::NowMs(); !waiting.empty() && now < end; now = common::NowMs()) {
    socket.Wait(static_cast<int>(std::min<int64_t>(end - now, 50)));
    socket.Drain(1000, [&](proto::RawMessage& m) {
      wire::Header h;
      if (!socket.DecodeHeader(m, &h)) return true;  // counted and answered as ever
      if (h.kind() == wire::BYE) {
        counts.answered += waiting.erase(m.identity);
        return true;
      }
      socket.Send(m.identity, wire::BYE, wire::Bye{});
      ++counts.late;
      return true;
    });
  }
  socket.LingerOnClose(proto::kByeLingerMs);
  spdlog::info("told {} {}(s) the run is over: {} answered{}", counts.told, what, counts.answered,
               counts.late > 0
                   ? ", " + std::to_string(counts.late) + " more BYE(s) in answer to others"
                   : std::string());
  return counts;
}

}  // namespace strider::coordinator
