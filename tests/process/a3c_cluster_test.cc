// A3C end to end, with real processes over real ZeroMQ sockets: a one-learner
// run is a pure function of its config and seed (with the MLP, and with the
// LSTM and an observation history); a learner killed mid-run is
// noticed and the run goes on with a learner that joins; a stopped parameter
// server resumes from its checkpoint and its learners rejoin by themselves;
// a finished run lengthened on --resume trains on to its new length;
// a seeded one-learner run's evaluation return improves; `strider evaluate`
// runs an A3C checkpoint; an ES worker is refused with a clear message; an
// A3C mixture warm-started from the committed ES mixture evaluates as it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/es_seeds.h"
#include "common/normalizer.h"
#include "config/a3c_shape.h"
#include "proto/codec.h"
#include "proto/convert.h"
#include "proto/transport.h"
#include "run/a3c_checkpoint.h"
#include "run/run_files.h"
#include "tests/support/es_params.h"
#include "tests/support/process.h"
#include "tests/support/raw_dealer.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // tests/support/process.h and the other helpers

// Small learners (2 environments x 8 steps per push), one-episode evaluations.
std::vector<std::string> RunFlags(uint64_t total_steps, uint64_t eval_every) {
  return {"--algo",
          "a3c",
          "--seed",
          "5",
          "--total-steps",
          std::to_string(total_steps),
          "--envs-per-learner",
          "2",
          "--eval-every-steps",
          std::to_string(eval_every),
          "--eval-episodes",
          "1"};
}

// A config file with fast failure detection and frequent checkpoints.
std::string FastConfig(const std::string& dir) {
  std::ofstream(dir + "/fast.toml") << "heartbeat_ms = 100\ncheckpoint_every_s = 1\n";
  return dir + "/fast.toml";
}

run::A3cCheckpointData Final(const std::string& dir) {
  auto c = run::LoadA3cCheckpoint(dir);
  EXPECT_TRUE(c.ok()) << c.status().message();
  return c.ok() ? *c : run::A3cCheckpointData{};
}

std::string ParamBytes(const run::A3cCheckpointData& c) {
  return c.message.params().empty()
             ? std::string("no parameters")
             : std::string(reinterpret_cast<const char*>(c.message.params().data()),
                           sizeof(float) * static_cast<size_t>(c.message.params_size()));
}

std::vector<nlohmann::json> Rows(const std::string& dir, const std::string& kind) {
  std::ifstream in(dir + "/metrics.jsonl");
  std::vector<nlohmann::json> rows;
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object() && j.value("row", "") == kind) rows.push_back(j);
  }
  return rows;
}

// `config`: the text of a --config file (none if empty).
std::string Train(const std::string& name, uint64_t total_steps, uint64_t eval_every,
                  const std::string& config = "", const std::vector<std::string>& extra = {}) {
  const std::string dir = FreshDir(name);
  std::vector<std::string> flags = With(RunFlags(total_steps, eval_every), extra);
  if (!config.empty()) {
    std::ofstream(dir + "/memory.toml") << config;
    flags.insert(flags.end(), {"--config", dir + "/memory.toml"});
  }
  Process p(With({"train", "--workers", "1", "--quiet", "--out", dir}, flags), dir + "/log");
  EXPECT_EQ(p.Wait(180s), 0) << testing::ReadFile(dir + "/log");
  return dir;
}

TEST(A3cCluster, OneLearnerRunIsAPureFunctionOfConfigAndSeed) {
  const std::string a = Train("pure-a", 20000, 10000), b = Train("pure-b", 20000, 10000);
  const auto ca = Final(a), cb = Final(b);
  EXPECT_GE(ca.message.env_steps(), 20000u);
  EXPECT_EQ(ca.message.env_steps(), cb.message.env_steps());
  EXPECT_EQ(ca.message.version(), cb.message.version());
  EXPECT_EQ(ParamBytes(ca), ParamBytes(cb));
  // One learner: nothing is ever stale, every push is applied.
  EXPECT_EQ(ca.message.pushes_applied(), ca.message.version());
  EXPECT_EQ(ca.message.pushes_stale(), 0u);
  EXPECT_EQ(ca.message.staleness_histogram(0), ca.message.pushes_applied());
  // Evaluations at 0, 10,000 and 20,000 steps, the same in both runs.
  const auto ea = Rows(a, "eval"), eb = Rows(b, "eval");
  ASSERT_EQ(ea.size(), 3u);
  ASSERT_EQ(eb.size(), 3u);
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(ea[k]["eval_return"], eb[k]["eval_return"]);
  EXPECT_TRUE(std::filesystem::exists(a + "/checkpoints/best.pb"));
  EXPECT_TRUE(std::filesystem::exists(a + "/config.toml"));
}

