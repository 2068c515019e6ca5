#include "metrics/process_memory.h"

#include <unistd.h>

#include <fstream>

namespace strider::metrics {

std::optional<ProcessMemory> ReadProcessMemory() {
  std::ifstream in("/proc/self/statm");
  uint64_t size_pages = 0, resident_pages = 0;
  if (!(in >> size_pages >> resident_pages)) return std::nullopt;
  const long page = sysconf(_SC_PAGESIZE);
  const uint64_t p = page > 0 ? static_cast<uint64_t>(page) : 4096;
  return ProcessMemory{resident_pages * p, size_pages * p};
}

std::vector<prometheus::MetricFamily> ProcessMemoryCollector::Collect() const {
  const auto m = ReadProcessMemory();
  if (!m) return {};
  auto family = [](const char* name, const char* help, uint64_t value) {
    prometheus::MetricFamily f{name, help, prometheus::MetricType::Gauge, {}};
    prometheus::ClientMetric c;
    c.gauge.value = static_cast<double>(value);
    f.metric.push_back(c);
    return f;
  };
  return {family("strider_process_resident_memory_bytes",
                 "Resident memory of the process (RSS, /proc/self/statm)", m->resident_bytes),
          family("strider_process_virtual_memory_bytes",
                 "Virtual memory of the process (/proc/self/statm)", m->virtual_bytes)};
}

}  // namespace strider::metrics
