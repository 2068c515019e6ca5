// The live wire counters of a server socket or a worker's link, in an
// Exporter's registry: strider_wire_bytes_total{direction="in"|"out"} and
// strider_rejected_messages_total{kind} (the proto::Reject kinds, counted
// where they are counted today: proto::RejectCounters tells these of each).
// Counters are atomic: the socket's thread adds, the scrape threads read.
#pragma once

#include <string>
#include <vector>

#include <prometheus/counter.h>
#include <prometheus/registry.h>

namespace strider::metrics {

struct WireCounters {
  prometheus::Counter* bytes_in = nullptr;
  prometheus::Counter* bytes_out = nullptr;
  std::vector<prometheus::Counter*> rejected;  // by the kind's index in `reject_kinds`

  // Registers both families (or finds them, for a second link in one process)
  // with one rejected counter per name.
  static WireCounters Register(prometheus::Registry& registry,
                               const std::vector<std::string>& reject_kinds);
};

}  // namespace strider::metrics
