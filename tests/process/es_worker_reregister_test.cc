// A real worker process against a scripted coordinator of the test's own (a
// ROUTER on TCP loopback): a non-fatal refusal makes the worker say HELLO
// again, and a unit the coordinator sent before it heard that HELLO is still
// done and answered. Dropping it (as the worker once did) left the
// coordinator waiting on a unit nobody computed; the worker was judged a
// slacker and cut off, and with every worker started before the coordinator
// a whole run could stall on that at its first generation.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include <zmq.hpp>

#include "coordinator/es_state.h"
#include "proto/codec.h"
#include "proto/convert.h"
#include "proto/transport.h"
#include "tests/support/process.h"

namespace strider {
namespace {

using namespace std::chrono_literals;

class ScriptedCoordinator {
 public:
  ScriptedCoordinator() {
    proto::ConfigureSocket(router_, proto::WireLimits{});
    router_.bind("tcp://127.0.0.1:*");
    endpoint_ = router_.get(zmq::sockopt::last_endpoint);
  }
  const std::string& endpoint() const { return endpoint_; }

  // The next message from the worker (its kind, its body); false after 20 s.
  bool Next(wire::Kind* kind, std::string* body) {
    zmq::pollitem_t item{router_.handle(), 0, ZMQ_POLLIN, 0};
    const auto end = std::chrono::steady_clock::now() + 20s;
    while (std::chrono::steady_clock::now() < end) {
      if (!proto::PollIn(item, 50)) continue;
      proto::RawMessage m;
      if (proto::Receive(router_, true, &m) != proto::RecvStatus::kOk) continue;
      wire::Header h;
      if (!h.ParseFromString(m.header)) continue;
      identity_ = m.identity;
      *kind = h.kind();
      *body = m.body;
      return true;
    }
    return false;
  }
  void Send(wire::Kind kind, const google::protobuf::MessageLite& body) {
    proto::Send(router_, &identity_, proto::MakeHeader(kind, kRunId, ++seq_), body);
  }
  void Welcome(const config::EsConfig& config) {
    wire::Welcome w;
    w.set_run_id(kRunId);
    proto::ToWire(config, w.mutable_config());
    Send(wire::WELCOME, w);
  }

  static constexpr const char* kRunId = "scripted-run";

 private:
  zmq::context_t context_{1};
  zmq::socket_t router_{context_, zmq::socket_type::router};
  std::string endpoint_;
  std::string identity_;
  uint64_t seq_ = 0;
};

TEST(EsWorkerRegistersAgain, AUnitSentBeforeTheSecondHelloIsStillAnswered) {
  config::EsConfig config;
  config.population = 4;
  config.pairs_per_unit = 1;
  config.eval_every = 0;
  const coordinator::EsState state(config);
  const std::vector<coordinator::UnitSpec> units = state.MakeUnits();
  ASSERT_FALSE(units.empty());

  ScriptedCoordinator c;
  const std::string dir = testing::FreshDir("worker-reregister");
  testing::Process worker({"worker", "--connect", c.endpoint(), "--name", "w"},
                          dir + "/worker.log");

  wire::Kind kind{};
  std::string body;
  ASSERT_TRUE(c.Next(&kind, &body)) << testing::ReadFile(dir + "/worker.log");
  ASSERT_EQ(kind, wire::HELLO);
  c.Welcome(config);
  do {
    ASSERT_TRUE(c.Next(&kind, &body)) << testing::ReadFile(dir + "/worker.log");
  } while (kind != wire::WORK_REQUEST);

  // The refusal a message from before the WELCOME earns (its run id is
  // empty), then at once a unit: the worker reads both before any reply to
  // the HELLO the refusal makes it send.
  wire::Reject refusal;
  refusal.set_reason("run id '' is not this run's");
  c.Send(wire::REJECT, refusal);
  wire::WorkUnit unit;
  unit.set_generation(state.generation());
  unit.set_unit_id(units[0].id);
  unit.set_kind(wire::TRAIN);
  unit.mutable_items()->Assign(units[0].items.begin(), units[0].items.end());
  state.FillGenerationData(unit.mutable_data());
  c.Send(wire::WORK_UNIT, unit);

  int hellos = 0;
  bool answered = false;
  // The worker's heartbeats keep coming: a deadline of its own. A walker with
  // random weights falls within a second or two.
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (!answered && std::chrono::steady_clock::now() < end && c.Next(&kind, &body)) {
    if (kind == wire::HELLO) {
      ++hellos;
      c.Welcome(config);
    } else if (kind == wire::HEARTBEAT) {
      c.Send(wire::HEARTBEAT, wire::Heartbeat{});  // not silent: no reconnect, no HELLO
    } else if (kind == wire::UNIT_RESULT) {
      wire::UnitResult r;
      ASSERT_TRUE(r.ParseFromString(body));
      EXPECT_EQ(r.unit_id(), units[0].id);
      EXPECT_EQ(r.generation(), state.generation());
      EXPECT_EQ(r.outcomes_size(), 2);  // one antithetic pair
      answered = true;
    }
  }
  EXPECT_EQ(hellos, 1) << "the refusal should make it register again, once";
  EXPECT_TRUE(answered) << "the unit sent before the second HELLO was dropped:\n"
                        << testing::ReadFile(dir + "/worker.log");
}

}  // namespace
}  // namespace strider
