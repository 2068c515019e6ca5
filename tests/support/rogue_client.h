// A rogue ES client for the hostile-input tests: a raw DEALER on a real
// endpoint that sends messages with whatever header it likes (any kind,
// version or run id), waits for a reply of a given kind, and registers as a
// worker like a real one (HELLO, WELCOME), to misbehave from there.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "proto/codec.h"
#include "proto/transport.h"
#include "tests/support/raw_dealer.h"

namespace strider::testing {

class Rogue : public RawDealer {
 public:
  using RawDealer::RawDealer;
  void Send(wire::Kind kind, const google::protobuf::MessageLite& body,
            uint32_t version = proto::kProtocolVersion, const std::string* run = nullptr) {
    Raw({proto::MakeHeader(kind, run ? *run : run_id_, 0, version).SerializeAsString(),
         body.SerializeAsString()});
  }
  // Waits for a message of `kind`, answering nothing; false on timeout.
  // `seen` (if given) counts every message of kind `count_kind` meanwhile.
  bool Expect(wire::Kind kind, std::string* body, std::chrono::milliseconds timeout,
              wire::Kind count_kind = wire::KIND_UNSPECIFIED, int* seen = nullptr) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
      if (!proto::PollIn(item, 20)) continue;
      proto::RawMessage m;
      while (proto::Receive(socket_, false, &m, /*split_body=*/true) == proto::RecvStatus::kOk) {
        wire::Header h;
        h.ParseFromString(m.header);
        if (h.kind() == wire::WELCOME) run_id_ = h.run_id();
        if (seen != nullptr && h.kind() == count_kind) ++*seen;
        if (h.kind() == kind) {
          *body = m.body;
          return true;
        }
        m = proto::RawMessage{};
      }
    }
    return false;
  }
  const std::string& run_id() const { return run_id_; }

 private:
  std::string run_id_;
};

// Registers the rogue as a worker of `algorithm` (HELLO, WELCOME).
inline void Register(Rogue& rogue, wire::Welcome* welcome,
                     std::chrono::milliseconds timeout = std::chrono::seconds(10),
                     wire::Algorithm algorithm = wire::ALGO_ES) {
  wire::Hello hello;
  hello.set_worker_name("rogue");
  hello.set_algorithm(algorithm);
  rogue.Send(wire::HELLO, hello);
  std::string body;
  ASSERT_TRUE(rogue.Expect(wire::WELCOME, &body, timeout));
  ASSERT_TRUE(welcome->ParseFromString(body));
}

}  // namespace strider::testing
