// The end of a run: every peer is told BYE, and the BYE is made to arrive.
//
// One BYE is one unacknowledged message; lost (still queued when the
// coordinator exits, or on a path that changed, as through a relay that was
// restarted), it left its worker waiting for ever for a coordinator that was
// gone (issue 29). So a peer answers BYE with its own BYE, and until every
// peer has, or `window_ms` has passed, the server answers any message from
// anyone (a heartbeat, which each live peer sends at least once a heartbeat
// interval, whatever path it now takes) with BYE. Then the sockets deliver
// what is still queued before they close (proto::kByeLingerMs). A run whose
// peers all answer at once ends at once.
#pragma once

#include <cstdint>
#include <set>
#include <string>

#include "coordinator/server_socket.h"

namespace strider::coordinator {

struct FarewellCounts {
  size_t told = 0;      // peers sent BYE at the start
  size_t answered = 0;  // of them, those that answered with BYE
  size_t late = 0;      // BYEs sent in answer to other messages in the window
};

// Sends BYE to each of `peers` (identities), then serves the farewell window,
// and logs "told N <what>(s) the run is over: A answered[, L more BYE(s) in
// answer to others]".
FarewellCounts SayFarewell(ServerSocket& socket, const std::set<std::string>& peers,
                           int64_t window_ms, const std::string& what);

}  // namespace strider::coordinator
