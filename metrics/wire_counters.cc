#include "metrics/wire_counters.h"

namespace strider::metrics {

WireCounters WireCounters::Register(prometheus::Registry& registry,
                                    const std::vector<std::string>& reject_kinds) {
  auto& bytes = prometheus::BuildCounter()
                    .Name("strider_wire_bytes_total")
                    .Help("Bytes of ZeroMQ messages, by direction (in: received, out: sent)")
                    .Register(registry);
  auto& rejected = prometheus::BuildCounter()
                       .Name("strider_rejected_messages_total")
                       .Help("Messages refused, by kind (garbage, oversized, stale, ...)")
                       .Register(registry);
  WireCounters c;
  c.bytes_in = &bytes.Add({{"direction", "in"}});
  c.bytes_out = &bytes.Add({{"direction", "out"}});
  for (const std::string& kind : reject_kinds)
    c.rejected.push_back(&rejected.Add({{"kind", kind}}));
  return c;
}

}  // namespace strider::metrics
