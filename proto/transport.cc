#include "proto/transport.h"

#include <cerrno>
#include <chrono>
#include <vector>

namespace strider::proto {

wire::Header MakeHeader(wire::Kind kind, const std::string& run_id, uint64_t seq,
                        uint32_t version) {
  wire::Header h;
  h.set_protocol_version(version);
  h.set_run_id(run_id);
  h.set_kind(kind);
  h.set_seq(seq);
  return h;
}

void ConfigureSocket(zmq::socket_t& socket, const WireLimits& limits) {
  socket.set(zmq::sockopt::linger, 0);
  socket.set(zmq::sockopt::maxmsgsize,
             static_cast<int64_t>(limits.max_body_bytes + limits.max_header_bytes + 1024));
  socket.set(zmq::sockopt::sndhwm, 10000);
  socket.set(zmq::sockopt::rcvhwm, 10000);
}

bool PollIn(zmq::pollitem_t& item, int timeout_ms) {
  try {
    return zmq::poll(&item, 1, std::chrono::milliseconds(timeout_ms)) > 0;
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return false;
    throw;
  }
}

RecvStatus Receive(zmq::socket_t& socket, bool router, RawMessage* out, bool split_body) {
  std::vector<zmq::message_t> frames;
  zmq::message_t msg;
  try {
    if (!socket.recv(msg, zmq::recv_flags::dontwait)) return RecvStatus::kNone;
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return RecvStatus::kNone;
    throw;
  }
  out->bytes = msg.size();
  frames.push_back(std::move(msg));
  while (frames.back().more()) {
    zmq::message_t part;
    (void)socket.recv(part, zmq::recv_flags::none);  // parts of a message arrive together
    out->bytes += part.size();
    frames.push_back(std::move(part));
    if (frames.size() > 8) {  // drain the rest without keeping it
      while (frames.back().more()) {
        zmq::message_t skip;
        (void)socket.recv(skip, zmq::recv_flags::none);
        out->bytes += skip.size();
        frames.back() = std::move(skip);
      }
      return RecvStatus::kBadFrames;
    }
  }
  const size_t want = router ? 3 : 2;
  if (router && !frames.empty()) out->identity = frames[0].to_string();
  if (frames.size() != want && !(split_body && frames.size() == want + 1))
    return RecvStatus::kBadFrames;
  const size_t h = router ? 1 : 0;
  if (router) {
    // zmq_msg_gets: NULL (EINVAL) when the connection carries no ZAP user id.
    if (const char* key = zmq_msg_gets(frames[h].handle(), "User-Id")) out->peer_key = key;
  }
  out->header = frames[h].to_string();
  out->body = frames[h + 1].to_string();
  if (frames.size() == want + 1) out->body.append(frames[h + 2].data<char>(), frames[h + 2].size());
  return RecvStatus::kOk;
}

size_t Send(zmq::socket_t& socket, const std::string* identity, const wire::Header& header,
            const google::protobuf::MessageLite& body, zmq::message_t* shared_tail) {
  const std::string h = header.SerializeAsString();
  const std::string b = body.SerializeAsString();
  size_t bytes = h.size() + b.size();
  const auto last = zmq::send_flags::dontwait;
  const auto more = zmq::send_flags::sndmore | zmq::send_flags::dontwait;
  try {
    if (identity != nullptr) {
      if (!socket.send(zmq::buffer(*identity), more)) return 0;
      bytes += identity->size();
    }
    if (!socket.send(zmq::buffer(h), more)) return 0;
    if (shared_tail == nullptr) {
      socket.send(zmq::buffer(b), last);
    } else {
      // Parts of a message queue together: once the first is taken, so is the rest.
      socket.send(zmq::buffer(b), more);
      zmq::message_t tail;
      tail.copy(*shared_tail);  // a reference to the same bytes, not a copy of them
      socket.send(tail, last);
      bytes += shared_tail->size();
    }
  } catch (const zmq::error_t&) {
    return 0;  // EHOSTUNREACH on a ROUTER for a peer that has gone: drop
  }
  return bytes;
}

}  // namespace strider::proto
