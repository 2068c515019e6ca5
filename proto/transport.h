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
// but their count was wrong (out->bytes still counts them). With
// `split_body` (the workers' side: only the coordinator sends so), a body
// sent in two frames (Send's shared_tail) is received as one: the frames
// concatenated, which for a protobuf body is the message with the tail's
// fields merged in; without it a third frame is a wrong count.
RecvStatus Receive(zmq::socket_t& socket, bool router, RawMessage* out, bool split_body = false);

// Sends header + body (prefixed by `identity` on a ROUTER), then, if given,
// `shared_tail` as the body's second frame: encoded fields of the body's
// message that many messages share (the ES coordinator's generation data),
// which ZeroMQ sends by reference instead of one copy per message. Returns the
// bytes sent, 0 if the socket could not take it now (the message is dropped).
size_t Send(zmq::socket_t& socket, const std::string* identity, const wire::Header& header,
            const google::protobuf::MessageLite& body, zmq::message_t* shared_tail = nullptr);

}  // namespace strider::proto
