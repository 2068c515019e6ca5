// ZeroMQ transport shared by ES and A3C: sockets configured with size limits,
// messages sent and received as [identity] header body frames, and byte
// counts for the metrics. A socket belongs to one thread.
#pragma once

#include <cstdint>
#include <string>

#include <zmq.hpp>

#include "proto/codec.h"
#include "proto/wire.pb.h"

namespace strider::proto {

// One received message, still undecoded. `identity` is set on ROUTER sockets.
struct RawMessage {
  std::string identity;
  std::string header;
  std::string body;
  size_t bytes = 0;  // all frames
  // ROUTER with CURVE: the sender's public key (Z85) as the ZAP handler
  // allowed it; empty without CURVE.
  std::string peer_key;
};

enum class RecvStatus { kNone, kOk, kBadFrames };

// The header every message starts with (`version` other than
// kProtocolVersion only to test that it is refused).
wire::Header MakeHeader(wire::Kind kind, const std::string& run_id, uint64_t seq,
                        uint32_t version = kProtocolVersion);

// Applies the limits and the options every strider socket uses (no linger on
// close, inbound size cap).
void ConfigureSocket(zmq::socket_t& socket, const WireLimits& limits);

// Waits up to timeout_ms for input on one poll item; a signal ends the wait
// early (returns false) instead of throwing.
bool PollIn(zmq::pollitem_t& item, int timeout_ms);

// Receives one message without blocking. kBadFrames: the frames were drained
// but their count was wrong (out->bytes still counts them).
RecvStatus Receive(zmq::socket_t& socket, bool router, RawMessage* out);

// Sends header + body (prefixed by `identity` on a ROUTER). Returns the bytes
// sent, 0 if the socket could not take it now (the message is dropped).
size_t Send(zmq::socket_t& socket, const std::string* identity, const wire::Header& header,
            const google::protobuf::MessageLite& body);

}  // namespace strider::proto
