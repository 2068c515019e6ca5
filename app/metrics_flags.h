// The --metrics-* flags of `strider coordinator`, `strider worker` and
// `strider train` (which serves the coordinator's, or the parameter
// server's, endpoint; its local workers serve none), parsed once:
//
//   MetricsFlags f;  AddMetricsFlags(cmd, &f);                 // at registration
//   auto m = StartMetrics(f, "coordinator");                   // in the callback
//   if (!m.ok()) { print m.status().message(); exit 2 }
//   options.metrics = *m;                                      // null: off
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "base/status.h"
#include "metrics/exporter.h"

namespace strider::app {

struct MetricsFlags {
  std::string listen;         // --metrics-listen HOST:PORT; empty: off
  bool allow_remote = false;  // --metrics-allow-remote: a non-loopback HOST
};

void AddMetricsFlags(CLI::App* cmd, MetricsFlags* flags);

// --health-file PATH of `strider coordinator` and `strider worker`: the file
// their main loop refreshes every second, for a liveness probe (`strider
// health PATH`; run/health_file.h).
void AddHealthFileFlag(CLI::App* cmd, std::string* path);

// The endpoint the flags ask for, serving already (the URL logged); null
// without --metrics-listen. The error names the flag and what to do.
StatusOr<std::shared_ptr<metrics::Exporter>> StartMetrics(const MetricsFlags& flags,
                                                          const std::string& role);

}  // namespace strider::app
