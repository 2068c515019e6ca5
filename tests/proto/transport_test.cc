// proto/transport over real ZeroMQ sockets (a ROUTER and two DEALERs on TCP
// loopback): a body sent with a shared tail frame arrives as one body, the
// message with the tail's fields merged in, at every peer it went to; the
// tail stays intact for the next message; the coordinator's side refuses a
// split body, and a frame too many is refused everywhere; a relay's envelope
// round-trips under the relayed identity.
#include "proto/transport.h"

#include <chrono>
#include <string>

#include <gtest/gtest.h>
#include <zmq.hpp>

namespace strider::proto {
namespace {

class Sockets : public ::testing::Test {
 protected:
  void SetUp() override {
    ConfigureSocket(router_, WireLimits{});
    router_.bind("tcp://127.0.0.1:*");
    const std::string endpoint = router_.get(zmq::sockopt::last_endpoint);
    for (int k = 0; k < 2; ++k) {
      ConfigureSocket(dealers_[k], WireLimits{});
      dealers_[k].set(zmq::sockopt::routing_id, "d" + std::to_string(k));
      dealers_[k].connect(endpoint);
      // The router learns a dealer's identity from its first message.
      Send(dealers_[k], nullptr, MakeHeader(wire::HELLO, "", 1), wire::Hello{});
      RawMessage m;
      ASSERT_EQ(Next(router_, true, &m), RecvStatus::kOk);
      EXPECT_EQ(m.identity, "d" + std::to_string(k));
    }
  }

  // A ROUTER receives as the coordinator does (no split bodies), a DEALER as
  // a worker does.
  static RecvStatus Next(zmq::socket_t& s, bool router, RawMessage* m) {
    zmq::pollitem_t item{s.handle(), 0, ZMQ_POLLIN, 0};
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < end) {
      if (!PollIn(item, 50)) continue;
      const RecvStatus st = Receive(s, router, m, /*split_body=*/!router);
      if (st != RecvStatus::kNone) return st;
    }
    return RecvStatus::kNone;
  }

