// A registered rogue learner against a real A3C run beside an honest one:
// pushes before it was sent parameters, and a second push before the answer
// to the first, are refused as in_flight; pushes beyond the learner's rate
// are refused as rate_limited (and answered later, as the rate allows);
// pushes with out-of-range values are refused as invalid; pushes from a peer
// that never registered as unexpected. All are counted by kind in the
// metrics, none is applied: the one-learner run ends bit-identical to a run
// without the rogue.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "config/a3c_shape.h"
#include "proto/convert.h"
#include "run/a3c_checkpoint.h"
#include "tests/support/process.h"
#include "tests/support/rogue_client.h"
#include "tests/support/status_matchers.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // tests/support/process.h and the other helpers

// 64 environments x 100 steps: 6,400 env steps a push, so at most 31.25
// pushes a second per learner (200,000 env steps a second / 6,400).
const std::vector<std::string> kRun = {"--algo",
                                       "a3c",
                                       "--seed",
                                       "5",
                                       "--total-steps",
                                       "64000",
                                       "--envs-per-learner",
                                       "64",
                                       "--n-steps",
                                       "100",
                                       "--eval-every-steps",
                                       "0"};

std::string ParamBytes(const std::string& dir) {
  auto c = run::LoadA3cCheckpoint(dir);
  if (!c.ok()) return "missing: " + c.status().message();
  return std::string(reinterpret_cast<const char*>(c->message.params().data()),
                     sizeof(float) * static_cast<size_t>(c->message.params_size()));
}

nlohmann::json LastProgressRow(const std::string& dir) {
  std::ifstream in(dir + "/metrics.jsonl");
  nlohmann::json last;
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object() && j.value("row", "") == "progress") last = j;
  }
  return last;
}

// A push of the run's shape: a zero gradient (NaN in entry 0 if `nan`).
wire::A3cPush Push(int n, uint64_t seq, uint64_t version, bool nan) {
  wire::A3cPush p;
  p.set_push_seq(seq);
  p.set_version(version);
  for (int k = 0; k < n; ++k) p.add_gradient(k == 0 && nan ? NAN : 0.0f);
  p.set_steps(4);
  common::ObsStats s(24);
  s.count = 4;
  proto::ToWire(s, p.mutable_obs_stats());
  return p;
}

// A heartbeat of 5 s: a learner's rollout of 6,400 steps can outlast three
// of 1 s on a loaded machine, and a learner presumed dead rejoins under
// another index (other seeds): the run would not be the clean one's.
std::vector<std::string> Flags(const std::string& dir) {
  std::ofstream(dir + "/slow.toml") << "heartbeat_ms = 5000\n";
  return With(kRun, {"--config", dir + "/slow.toml"});
}

// Whether a progress row says a push was applied.
bool Pushed(const std::string& dir) {
  std::ifstream in(dir + "/metrics.jsonl");
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object() && j.value("version", uint64_t{0}) > 0) return true;
  }
  return false;
}

TEST(A3cRogue, InFlightRateLimitedAndInvalidPushesAreRefusedCountedAndChangeNothing) {
  const std::string clean = FreshDir("a3c-rogue-clean");
  Process train(With({"train", "--workers", "1", "--quiet", "--out", clean}, Flags(clean)),
                clean + "/log");
  ASSERT_EQ(train.Wait(180s), 0) << testing::ReadFile(clean + "/log");

  const std::string dir = FreshDir("a3c-rogue");
  Process server(
      With({"coordinator", "--bind", "tcp://127.0.0.1:*", "--quiet", "--out", dir}, Flags(dir)),
      dir + "/server.log");
  const std::string endpoint = testing::WaitForFile(dir + "/endpoint", 10s);
  ASSERT_FALSE(endpoint.empty());
  Process honest({"worker", "--algo", "a3c", "--connect", endpoint, "--name", "honest"},
                 dir + "/honest.log");
  ASSERT_GE(testing::WaitFor(dir + "/server.log", "joined as learner 0", 1, 30s), 0);
  // Once the honest learner has pushed, a rogue push on version 0 is never
  // one on the version the rogue is sent.
  for (int k = 0; k < 3000 && !Pushed(dir); ++k) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(Pushed(dir));

  testing::Rogue rogue(endpoint);  // learner 1: the honest one's seeds are unchanged
  wire::Welcome welcome;
  ASSERT_NO_FATAL_FAILURE(testing::Register(rogue, &welcome, 10s, wire::ALGO_A3C));
  const auto config = proto::FromWire(welcome.a3c_config());
  ASSERT_OK(config);
  const int n = common::ActorCritic(config::A3cShape(*config)).num_params();
  testing::Rogue stranger(endpoint);  // never registered
  stranger.Send(wire::A3C_PUSH, Push(n, 1, 0, false), proto::kProtocolVersion, &rogue.run_id());

  rogue.Send(wire::A3C_PUSH, Push(n, 1, 0, false));  // before any parameters: in flight
  rogue.Send(wire::A3C_PULL, wire::A3cPull{});
  std::string body;
  ASSERT_TRUE(rogue.Expect(wire::A3C_PARAMS, &body, 10s));
  wire::A3cParams params;
  ASSERT_TRUE(params.ParseFromString(body));
  ASSERT_GT(params.version(), 0u);
  // A burst of pushes carrying NaN, without waiting: each is invalid; the
  // first ones are answered until the learner's rate is spent.
  constexpr int kBurst = 500;
  for (int k = 0; k < kBurst; ++k) rogue.Send(wire::A3C_PUSH, Push(n, 2 + k, 0, true));
  // Then pushes the parameter server would take if they answered what it
  // sent: the first is beyond the rate (answered later), the second comes
  // before that answer (or, if the answer left first, is on an old version).
  rogue.Send(wire::A3C_PUSH, Push(n, 5000, 0, false));
  rogue.Send(wire::A3C_PUSH, Push(n, 5001, 0, false));
  ASSERT_EQ(server.Wait(180s), 0) << testing::ReadFile(dir + "/server.log");

  EXPECT_TRUE(ParamBytes(dir) == ParamBytes(clean)) << "a rogue push was applied";
  const auto row = LastProgressRow(dir);
  ASSERT_TRUE(row.is_object());
  const auto& rej = row["rejected"];
  const int in_flight = rej["in_flight"].get<int>();
  EXPECT_TRUE(in_flight == 1 || in_flight == 2) << rej.dump();
  EXPECT_EQ(rej["rate_limited"].get<int>(), 1) << rej.dump();
  EXPECT_EQ(rej["invalid"].get<int>(), kBurst + 2 - in_flight) << rej.dump();
  EXPECT_GE(rej["unexpected"].get<int>(), 1) << rej.dump();
  // Answers to the burst: no more than the rate allowed (a burst of 31, and
  // what refills while the burst is handled), then the rate-limited push's.
  int answers = 0;
  while (rogue.Expect(wire::A3C_PARAMS, &body, 200ms)) ++answers;
  EXPECT_LT(answers, kBurst / 2);
  EXPECT_GE(answers, 2);
}

}  // namespace
}  // namespace strider