// The same for a recurrent policy with an observation history: an LSTM
// learner's run (its state carried across rollouts, the gradient through
// time) is as reproducible, and its checkpoint is a policy `strider
// inspect`, `evaluate` and `render` run. The second run says the same with
// the flags --policy, --lstm-size and --history instead of config keys.
TEST(A3cCluster, OneLearnerLstmRunIsAPureFunctionOfConfigAndSeed) {
  const std::string a = Train("lstm-a", 20000, 10000,
                              "policy = \"lstm\"\nlstm_size = 8\nhistory = 2\nhidden = [16]\n");
  const std::string b = Train("lstm-b", 20000, 10000, "hidden = [16]\n",
                              {"--policy", "lstm", "--lstm-size", "8", "--history", "2"});
  const auto ca = Final(a), cb = Final(b);
  EXPECT_EQ(ca.config.policy, common::PolicyKind::kLstm);
  EXPECT_EQ(ca.config.history, 2);
  EXPECT_EQ(ca.message.params_size(),
            common::ActorCritic(config::A3cShape(ca.config)).num_params());
  EXPECT_GE(ca.message.env_steps(), 20000u);
  EXPECT_EQ(ca.message.env_steps(), cb.message.env_steps());
  EXPECT_EQ(ca.message.version(), cb.message.version());
  EXPECT_EQ(ParamBytes(ca), ParamBytes(cb));
  const auto ea = Rows(a, "eval"), eb = Rows(b, "eval");
  ASSERT_EQ(ea.size(), 3u);
  ASSERT_EQ(eb.size(), 3u);
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(ea[k]["eval_return"], eb[k]["eval_return"]);

  Process inspect({"inspect", a}, a + "/inspect.log");
  EXPECT_EQ(inspect.Wait(30s), 0) << testing::ReadFile(a + "/inspect.log");
  EXPECT_NE(testing::ReadFile(a + "/inspect.log").find("policy lstm 8, history 2, hidden [16]"),
            std::string::npos)
      << testing::ReadFile(a + "/inspect.log");
  Process eval({"evaluate", a, "--episodes", "2", "--threads", "1"}, a + "/eval.log");
  EXPECT_EQ(eval.Wait(60s), 0) << testing::ReadFile(a + "/eval.log");
  EXPECT_NE(testing::ReadFile(a + "/eval.log").find("A3C"), std::string::npos);
  Process render({"render", a, "--max-steps", "20", "--every", "10", "--scale", "0.2", "--out",
                  a + "/episode.gif"},
                 a + "/render.log");
  EXPECT_EQ(render.Wait(60s), 0) << testing::ReadFile(a + "/render.log");
  EXPECT_TRUE(std::filesystem::exists(a + "/episode.gif"));
}

// Same seed, one learner: the noise-free policy after 150,000 steps walks
// further than the initial one (deterministic, so the margin is not luck).
TEST(A3cCluster, SeededOneLearnerRunImprovesItsEvaluation) {
  const std::string dir = Train("improves", 150000, 150000);
  const auto rows = Rows(dir, "eval");
  ASSERT_EQ(rows.size(), 2u) << testing::ReadFile(dir + "/log");
  const double before = rows[0]["eval_return"], after = rows[1]["eval_return"];
  std::printf("evaluation return %.2f -> %.2f\n", before, after);
  EXPECT_GT(after, before + 20);
}

