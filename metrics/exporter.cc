#include "metrics/exporter.h"

#include <exception>

#include <prometheus/exposer.h>
#include <prometheus/gauge.h>
#include <spdlog/spdlog.h>

#include "metrics/process_memory.h"
#include "metrics/report_collector.h"

namespace strider::metrics {

StatusOr<std::shared_ptr<Exporter>> Exporter::Start(const ListenAddress& address,
                                                    const std::string& role) {
  std::shared_ptr<Exporter> e(new Exporter());
  e->registry_ = std::make_shared<prometheus::Registry>();
  e->report_ = std::make_shared<ReportCollector>();
  e->memory_ = std::make_shared<ProcessMemoryCollector>();
  prometheus::BuildGauge()
      .Name("strider_info")
      .Help("1, labelled with what this process is (coordinator, parameter_server, worker)")
      .Register(*e->registry_)
      .Add({{"role", role}})
      .Set(1);
  try {
    // Two threads: a scrape never waits for a slow other scrape.
    e->exposer_ = std::make_unique<prometheus::Exposer>(
        std::vector<std::string>{"listening_ports", address.civetweb(), "num_threads", "2"});
  } catch (const std::exception& ex) {
    return Status::Error(StatusCode::kIoError,
                         "cannot serve metrics on " + address.civetweb() + ": " + ex.what() +
                             "; pick a free port with --metrics-listen (0 = any free port)");
  }
  e->exposer_->RegisterCollectable(e->registry_);
  e->exposer_->RegisterCollectable(e->report_);
  e->exposer_->RegisterCollectable(e->memory_);
  const std::vector<int> ports = e->exposer_->GetListeningPorts();
  e->port_ = ports.empty() ? address.port : ports.front();
  const std::string host = address.ipv6 ? "[" + address.host + "]" : address.host;
  e->url_ = "http://" + host + ":" + std::to_string(e->port_) + "/metrics";
  spdlog::info("metrics: {} serving {}", role, e->url_);
  return e;
}

Exporter::~Exporter() = default;

void Exporter::Report(const nlohmann::ordered_json& row) { report_->Report(row); }

}  // namespace strider::metrics
