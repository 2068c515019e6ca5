// A worker process's own counters in an Exporter's registry:
// strider_worker_units_total (ES work units evaluated and returned),
// strider_worker_pushes_total (A3C gradients pushed) and
// strider_worker_env_steps_total (environment steps run for them). One set
// per process: every learner thread of an A3C worker adds to the same.
#pragma once

#include <prometheus/counter.h>
#include <prometheus/registry.h>

namespace strider::metrics {

struct WorkerCounters {
  prometheus::Counter* units = nullptr;
  prometheus::Counter* pushes = nullptr;
  prometheus::Counter* env_steps = nullptr;

  static WorkerCounters Register(prometheus::Registry& registry);
};

}  // namespace strider::metrics
