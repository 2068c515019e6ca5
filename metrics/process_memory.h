// The process's memory as Prometheus samples, read from /proc/self/statm at
// each scrape (prometheus-cpp has no process collector):
// strider_process_resident_memory_bytes and strider_process_virtual_memory_bytes.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <prometheus/collectable.h>
#include <prometheus/metric_family.h>

namespace strider::metrics {

struct ProcessMemory {
  uint64_t resident_bytes = 0, virtual_bytes = 0;
};

// This process's memory now; nullopt where /proc/self/statm cannot be read.
std::optional<ProcessMemory> ReadProcessMemory();

class ProcessMemoryCollector : public prometheus::Collectable {
 public:
  std::vector<prometheus::MetricFamily> Collect() const override;
};

}  // namespace strider::metrics
