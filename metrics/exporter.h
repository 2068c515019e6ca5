// A process's /metrics endpoint (Prometheus text format, prometheus-cpp's
// civetweb server on its own threads): the registry the live counters and
// histograms go into (the socket's bytes and rejections, the A3C push
// histograms, a worker's units), the run report's scalars
// (report_collector.h), process memory (process_memory.h) and
// strider_info{role}. Off unless a command is given --metrics-listen.
//
//   auto e = metrics::Exporter::Start(*address, "coordinator");  // logs the URL
//   prometheus::BuildCounter().Name("...").Register(e->registry()).Add({}).Increment();
//   e->Report(row);   // what RunReporter does with each metrics.jsonl row
#pragma once

#include <memory>
#include <string>

#include <prometheus/registry.h>
#include <nlohmann/json.hpp>

#include "base/status.h"
#include "metrics/listen_address.h"

namespace prometheus {
class Exposer;
}

namespace strider::metrics {

class ReportCollector;
class ProcessMemoryCollector;

class Exporter {
 public:
  // Listens on `address` (port 0: a free one) and logs
  // "metrics: <role> serving http://HOST:PORT/metrics". The error says why
  // the address could not be bound.
  static StatusOr<std::shared_ptr<Exporter>> Start(const ListenAddress& address,
                                                   const std::string& role);
  ~Exporter();
  Exporter(const Exporter&) = delete;
  Exporter& operator=(const Exporter&) = delete;

  prometheus::Registry& registry() { return *registry_; }
  // A run report's row (metrics.jsonl) as samples.
  void Report(const nlohmann::ordered_json& row);
  int port() const { return port_; }
  const std::string& url() const { return url_; }

 private:
  Exporter() = default;

  std::shared_ptr<prometheus::Registry> registry_;
  std::shared_ptr<ReportCollector> report_;
  std::shared_ptr<ProcessMemoryCollector> memory_;
  std::unique_ptr<prometheus::Exposer> exposer_;  // last: stops serving before the rest goes
  int port_ = 0;
  std::string url_;
};

}  // namespace strider::metrics
