#include "app/metrics_flags.h"

#include "metrics/listen_address.h"

namespace strider::app {

void AddMetricsFlags(CLI::App* cmd, MetricsFlags* f) {
  const std::string g = "Metrics";
  cmd->add_option("--metrics-listen", f->listen,
                  "Serve Prometheus metrics on http://HOST:PORT/metrics (port 0 = any free port, "
                  "logged); off by default")
      ->group(g);
  cmd->add_flag("--metrics-allow-remote", f->allow_remote,
                "Allow a non-loopback --metrics-listen address (the endpoint has no "
                "authentication: only on a network you trust)")
      ->group(g);
}

void AddHealthFileFlag(CLI::App* cmd, std::string* path) {
  cmd->add_option("--health-file", *path,
                  "Refresh this file every second from the main loop, for a liveness probe: "
                  "`strider health FILE` fails once it goes stale (off by default)")
      ->group("Metrics");
}

StatusOr<std::shared_ptr<metrics::Exporter>> StartMetrics(const MetricsFlags& f,
                                                          const std::string& role) {
  if (f.listen.empty()) return std::shared_ptr<metrics::Exporter>();
  auto address = metrics::ParseListenAddress(f.listen, f.allow_remote);
  if (!address.ok()) return address.status();
  return metrics::Exporter::Start(*address, role);
}

}  // namespace strider::app