// A parameter server alone, with learners started apart.
struct Cluster {
  std::string dir;
  std::unique_ptr<Process> server;
  std::string endpoint;
  Cluster(const std::string& name, uint64_t total_steps) {
    dir = FreshDir(name);
    server = std::make_unique<Process>(With({"coordinator", "--bind", "tcp://127.0.0.1:*",
                                             "--quiet", "--out", dir, "--config", FastConfig(dir)},
                                            RunFlags(total_steps, 0)),
                                       dir + "/server.log");
    endpoint = testing::WaitForFile(dir + "/endpoint", 10s);
  }
  std::unique_ptr<Process> Learner(const std::string& name) {
    return std::make_unique<Process>(
        std::vector<std::string>{"worker", "--algo", "a3c", "--connect", endpoint, "--name", name},
        dir + "/" + name + ".log");
  }
  std::string Log() const { return testing::ReadFile(dir + "/server.log"); }
  // Waits for a checkpoint past `steps` env steps.
  bool WaitForSteps(uint64_t steps, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      auto c = run::LoadA3cCheckpoint(dir);
      if (c.ok() && c->message.env_steps() >= steps) return true;
      std::this_thread::sleep_for(50ms);
    }
    return false;
  }
};

TEST(A3cCluster, AKilledLearnerIsNoticedAndAJoiningOneCarriesOn) {
  Cluster c("killed", 120000);
  ASSERT_FALSE(c.endpoint.empty());
  auto victim = c.Learner("victim");
  auto survivor = c.Learner("survivor");
  ASSERT_TRUE(c.WaitForSteps(10000, 60s)) << c.Log();
  victim->Signal(SIGKILL);
  std::this_thread::sleep_for(600ms);  // > 3 heartbeats of 100 ms
  auto joiner = c.Learner("joiner");
  ASSERT_EQ(c.server->Wait(180s), 0) << c.Log();
  const std::string log = c.Log();
  EXPECT_NE(log.find("learner victim is silent"), std::string::npos) << log;
  EXPECT_NE(log.find("learner joiner joined as learner 2"), std::string::npos) << log;
  EXPECT_EQ(survivor->Wait(10s), 0);  // left on the server's BYE
  EXPECT_EQ(joiner->Wait(10s), 0);
  const auto f = Final(c.dir);
  EXPECT_GE(f.message.env_steps(), 120000u);
  EXPECT_EQ(f.message.pushes_duplicate(), 0u);
  EXPECT_EQ(f.message.pushes_invalid(), 0u);
  EXPECT_NE(testing::ReadFile(c.dir + "/joiner.log").find("the server says the run is over"),
            std::string::npos);

  // The checkpoint is a policy `strider evaluate` runs.
  Process eval({"evaluate", c.dir, "--episodes", "2", "--threads", "1"}, c.dir + "/eval.log");
  EXPECT_EQ(eval.Wait(60s), 0) << testing::ReadFile(c.dir + "/eval.log");
  EXPECT_NE(testing::ReadFile(c.dir + "/eval.log").find("A3C"), std::string::npos);
}

TEST(A3cCluster, AStoppedServerResumesAndItsLearnersRejoin) {
  Cluster c("resume", 100000);
  ASSERT_FALSE(c.endpoint.empty());
  auto learner = c.Learner("learner");
  ASSERT_TRUE(c.WaitForSteps(20000, 60s)) << c.Log();
  c.server->Signal(SIGTERM);
  ASSERT_EQ(c.server->Wait(30s), 0) << c.Log();
  const auto stopped = Final(c.dir);
  EXPECT_GE(stopped.message.env_steps(), 20000u);
  EXPECT_LT(stopped.message.env_steps(), 100000u);
  Process resumed(
      {"coordinator", "--algo", "a3c", "--bind", c.endpoint, "--quiet", "--out", c.dir, "--resume"},
      c.dir + "/server.log");
  ASSERT_EQ(resumed.Wait(180s), 0) << c.Log();
  EXPECT_EQ(learner->Wait(10s), 0) << testing::ReadFile(c.dir + "/learner.log");
  const auto f = Final(c.dir);
  EXPECT_GE(f.message.env_steps(), 100000u);
  EXPECT_GT(f.message.version(), stopped.message.version());
  EXPECT_EQ(f.message.run_id(), stopped.message.run_id());
  EXPECT_NE(c.Log().find("resumed A3C run"), std::string::npos);
  // No progress row lists more steps than a later one: the stopped tail was dropped.
  const auto rows = Rows(c.dir, "progress");
  for (size_t k = 1; k < rows.size(); ++k) {
    EXPECT_LE(rows[k - 1]["env_steps_total"].get<uint64_t>(),
              rows[k]["env_steps_total"].get<uint64_t>());
  }
}

