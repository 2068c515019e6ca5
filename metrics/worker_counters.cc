#include "metrics/worker_counters.h"

namespace strider::metrics {

WorkerCounters WorkerCounters::Register(prometheus::Registry& registry) {
  auto counter = [&](const char* name, const char* help) -> prometheus::Counter& {
    return prometheus::BuildCounter().Name(name).Help(help).Register(registry).Add({});
  };
  return {
      &counter("strider_worker_units_total", "ES: work units this worker evaluated and returned"),
      &counter("strider_worker_pushes_total", "A3C: gradients this worker's learners pushed"),
      &counter("strider_worker_env_steps_total",
               "Environment steps this worker ran (ES: of the units returned; A3C: of the "
               "pushes)")};
}

}  // namespace strider::metrics
