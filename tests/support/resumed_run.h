// What the servers' checkpoint round-trip tests compare: the socket's run id
// and traffic that a resume restores, and a checkpoint's bytes but for its
// seconds (the one field that time changes).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "coordinator/server_socket.h"

namespace strider::testing {

inline void ExpectSameRunAndTraffic(const coordinator::ServerSocket& made,
                                    const coordinator::ServerSocket& resumed) {
  EXPECT_EQ(resumed.run_id(), made.run_id());
  EXPECT_EQ(resumed.bytes_in(), made.bytes_in());
  EXPECT_EQ(resumed.bytes_out(), made.bytes_out());
}

// An EsCheckpoint's or A3cCheckpoint's bytes with its elapsed seconds zeroed.
template <typename Checkpoint>
std::string BytesButSeconds(Checkpoint c) {
  c.set_elapsed_seconds(0);
  return c.SerializeAsString();
}

}  // namespace strider::testing
