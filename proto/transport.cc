#include "proto/transport.h"

#include <cerrno>
#include <chrono>
#include <initializer_list>
#include <string_view>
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

bool PollIn(zmq::pollitem_t* items, int n, int timeout_ms) {
  try {
    return zmq::poll(items, static_cast<size_t>(n), std::chrono::milliseconds(timeout_ms)) > 0;
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return false;
    throw;
  }
}

bool PollIn(zmq::pollitem_t& item, int timeout_ms) { return PollIn(&item, 1, timeout_ms); }

RecvStatus ReceiveFrames(zmq::socket_t& socket, std::vector<zmq::message_t>* frames,
                         size_t* bytes) {
  frames->clear();
  *bytes = 0;
  zmq::message_t msg;
  try {
    if (!socket.recv(msg, zmq::recv_flags::dontwait)) return RecvStatus::kNone;
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return RecvStatus::kNone;
    throw;
  }
  *bytes = msg.size();
  frames->push_back(std::move(msg));
  while (frames->back().more()) {
    zmq::message_t part;
    (void)socket.recv(part, zmq::recv_flags::none);  // parts of a message arrive together
    *bytes += part.size();
    frames->push_back(std::move(part));
    if (frames->size() > 8) {  // drain the rest without keeping it
      while (frames->back().more()) {
        zmq::message_t skip;
        (void)socket.recv(skip, zmq::recv_flags::none);
        *bytes += skip.size();
        frames->back() = std::move(skip);
      }
      return RecvStatus::kBadFrames;
    }
  }
  return RecvStatus::kOk;
}

size_t SendFrames(zmq::socket_t& socket, std::vector<zmq::message_t>& frames) {
  size_t bytes = 0;
  try {
    for (size_t k = 0; k < frames.size(); ++k) {
      const bool last = k + 1 == frames.size();
      const size_t n = frames[k].size();
      // Parts of a message queue together: once the first is taken, so is the rest.
      if (!socket.send(frames[k], last ? zmq::send_flags::dontwait
                                       : zmq::send_flags::sndmore | zmq::send_flags::dontwait)) {
        return 0;
      }
      bytes += n;
    }
  } catch (const zmq::error_t&) {
    return 0;  // EHOSTUNREACH on a ROUTER for a peer that has gone: drop
  }
  return bytes;
}

RecvStatus Receive(zmq::socket_t& socket, bool router, RawMessage* out, bool split_body) {
  std::vector<zmq::message_t> frames;
  const RecvStatus st = ReceiveFrames(socket, &frames, &out->bytes);
  if (st != RecvStatus::kOk) return st;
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

namespace {

// header + body (+ the shared tail, by reference) after the `envelope` frames.
size_t SendEnveloped(zmq::socket_t& socket, std::initializer_list<std::string_view> envelope,
                     const wire::Header& header, const google::protobuf::MessageLite& body,
                     zmq::message_t* shared_tail) {
  std::vector<zmq::message_t> frames;
  frames.reserve(envelope.size() + 3);
  for (std::string_view e : envelope) frames.emplace_back(e.data(), e.size());
  const std::string h = header.SerializeAsString();
  const std::string b = body.SerializeAsString();
  frames.emplace_back(h.data(), h.size());
  frames.emplace_back(b.data(), b.size());
  if (shared_tail != nullptr) {
    frames.emplace_back();
    frames.back().copy(*shared_tail);  // a reference to the same bytes, not a copy of them
  }
  return SendFrames(socket, frames);
}

}  // namespace

size_t Send(zmq::socket_t& socket, const std::string* identity, const wire::Header& header,
            const google::protobuf::MessageLite& body, zmq::message_t* shared_tail) {
  if (identity == nullptr) return SendEnveloped(socket, {}, header, body, shared_tail);
  return SendEnveloped(socket, {*identity}, header, body, shared_tail);
}

std::string RelayedIdentity(std::string_view relay, std::string_view worker) {
  std::string id = "R";
  id.push_back(static_cast<char>(static_cast<unsigned char>(relay.size())));
  id.append(relay.substr(0, 255));
  id.append(worker);
  return id;
}

bool IsRelayedIdentity(std::string_view identity) {
  return !identity.empty() && identity[0] == 'R';
}

bool SplitRelayedIdentity(std::string_view identity, std::string* relay, std::string* worker) {
  if (identity.size() < 2 || identity[0] != 'R') return false;
  const size_t n = static_cast<unsigned char>(identity[1]);
  if (identity.size() < 2 + n) return false;
  relay->assign(identity.substr(2, n));
  worker->assign(identity.substr(2 + n));
  return true;
}

RecvStatus ReceiveRelayed(zmq::socket_t& socket, RawMessage* out) {
  std::vector<zmq::message_t> frames;
  const RecvStatus st = ReceiveFrames(socket, &frames, &out->bytes);
  if (st != RecvStatus::kOk) return st;
  if (frames.size() >= 2)
    out->identity = RelayedIdentity(frames[0].to_string_view(), frames[1].to_string_view());
  if (frames.size() != 4 || frames[0].size() > 255) return RecvStatus::kBadFrames;
  out->header = frames[2].to_string();
  out->body = frames[3].to_string();
  return RecvStatus::kOk;
}

size_t SendRelayed(zmq::socket_t& socket, const std::string& relayed, const wire::Header& header,
                   const google::protobuf::MessageLite& body, zmq::message_t* shared_tail) {
  std::string relay, worker;
  if (!SplitRelayedIdentity(relayed, &relay, &worker)) return 0;
  return SendEnveloped(socket, {relay, worker}, header, body, shared_tail);
}

}  // namespace strider::proto