// A finished run lengthened on --resume (--total-steps) trains on from where
// it ended to the new length, the same run (its id, its versions going on),
// and says that the decaying learning rate now decays to the new length.
TEST(A3cCluster, AFinishedRunLengthenedOnResumeTrainsOnToTheNewLength) {
  const std::string dir = Train("lengthened", 4000, 0);
  const auto ended = Final(dir);
  ASSERT_GE(ended.message.env_steps(), 4000u);
  ASSERT_LT(ended.message.env_steps(), 8000u);
  const std::string log = dir + "/longer.log";
  Process longer({"train", "--algo", "a3c", "--workers", "1", "--quiet", "--out", dir, "--resume",
                  "--total-steps", "8000"},
                 log);
  ASSERT_EQ(longer.Wait(180s), 0) << testing::ReadFile(log);
  const auto f = Final(dir);
  EXPECT_GE(f.message.env_steps(), 8000u);
  EXPECT_GT(f.message.version(), ended.message.version());
  EXPECT_EQ(f.message.run_id(), ended.message.run_id());
  EXPECT_EQ(f.config.total_steps, 8000u);
  EXPECT_NE(testing::ReadFile(dir + "/config.toml").find("\ntotal_steps = 8000\n"),
            std::string::npos);
  EXPECT_NE(testing::ReadFile(log).find("total_steps changed from 4000 to 8000"), std::string::npos)
      << testing::ReadFile(log);
  EXPECT_NE(testing::ReadFile(log).find("lr_decay is on"), std::string::npos);
}

// CURVE applies to A3C as to ES: an allowed learner trains to the end; a
// learner with an unknown key and one without CURVE never register and give up.
TEST(A3cCluster, CurveLetsAllowedLearnersInAndNoOneElse) {
  const std::string dir = FreshDir("curve");
  for (const char* name : {"server", "allowed", "rogue"}) {
    Process keygen({"keygen", "--out", dir + "/" + name}, dir + "/keygen.log");
    ASSERT_EQ(keygen.Wait(10s), 0) << testing::ReadFile(dir + "/keygen.log");
  }
  Process server(
      With({"coordinator", "--bind", "tcp://127.0.0.1:*", "--quiet", "--out", dir + "/run",
            "--curve-secret", dir + "/server.key", "--curve-allow", dir + "/allowed.pub"},
           RunFlags(30000, 0)),
      dir + "/server.log");
  const std::string endpoint = testing::WaitForFile(dir + "/run/endpoint", 10s);
  ASSERT_FALSE(endpoint.empty()) << testing::ReadFile(dir + "/server.log");
  auto learner = [&](const std::string& name, const std::vector<std::string>& keys) {
    return std::make_unique<Process>(With({"worker", "--algo", "a3c", "--connect", endpoint,
                                           "--name", name, "--give-up-after-ms", "3000"},
                                          keys),
                                     dir + "/" + name + ".log");
  };
  auto rogue = learner(
      "rogue", {"--curve-secret", dir + "/rogue.key", "--curve-server-key", dir + "/server.pub"});
  auto plain = learner("plain", {});
  auto allowed = learner("allowed", {"--curve-secret", dir + "/allowed.key", "--curve-server-key",
                                     dir + "/server.pub"});
  ASSERT_EQ(server.Wait(120s), 0) << testing::ReadFile(dir + "/server.log");
  EXPECT_EQ(allowed->Wait(20s), 0) << testing::ReadFile(dir + "/allowed.log");
  EXPECT_EQ(rogue->Wait(20s), 1) << testing::ReadFile(dir + "/rogue.log");
  EXPECT_EQ(plain->Wait(20s), 1) << testing::ReadFile(dir + "/plain.log");
  const std::string log = testing::ReadFile(dir + "/server.log");
  EXPECT_NE(log.find("learner allowed joined"), std::string::npos) << log;
  EXPECT_EQ(log.find("learner rogue joined"), std::string::npos) << log;
  EXPECT_EQ(log.find("learner plain joined"), std::string::npos) << log;
  EXPECT_GE(Final(dir + "/run").message.env_steps(), 30000u);
  // The refusals are counted in the metrics.
  const auto rows = Rows(dir + "/run", "progress");
  ASSERT_FALSE(rows.empty());
  EXPECT_TRUE(rows.back()["auth"]["curve"].get<bool>());
  EXPECT_GE(rows.back()["auth"]["denied"].get<uint64_t>(), 1u);
}

