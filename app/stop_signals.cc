#include "app/stop_signals.h"

#include <csignal>

namespace strider::app {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

void OnSignal(int) { g_stop.store(true); }

}  // namespace

const std::atomic<bool>& WatchStopSignals() {
  g_stop.store(false);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  return g_stop;
}

void RequestStop() { g_stop.store(true); }

}  // namespace strider::app