  zmq::context_t context_{1};
  zmq::socket_t router_{context_, zmq::socket_type::router};
  zmq::socket_t dealers_[2] = {zmq::socket_t(context_, zmq::socket_type::dealer),
                               zmq::socket_t(context_, zmq::socket_type::dealer)};
};

TEST_F(Sockets, ABodyWithASharedTailArrivesWholeAtEveryPeer) {
  wire::WorkUnit only_data;
  for (int k = 0; k < 3000; ++k)
    only_data.mutable_data()->add_params(0.25f * static_cast<float>(k));
  only_data.mutable_data()->set_generation(7);
  const std::string tail_bytes = only_data.SerializeAsString();
  zmq::message_t tail(tail_bytes.data(), tail_bytes.size());

  for (int k = 0; k < 2; ++k) {
    wire::WorkUnit unit;
    unit.set_generation(7);
    unit.set_unit_id(static_cast<uint64_t>(40 + k));
    unit.add_items(static_cast<uint32_t>(k));
    const std::string id = "d" + std::to_string(k);
    const size_t sent = Send(router_, &id, MakeHeader(wire::WORK_UNIT, "run", 2), unit, &tail);
    EXPECT_GT(sent, tail_bytes.size());
    EXPECT_EQ(tail.to_string(), tail_bytes);  // still there for the next peer

    RawMessage m;
    ASSERT_EQ(Next(dealers_[k], false, &m), RecvStatus::kOk);
    EXPECT_EQ(m.bytes + id.size(), sent);  // the identity frame stays at the router
    wire::WorkUnit got;
    ASSERT_TRUE(got.ParseFromString(m.body));
    EXPECT_EQ(got.unit_id(), static_cast<uint64_t>(40 + k));
    ASSERT_EQ(got.items_size(), 1);
    EXPECT_EQ(got.items(0), static_cast<uint32_t>(k));
    ASSERT_TRUE(got.has_data());
    EXPECT_EQ(got.data().generation(), 7u);
    ASSERT_EQ(got.data().params_size(), 3000);
    EXPECT_EQ(got.data().params(2999), 0.25f * 2999.0f);
  }
}

TEST_F(Sockets, TheCoordinatorsSideTakesNoSplitBody) {
  wire::WorkUnit only_data;
  only_data.mutable_data()->set_generation(1);
  zmq::message_t tail = zmq::message_t(only_data.SerializeAsString());
  Send(dealers_[0], nullptr, MakeHeader(wire::UNIT_RESULT, "", 5), wire::UnitResult{}, &tail);
  RawMessage m;
  EXPECT_EQ(Next(router_, true, &m), RecvStatus::kBadFrames);
  EXPECT_EQ(m.identity, "d0");
}

TEST_F(Sockets, AFrameTooManyIsRefusedAndTheNextMessageStillArrives) {
  const std::string h = MakeHeader(wire::HEARTBEAT, "", 3).SerializeAsString();
  dealers_[0].send(zmq::buffer(h), zmq::send_flags::sndmore);
  dealers_[0].send(zmq::buffer(std::string("a")), zmq::send_flags::sndmore);
  dealers_[0].send(zmq::buffer(std::string("b")), zmq::send_flags::sndmore);
  dealers_[0].send(zmq::buffer(std::string("c")), zmq::send_flags::none);
  RawMessage m;
  EXPECT_EQ(Next(router_, true, &m), RecvStatus::kBadFrames);
  Send(dealers_[0], nullptr, MakeHeader(wire::HEARTBEAT, "", 4), wire::Heartbeat{});
  RawMessage next;
  EXPECT_EQ(Next(router_, true, &next), RecvStatus::kOk);
  EXPECT_EQ(next.identity, "d0");
}

// A relay's envelope: the worker's identity at the relay, then header and
// body. The coordinator's relay socket reads it as one peer per (relay,
// worker); an answer sent to that identity reaches the relay with the
// worker's identity first, and anything but four frames is refused.
TEST_F(Sockets, ARelayedMessageArrivesUnderItsWorkersIdentityAndTheAnswerGoesBack) {
  const std::string worker = std::string("\0w7", 3);
  Send(dealers_[1], &worker, MakeHeader(wire::HEARTBEAT, "run", 9), wire::Heartbeat{});
  RawMessage m;
  zmq::pollitem_t item{router_.handle(), 0, ZMQ_POLLIN, 0};
  ASSERT_TRUE(PollIn(item, 10000));
  ASSERT_EQ(ReceiveRelayed(router_, &m), RecvStatus::kOk);
  EXPECT_EQ(m.identity, RelayedIdentity("d1", worker));
  EXPECT_TRUE(IsRelayedIdentity(m.identity));
  EXPECT_FALSE(IsRelayedIdentity(std::string("\0abcd", 5)));  // what libzmq makes for a peer
  std::string relay, back;
  ASSERT_TRUE(SplitRelayedIdentity(m.identity, &relay, &back));
  EXPECT_EQ(relay, "d1");
  EXPECT_EQ(back, worker);
  EXPECT_FALSE(
      SplitRelayedIdentity(std::string("R\x09") + "ab", &relay, &back));  // says 9 bytes, has 2
  wire::Header h;
  ASSERT_TRUE(h.ParseFromString(m.header));
  EXPECT_EQ(h.seq(), 9u);

  wire::WorkUnit only_data;
  only_data.mutable_data()->set_generation(4);
  zmq::message_t tail = zmq::message_t(only_data.SerializeAsString());
  EXPECT_GT(SendRelayed(router_, m.identity, MakeHeader(wire::WORK_UNIT, "run", 1),
                        wire::WorkUnit{}, &tail),
            0u);
  EXPECT_EQ(
      SendRelayed(router_, "not relayed", MakeHeader(wire::HEARTBEAT, "run", 2), wire::Heartbeat{}),
      0u);
  // The relay (a DEALER here) gets [worker, header, body, tail].
  std::vector<zmq::message_t> frames;
  size_t bytes = 0;
  zmq::pollitem_t at_relay{dealers_[1].handle(), 0, ZMQ_POLLIN, 0};
  ASSERT_TRUE(PollIn(at_relay, 10000));
  ASSERT_EQ(ReceiveFrames(dealers_[1], &frames, &bytes), RecvStatus::kOk);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[0].to_string(), worker);
  wire::WorkUnit unit;
  ASSERT_TRUE(unit.ParseFromString(frames[2].to_string() + frames[3].to_string()));
  EXPECT_EQ(unit.data().generation(), 4u);

  // Without the worker's identity: three frames at the relay socket, refused.
  Send(dealers_[1], nullptr, MakeHeader(wire::HEARTBEAT, "run", 10), wire::Heartbeat{});
  ASSERT_TRUE(PollIn(item, 10000));
  RawMessage short_one;
  EXPECT_EQ(ReceiveRelayed(router_, &short_one), RecvStatus::kBadFrames);
}

}  // namespace
}  // namespace strider::proto