// A rogue client floods the parameter server during a one-learner run with
// garbage, truncated, oversized, wrong-version, wrong-run and unexpected
// messages, and (registered) pushes with a NaN gradient, from the future,
// of the wrong size and replayed sequence numbers. The run's parameters end
// bit-identical to an undisturbed run's, and every kind is counted.
class Rogue : public testing::RawDealer {
 public:
  using RawDealer::RawDealer;
  std::string Header(wire::Kind kind, const std::string& run_id,
                     uint32_t version = proto::kProtocolVersion) {
    return proto::MakeHeader(kind, run_id, ++seq_, version).SerializeAsString();
  }
  // Registers as an A3C learner; returns the run id from WELCOME.
  std::string Register() {
    wire::Hello hello;
    hello.set_worker_name("rogue");
    hello.set_algorithm(wire::ALGO_A3C);
    Raw({Header(wire::HELLO, ""), hello.SerializeAsString()});
    for (int tries = 0; tries < 200; ++tries) {
      zmq::message_t header, body;
      if (!socket_.recv(header, zmq::recv_flags::dontwait)) {
        std::this_thread::sleep_for(10ms);
        continue;
      }
      (void)socket_.recv(body, zmq::recv_flags::dontwait);
      wire::Header h;
      wire::Welcome w;
      if (h.ParseFromArray(header.data(), static_cast<int>(header.size())) &&
          h.kind() == wire::WELCOME && w.ParseFromArray(body.data(), static_cast<int>(body.size())))
        return w.run_id();
    }
    return "";
  }

 private:
  uint64_t seq_ = 0;
};

