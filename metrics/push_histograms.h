// The A3C parameter server's push histograms in an Exporter's registry:
// strider_a3c_push_seconds (the server's time for one push it takes, from
// the decoded message to the answer sent) and strider_a3c_push_staleness
// (parameter versions between the one a push was computed on and the
// server's when it arrived; the pushes dropped as too stale included).
// Histograms are thread-safe: the server observes, the scrape threads read.
#pragma once

#include <prometheus/histogram.h>
#include <prometheus/registry.h>

namespace strider::metrics {

struct PushHistograms {
  prometheus::Histogram* seconds = nullptr;
  prometheus::Histogram* staleness = nullptr;

  static PushHistograms Register(prometheus::Registry& registry);
};

}  // namespace strider::metrics
