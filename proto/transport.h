// ZeroMQ transport shared by ES and A3C: sockets configured with size limits,
// messages sent and received as [identity] header body frames, and byte
// counts for the metrics. A socket belongs to one thread.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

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
// The same for `n` items at once (a server's sockets, a relay's two sides).
bool PollIn(zmq::pollitem_t* items, int n, int timeout_ms);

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

// Receives one message's frames without blocking (kNone: nothing waiting).
// More than 8 frames: the rest are drained, kBadFrames. `bytes`: all frames.
RecvStatus ReceiveFrames(zmq::socket_t& socket, std::vector<zmq::message_t>* frames, size_t* bytes);
// Sends `frames` as one message without blocking (they are moved out); the
// bytes sent, 0 if the socket could not take it now.
size_t SendFrames(zmq::socket_t& socket, std::vector<zmq::message_t>& frames);

// Relays (relay/relay.h). A relay carries many workers' messages over one
// connection to the coordinator's relay socket, each prefixed by the
// worker's identity at the relay: [relay, worker, header, body] at the
// coordinator's ROUTER. The coordinator knows such a worker by
// RelayedIdentity(relay, worker), which starts with 'R': an identity
// libzmq makes for a direct peer starts with a zero byte, and a direct
// message under a relayed identity is refused (ServerSocket).
std::string RelayedIdentity(std::string_view relay, std::string_view worker);
// The high-water mark (messages) of both ends of a relay's connection. A
// ROUTER drops past it, and one relay's connection carries a generation's
// burst for all its workers (a few messages each in flight): room for a
// hundred thousand workers behind one relay, where a direct peer gets
// 10,000 messages (ConfigureSocket).
inline constexpr int kRelayHwm = 1000000;

// How long a process that said BYE (a server at the end of its run, a worker
// that stops) lets its sockets deliver what is still queued before they
// close; every other close drops it (ConfigureSocket: no linger).
inline constexpr int kByeLingerMs = 2000;
bool IsRelayedIdentity(std::string_view identity);
// The relay's and the worker's identities in a RelayedIdentity; false if it
// is not one.
bool SplitRelayedIdentity(std::string_view identity, std::string* relay, std::string* worker);
// Receives one message on a coordinator's relay socket: [relay, worker,
// header, body], the identity RelayedIdentity(relay, worker), no peer key
// (the relay's key only says which relay). Any other frame count: kBadFrames.
RecvStatus ReceiveRelayed(zmq::socket_t& socket, RawMessage* out);
// Send, to the worker behind a relay (`relayed`: a RelayedIdentity) through
// the coordinator's relay socket. 0 if `relayed` is not one.
size_t SendRelayed(zmq::socket_t& socket, const std::string& relayed, const wire::Header& header,
                   const google::protobuf::MessageLite& body,
                   zmq::message_t* shared_tail = nullptr);

}  // namespace strider::proto