TEST(A3cCluster, AFloodOfHostileMessagesChangesNothingAndIsCountedByKind) {
  const uint64_t total = 40000;
  const auto reference = Final(Train("flood-reference", total, 0));
  Cluster c("flood", total);
  ASSERT_FALSE(c.endpoint.empty());
  auto learner = c.Learner("learner");
  for (int k = 0; k < 500 && c.Log().find("joined as learner 0") == std::string::npos; ++k) {
    std::this_thread::sleep_for(10ms);
  }
  Rogue rogue(c.endpoint);
  const std::string run_id = rogue.Register();  // after the learner: it is learner 1
  ASSERT_FALSE(run_id.empty()) << c.Log();
  config::A3cConfig config;
  config.hidden = {64, 64};
  const int n = common::ActorCritic(config::A3cShape(config)).num_params();
  auto push = [&](uint64_t seq, uint64_t version, float g0, int size) {
    wire::A3cPush p;
    p.set_push_seq(seq);
    p.set_version(version);
    for (int k = 0; k < size; ++k) p.add_gradient(k == 0 ? g0 : 0.0f);
    p.set_steps(4);
    common::ObsStats s(24);
    s.count = 4;
    proto::ToWire(s, p.mutable_obs_stats());
    return p.SerializeAsString();
  };
  const int rounds = 50;
  for (int r = 0; r < rounds; ++r) {
    rogue.Raw({"\x01\x02garbage", "body"});                                      // garbage
    rogue.Raw({"one frame only"});                                               // truncated
    rogue.Raw({std::string(4096, 'x'), "body"});                                 // oversized
    rogue.Raw({rogue.Header(wire::A3C_PULL, run_id, 99), ""});                   // wrong_version
    rogue.Raw({rogue.Header(wire::A3C_PULL, "another-run"), ""});                // wrong_run
    rogue.Raw({rogue.Header(wire::WORK_REQUEST, run_id), ""});                   // unexpected
    rogue.Raw({rogue.Header(wire::A3C_PUSH, run_id), push(1, 0, NAN, n)});       // invalid: NaN
    rogue.Raw({rogue.Header(wire::A3C_PUSH, run_id), push(2, 1u << 30, 0, n)});  // future
    rogue.Raw({rogue.Header(wire::A3C_PUSH, run_id), push(3, 0, 0, 7)});         // invalid: size
    rogue.Raw({rogue.Header(wire::A3C_PUSH, run_id), push(0, 0, 1e-3f, n)});     // duplicate
  }
  ASSERT_EQ(c.server->Wait(120s), 0) << c.Log();
  const auto f = Final(c.dir);
  EXPECT_EQ(ParamBytes(f), ParamBytes(reference));
  EXPECT_EQ(f.message.env_steps(), reference.message.env_steps());
  const auto rows = Rows(c.dir, "progress");
  ASSERT_FALSE(rows.empty());
  const auto& rej = rows.back()["rejected"];
  for (const char* kind : {"garbage", "truncated", "oversized", "wrong_version", "wrong_run",
                           "unexpected", "duplicate"}) {
    EXPECT_GE(rej[kind].get<uint64_t>(), static_cast<uint64_t>(rounds)) << kind;
  }
  EXPECT_GE(rej["invalid"].get<uint64_t>(), 3u * rounds);
  EXPECT_GE(f.message.pushes_duplicate(), static_cast<uint64_t>(rounds));
}

TEST(A3cCluster, AnEsWorkerIsRefusedWithWhatToDo) {
  Cluster c("refused", 1000000);
  ASSERT_FALSE(c.endpoint.empty());
  Process es({"worker", "--connect", c.endpoint, "--name", "es"}, c.dir + "/es.log");
  EXPECT_EQ(es.Wait(30s), 2);
  EXPECT_NE(testing::ReadFile(c.dir + "/es.log").find("--algo a3c"), std::string::npos);
  c.server->Signal(SIGTERM);
  EXPECT_EQ(c.server->Wait(30s), 0);
}

}  // namespace
}  // namespace strider

