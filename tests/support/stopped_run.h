// A `strider train` run stopped mid-run, for the tests that resume it.
#pragma once

#include <chrono>
#include <csignal>
#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/es_params.h"
#include "tests/support/process.h"

namespace strider::testing {

// Stops `train` (an ES run of `generations` generations into the folder
// `run`, its output in `log`) with SIGTERM once its second generation is
// done: it must exit cleanly with a checkpoint from generation 2 on, and
// before the last (else nothing is left to resume: make the run longer).
inline void StopAfterTwoGenerations(Process& train, const std::string& run, const std::string& log,
                                    uint64_t generations) {
  ASSERT_GE(WaitFor(run + "/metrics.jsonl", "\n", 2, std::chrono::seconds(60)), 0);
  train.Signal(SIGTERM);
  ASSERT_EQ(train.Wait(std::chrono::seconds(30)), 0) << ReadFile(log);
  uint64_t stopped_at = 0;
  EsParams(run, &stopped_at);
  EXPECT_GE(stopped_at, 2u);
  EXPECT_LT(stopped_at, generations) << "nothing was resumed: make the run longer";
}

}  // namespace strider::testing