namespace strider {
namespace {

const std::string kA3cWalker = std::string(STRIDER_SOURCE_DIR) + "/policies/a3c_bipedal_walker.pb";

// --init-from: the run starts from the checkpoint's parameters and
// observation statistics (the initial checkpoint holds them exactly), on the
// run's own terrain (hardcore here); another network is refused by name.
TEST(A3cCluster, WarmStartBeginsFromTheCheckpointsPolicy) {
  const std::string dir = FreshDir("a3c-warm");
  Process p(With({"train", "--workers", "1", "--quiet", "--hardcore", "--out", dir, "--init-from",
                  kA3cWalker},
                 RunFlags(2000, 0)),
            dir + "/log");
  ASSERT_EQ(p.Wait(120s), 0) << testing::ReadFile(dir + "/log");
  auto start = run::LoadA3cCheckpoint(dir + "/checkpoints/steps-0000000000.pb");
  ASSERT_TRUE(start.ok()) << start.status().message();
  const auto from = Final(kA3cWalker);
  EXPECT_EQ(ParamBytes(*start), ParamBytes(from));
  EXPECT_EQ(start->message.obs_totals().SerializeAsString(),
            from.message.obs_totals().SerializeAsString());
  EXPECT_TRUE(start->config.hardcore);
  EXPECT_NE(ParamBytes(Final(dir)), ParamBytes(from));  // and it trained on from there

  const std::string other = FreshDir("a3c-warm-other");
  std::ofstream(other + "/small.toml") << "hidden = [32]\n";
  Process q({"train", "--algo", "a3c", "--workers", "1", "--quiet", "--config",
             other + "/small.toml", "--out", other, "--init-from", kA3cWalker},
            other + "/log");
  EXPECT_NE(q.Wait(60s), 0);
  EXPECT_NE(
      testing::ReadFile(other + "/log").find("warm-start from a run with the same model keys"),
      std::string::npos)
      << testing::ReadFile(other + "/log");
}

// --init-from an ES checkpoint (the committed normal walker, a 40-40 MLP):
// the mean network starts as the ES policy, float for float, with log_std
// and the value network the run's own; with value_warmup_steps covering the
// whole run only the value network moves, without it the policy does too. An
// ES policy of another network is refused, naming both.
TEST(A3cCluster, WarmStartFromAnEsPolicyAndAValueWarmUp) {
  const std::string es_walker = std::string(STRIDER_SOURCE_DIR) + "/policies/es_bipedal_walker.pb";
  auto es = run::LoadCheckpoint(es_walker);
  ASSERT_TRUE(es.ok()) << es.status().message();
  const std::string es_params = testing::EsParams(es_walker);
  auto train = [&](const std::string& name, const std::string& toml) {
    const std::string dir = FreshDir(name);
    std::ofstream(dir + "/es.toml") << "hidden = [40, 40]\n" << toml;
    Process p(With({"train", "--workers", "1", "--quiet", "--config", dir + "/es.toml", "--out",
                    dir, "--init-from", es_walker},
                   RunFlags(2000, 0)),
              dir + "/log");
    EXPECT_EQ(p.Wait(120s), 0) << testing::ReadFile(dir + "/log");
    return dir;
  };
  auto policy_part = [&](const run::A3cCheckpointData& c) {
    return ParamBytes(c).substr(0, es_params.size());
  };
  auto rest = [&](const run::A3cCheckpointData& c) {
    return ParamBytes(c).substr(es_params.size());
  };
  const std::string held = train("a3c-es-warm-held", "value_warmup_steps = 2000\n");
  auto start = run::LoadA3cCheckpoint(held + "/checkpoints/steps-0000000000.pb");
  ASSERT_TRUE(start.ok()) << start.status().message();
  EXPECT_EQ(policy_part(*start), es_params);
  EXPECT_EQ(start->message.obs_totals().SerializeAsString(), es->obs_totals().SerializeAsString());
  const auto end = Final(held);
  EXPECT_EQ(end.config.value_warmup_steps, 2000u);
  EXPECT_EQ(policy_part(end), es_params) << "the warm-up moved the policy";
  EXPECT_NE(rest(end), rest(*start)) << "the warm-up did not train the value network";

  const std::string free = train("a3c-es-warm-free", "");
  EXPECT_NE(policy_part(Final(free)), es_params);

  const std::string other = FreshDir("a3c-es-warm-other");
  Process q({"train", "--algo", "a3c", "--workers", "1", "--quiet", "--out", other, "--init-from",
             std::string(STRIDER_SOURCE_DIR) +
                 "/docs/results/runs/es_hardcore_robust/checkpoints/best.pb"},
            other + "/log");
  EXPECT_NE(q.Wait(60s), 0);
  const std::string log = testing::ReadFile(other + "/log");
  EXPECT_NE(log.find("its ES policy is mixture of lstm 32"), std::string::npos) << log;
  EXPECT_NE(log.find("this run's mean network mlp, history 1, hidden [64, 64]"), std::string::npos)
      << log;
}

// `strider evaluate PATH --seeds A:A+1 --jsonl`'s return, for one seed.
double EvaluateOnSeed(const std::string& path, uint64_t seed, const std::string& log) {
  Process p({"evaluate", path, "--seeds", std::to_string(seed) + ":" + std::to_string(seed + 1),
             "--jsonl", "--threads", "1"},
            log);
  EXPECT_EQ(p.Wait(120s), 0) << testing::ReadFile(log);
  const std::string out = testing::ReadFile(log);
  const size_t at = out.find("{\"");
  if (at == std::string::npos) return -1e9;
  const auto j = nlohmann::json::parse(out.substr(at, out.find('\n', at) - at), nullptr, false);
  EXPECT_TRUE(j.is_object()) << out;
  EXPECT_EQ(j.value("seed", uint64_t{0}), seed) << out;
  return j.is_object() ? j.value("ret", -1e9) : -1e9;
}

// --init-from the committed hardcore walker, an ES mixture (two LSTM 32
// experts, [40, 40] heads, a gate of 16), into an A3C mixture run of the same
// keys: its mean network starts as the ES policy float for float, the run's
// evaluation of the initial parameters (the first validation seed) is the
// return `strider evaluate` gives the ES checkpoint there, bit for bit, and
// so is the run's initial checkpoint's; after the value warm-up the policy
// trains. Its checkpoint is a policy inspect names and render runs.
TEST(A3cCluster, WarmStartAMixtureFromTheCommittedEsMixture) {
  const std::string es_walker =
      std::string(STRIDER_SOURCE_DIR) + "/docs/results/runs/es_hardcore_robust/checkpoints/best.pb";
  auto es = run::LoadCheckpoint(es_walker);
  ASSERT_TRUE(es.ok()) << es.status().message();
  const std::string es_params = testing::EsParams(es_walker);
  const std::string dir = FreshDir("a3c-es-mixture");
  std::ofstream(dir + "/mixture.toml")
      << "hardcore = true\npolicy = \"mixture\"\nlstm_size = 32\nhidden = [40, 40]\n"
         "gate_hidden = 16\ninitial_log_std = -1.6\nvalue_warmup_steps = 1000\n";
  Process p(With({"train", "--workers", "1", "--quiet", "--config", dir + "/mixture.toml", "--out",
                  dir, "--init-from", es_walker},
                 RunFlags(2000, 2000)),
            dir + "/log");
  ASSERT_EQ(p.Wait(180s), 0) << testing::ReadFile(dir + "/log");
  const std::string first = dir + "/checkpoints/steps-0000000000.pb";
  auto start = run::LoadA3cCheckpoint(first);
  ASSERT_TRUE(start.ok()) << start.status().message();
  EXPECT_EQ(start->config.policy, common::PolicyKind::kMixture);
  EXPECT_EQ(ParamBytes(*start).substr(0, es_params.size()), es_params);
  EXPECT_EQ(start->message.obs_totals().SerializeAsString(), es->obs_totals().SerializeAsString());
  EXPECT_NE(ParamBytes(Final(dir)).substr(0, es_params.size()), es_params)
      << "the policy did not train after the warm-up";

  const auto evals = Rows(dir, "eval");
  ASSERT_GE(evals.size(), 1u);
  EXPECT_EQ(evals[0].value("env_steps_total", uint64_t{1}), 0u);
  const uint64_t seed = common::ValidationEnvSeed(0);
  const double es_return = EvaluateOnSeed(es_walker, seed, dir + "/eval-es.log");
  EXPECT_EQ(evals[0].value("eval_return", -1e9), es_return);
  EXPECT_EQ(EvaluateOnSeed(first, seed, dir + "/eval-a3c.log"), es_return);
  std::printf("validation seed %llu: the ES walker %.6f, the A3C run's initial evaluation %.6f\n",
              static_cast<unsigned long long>(seed), es_return,
              evals[0].value("eval_return", -1e9));

  Process inspect({"inspect", dir}, dir + "/inspect.log");
  EXPECT_EQ(inspect.Wait(30s), 0) << testing::ReadFile(dir + "/inspect.log");
  EXPECT_NE(testing::ReadFile(dir + "/inspect.log")
                .find("policy mixture of lstm 32, gate 16, history 1, hidden [40, 40]"),
            std::string::npos)
      << testing::ReadFile(dir + "/inspect.log");
  Process render({"render", dir, "--max-steps", "20", "--every", "10", "--scale", "0.2", "--out",
                  dir + "/episode.gif"},
                 dir + "/render.log");
  EXPECT_EQ(render.Wait(60s), 0) << testing::ReadFile(dir + "/render.log");
  EXPECT_TRUE(std::filesystem::exists(dir + "/episode.gif"));
}

}  // namespace
}  // namespace strider
