// CURVE end to end, with real processes over real sockets: key files made by
// `strider keygen` round-trip and malformed ones are refused with errors that
// say what to do; a coordinator refuses a non-loopback bind without CURVE;
// with CURVE, allowed workers train to the end (bit-identical to a plain
// run) while clients with an unknown key, without CURVE, or with the wrong
// server key get nothing, cannot submit results, and are counted.
#include <sys/stat.h>

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include "app/exit_codes.h"
#include "proto/curve_keys.h"
#include "proto/security.h"
#include "proto/transport.h"
#include "tests/support/es_params.h"
#include "tests/support/process.h"
#include "tests/support/status_matchers.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // tests/support/process.h and the other helpers

const std::vector<std::string> kRun = {"--seed",       "5",  "--generations", "4",
                                       "--population", "16", "--eval-every",  "0"};

// Runs `strider args...` to the end; returns its exit code, output in *out.
int Strider(const std::vector<std::string>& args, const std::string& dir, std::string* out) {
  const std::string log = dir + "/run-" + std::to_string(std::rand()) + ".log";
  Process p(args, log);
  const int rc = p.Wait(60s);
  *out = ReadFile(log);
  return rc;
}

void Keygen(const std::string& prefix) {
  std::string out;
  ASSERT_EQ(Strider({"keygen", "--out", prefix}, std::filesystem::path(prefix).parent_path(), &out),
            0)
      << out;
}

void WriteFile(const std::string& path, const std::string& text, mode_t mode = 0600) {
  std::ofstream(path) << text;
  ::chmod(path.c_str(), mode);
}

TEST(CurveKeys, KeygenFilesRoundTrip) {
  const std::string dir = FreshDir("curve-keygen");
  Keygen(dir + "/a");
  struct stat st {};
  ASSERT_EQ(::stat((dir + "/a.key").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  auto pair = proto::LoadCurveKeyPair(dir + "/a.key");
  ASSERT_TRUE(pair.ok()) << pair.status().message();
  auto pub = proto::LoadCurvePublicKey(dir + "/a.pub");
  ASSERT_TRUE(pub.ok()) << pub.status().message();
  EXPECT_EQ(*pub, pair->public_key);
  EXPECT_EQ(*proto::PublicKeyOf(pair->secret_key), pair->public_key);
  // A second pair differs; a folder of .pub files is an allowlist of both.
  Keygen(dir + "/b");
  auto allowed = proto::LoadCurveAllowlist(dir);
  ASSERT_TRUE(allowed.ok()) << allowed.status().message();
  ASSERT_EQ(allowed->size(), 2u);
  EXPECT_NE((*allowed)[0], (*allowed)[1]);
  // A file listing both, with comments, is the same allowlist.
  WriteFile(dir + "/list.txt", "# workers\n" + (*allowed)[0] + "  # one\n\n" + (*allowed)[1] + "\n",
            0644);
  auto listed = proto::LoadCurveAllowlist(dir + "/list.txt");
  ASSERT_TRUE(listed.ok()) << listed.status().message();
  EXPECT_EQ(*listed, *allowed);
  // keygen never overwrites keys: an --out that names keys already there is
  // bad input.
  std::string out;
  EXPECT_EQ(Strider({"keygen", "--out", dir + "/a"}, dir, &out), app::kExitBadInput);
  EXPECT_NE(out.find("exists"), std::string::npos) << out;
  EXPECT_EQ(*proto::LoadCurveKeyPair(dir + "/a.key"), *pair);
}

// The error of loading `text` as a key pair file.
std::string KeyPairError(const std::string& dir, const std::string& text, mode_t mode = 0600) {
  WriteFile(dir + "/bad.key", text, mode);
  auto k = proto::LoadCurveKeyPair(dir + "/bad.key");
  return k.ok() ? "loaded" : k.status().message();
}

std::string AllowlistError(const std::string& path) {
  auto k = proto::LoadCurveAllowlist(path);
  return k.ok() ? "loaded" : k.status().message();
}

TEST(CurveKeys, MalformedKeyFilesGiveClearErrors) {
  const std::string dir = FreshDir("curve-malformed");
  const proto::CurveKeyPair good = *proto::GenerateCurveKeyPair();
  const proto::CurveKeyPair other = *proto::GenerateCurveKeyPair();
  auto has = [](const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
  };
  std::string e = KeyPairError(dir, "secret-key = " + good.secret_key.substr(1) + "\n");
  EXPECT_TRUE(has(e, "bad.key line 1") && has(e, "40 Z85 characters, this is 39")) << e;
  EXPECT_TRUE(has(e, "strider keygen")) << e;
  e = KeyPairError(dir, "secret-key = " + good.secret_key.substr(1) + "\"\n");
  EXPECT_TRUE(has(e, "not in the Z85 alphabet")) << e;
  e = KeyPairError(dir, "public-key = " + other.public_key + "\nsecret-key = " + good.secret_key);
  EXPECT_TRUE(has(e, "does not belong")) << e;
  e = KeyPairError(dir, proto::KeyPairFileText(good), 0644);
  EXPECT_TRUE(has(e, "chmod 600")) << e;
  e = KeyPairError(dir, "public-key = " + good.public_key + "\n");
  EXPECT_TRUE(has(e, "no secret-key")) << e;
  e = KeyPairError(dir, "password = x\n");
  EXPECT_TRUE(has(e, "unknown name")) << e;
  e = KeyPairError(dir, std::string(5000, 'A'));
  EXPECT_TRUE(has(e, "over the limit")) << e;
  e = KeyPairError(dir, std::string("secret-key = \0", 14));
  EXPECT_TRUE(has(e, "NUL")) << e;
  EXPECT_EQ(KeyPairError(dir, proto::KeyPairFileText(good)), "loaded");
  e = proto::LoadCurveKeyPair(dir + "/missing.key").status().message();
  EXPECT_TRUE(has(e, "missing.key") && has(e, "No such file")) << e;

  WriteFile(dir + "/pair.txt", proto::KeyPairFileText(good));
  e = AllowlistError(dir + "/pair.txt");
  EXPECT_TRUE(has(e, "never copy a secret key")) << e;
  WriteFile(dir + "/empty.txt", "# nobody\n");
  EXPECT_TRUE(has(AllowlistError(dir + "/empty.txt"), "lists no public key"));
  WriteFile(dir + "/two.txt", good.public_key + " " + other.public_key + "\n");
  EXPECT_TRUE(has(AllowlistError(dir + "/two.txt"), "one key per line"));
  std::filesystem::create_directories(dir + "/nopubs");
  EXPECT_TRUE(has(AllowlistError(dir + "/nopubs"), "holds no .pub file"));
  std::filesystem::create_directories(dir + "/badpubs");
  WriteFile(dir + "/badpubs/w.pub", "not-a-key\n");
  e = AllowlistError(dir + "/badpubs");
  EXPECT_TRUE(has(e, "w.pub line 1")) << e;

  // The programs stop at once with the same messages: exit code 2 for flags
  // that do not go together, 1 for a key file that does not parse (a damaged
  // file, docs/usage.md "Exit codes").
  std::string out;
  EXPECT_EQ(Strider({"worker", "--curve-secret", dir + "/bad.key"}, dir, &out), 2);
  EXPECT_TRUE(has(out, "needs both --curve-secret")) << out;
  EXPECT_EQ(Strider({"worker", "--curve-secret", dir + "/pair.txt", "--curve-server-key",
                     dir + "/two.txt"},
                    dir, &out),
            1);
  EXPECT_TRUE(has(out, "--curve-server-key") && has(out, "one key per line")) << out;
  WriteFile(dir + "/open.key", proto::KeyPairFileText(good), 0644);
  EXPECT_EQ(Strider({"coordinator", "--curve-secret", dir + "/open.key", "--curve-allow",
                     dir + "/nopubs", "--out", dir + "/run"},
                    dir, &out),
            2);
  EXPECT_TRUE(has(out, "chmod 600")) << out;
}

TEST(CurveBind, LoopbackEndpoints) {
  for (const char* e : {"tcp://127.0.0.1:5555", "tcp://127.3.2.1:*", "tcp://[::1]:5555",
                        "tcp://localhost:5555", "tcp://lo:5555", "ipc:///tmp/x", "inproc://x"}) {
    auto lo = proto::IsLoopbackEndpoint(e);
    ASSERT_TRUE(lo.ok()) << e;
    EXPECT_TRUE(*lo) << e;
  }
  for (const char* e :
       {"tcp://0.0.0.0:5555", "tcp://*:5555", "tcp://10.213.0.1:5555", "tcp://[::]:5555",
        "tcp://192.168.1.1:*", "tcp://no-such-host.invalid:1", "udp://127.0.0.1:5555"}) {
    auto lo = proto::IsLoopbackEndpoint(e);
    ASSERT_TRUE(lo.ok()) << e;
    EXPECT_FALSE(*lo) << e;
  }
  EXPECT_FALSE(proto::IsLoopbackEndpoint("127.0.0.1:5555").ok());
  EXPECT_FALSE(proto::IsLoopbackEndpoint("tcp://127.0.0.1").ok());
  EXPECT_OK(proto::CheckBindSecurity("tcp://0.0.0.0:1", true, false));
  EXPECT_OK(proto::CheckBindSecurity("tcp://0.0.0.0:1", false, true));
}

TEST(CurveBind, CoordinatorRefusesANonLoopbackBindWithoutCurve) {
  const std::string dir = FreshDir("curve-bind");
  for (const std::string bind : {"tcp://0.0.0.0:*", "tcp://*:*"}) {
    std::string out;
    EXPECT_EQ(
        Strider(With({"coordinator", "--bind", bind, "--out", dir + "/run"}, kRun), dir, &out), 2);
    EXPECT_NE(out.find("refusing to bind " + bind + " without CURVE"), std::string::npos) << out;
    EXPECT_NE(out.find("strider keygen --out server"), std::string::npos) << out;
    EXPECT_NE(out.find("--curve-allow"), std::string::npos) << out;
    EXPECT_NE(out.find("--insecure"), std::string::npos) << out;
    EXPECT_EQ(Strider(With({"train", "--bind", bind, "--out", dir + "/train"}, kRun), dir, &out),
              2);
    EXPECT_NE(out.find("--insecure"), std::string::npos) << out;
  }
  // With --insecure it binds (and serves until stopped).
  Process p(With({"coordinator", "--bind", "tcp://0.0.0.0:*", "--insecure", "--quiet", "--out",
                  dir + "/insecure"},
                 kRun),
            dir + "/insecure.log");
  const std::string endpoint = testing::WaitForFile(dir + "/insecure/endpoint", 10s);
  EXPECT_NE(endpoint.find("tcp://0.0.0.0:"), std::string::npos) << ReadFile(dir + "/insecure.log");
  p.Signal(SIGTERM);
  EXPECT_EQ(p.Wait(10s), 0);
}

TEST(CurveBind, TrainWithInsecureBindsAnyAddressAndItsLocalWorkersJoin) {
  const std::string dir = FreshDir("curve-bind-train");
  for (const std::string algo : {"es", "a3c"}) {
    const std::string run = dir + "/" + algo, log = run + ".log";
    Process p({"train", "--algo", algo, "--bind", "tcp://0.0.0.0:*", "--insecure", "--workers", "1",
               "--quiet", "--out", run},
              log);
    const std::string endpoint = testing::WaitForFile(run + "/endpoint", 20s);
    EXPECT_NE(endpoint.find("tcp://0.0.0.0:"), std::string::npos) << algo << ": " << ReadFile(log);
    const auto end = std::chrono::steady_clock::now() + 30s;
    while (ReadFile(log).find(" joined") == std::string::npos &&
           std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(20ms);
    }
    EXPECT_NE(ReadFile(log).find(" joined"), std::string::npos) << algo << ": " << ReadFile(log);
    p.Signal(SIGTERM);
    EXPECT_EQ(p.Wait(30s), 0) << algo << ": " << ReadFile(log);
  }
}

// A DEALER on a real socket that tries to register and submit a result, and
// counts whatever comes back.
class Stranger {
 public:
  Stranger(const std::string& endpoint, const proto::CurveClientKeys* keys)
      : socket_(context_, zmq::socket_type::dealer) {
    socket_.set(zmq::sockopt::linger, 0);
    if (keys != nullptr) proto::ApplyCurveClient(socket_, *keys);
    socket_.connect(endpoint);
  }
  // Sends HELLO, WORK_REQUEST and a UNIT_RESULT; returns messages received.
  int Try(std::chrono::milliseconds duration) {
    wire::Hello hello;
    hello.set_worker_name("stranger");
    Send(wire::HELLO, hello);
    Send(wire::WORK_REQUEST, wire::WorkRequest{});
    wire::UnitResult r;
    r.set_generation(0);
    r.set_unit_id(0);
    Send(wire::UNIT_RESULT, r);
    int received = 0;
    const auto end = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < end) {
      zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
      if (!proto::PollIn(item, 20)) continue;
      proto::RawMessage m;
      while (proto::Receive(socket_, false, &m, /*split_body=*/true) != proto::RecvStatus::kNone)
        ++received;
    }
    return received;
  }

 private:
  void Send(wire::Kind kind, const google::protobuf::MessageLite& body) {
    wire::Header h;
    h.set_protocol_version(proto::kProtocolVersion);
    h.set_kind(kind);
    proto::Send(socket_, nullptr, h, body);
  }
  zmq::context_t context_{1};
  zmq::socket_t socket_;
};

TEST(CurveCluster, AllowedWorkersTrainWhileStrangersGetNothing) {
  const std::string dir = FreshDir("curve-cluster");
  std::string out;
  ASSERT_EQ(Strider(With({"train", "--workers", "1", "--quiet", "--out", dir + "/plain"}, kRun),
                    dir, &out),
            0)
      << out;
  std::filesystem::create_directories(dir + "/keys/allowed");
  for (const char* name : {"server", "allowed/w1", "allowed/w2", "rogue"}) {
    Keygen(dir + "/keys/" + name);
  }
  const std::string k = dir + "/keys/";
  const std::string run = dir + "/secure";
  Process coordinator(With({"coordinator", "--bind", "tcp://127.0.0.1:*", "--quiet", "--out", run,
                            "--curve-secret", k + "server.key", "--curve-allow", k + "allowed"},
                           kRun),
                      dir + "/coordinator.log");
  const std::string endpoint = testing::WaitForFile(run + "/endpoint", 10s);
  ASSERT_FALSE(endpoint.empty()) << ReadFile(dir + "/coordinator.log");

  // Real worker processes that must not get in: an unknown key, and no CURVE.
  const std::vector<std::string> give_up = {"--give-up-after-ms", "3000"};
  Process rogue(With({"worker", "--connect", endpoint, "--name", "rogue", "--curve-secret",
                      k + "rogue.key", "--curve-server-key", k + "server.pub"},
                     give_up),
                dir + "/rogue.log");
  Process plain(With({"worker", "--connect", endpoint, "--name", "plain"}, give_up),
                dir + "/plain.log");
  // In-process strangers: an unknown key; an allowed key with the wrong server key.
  const proto::CurveClientKeys unknown{*proto::LoadCurveKeyPair(k + "rogue.key"),
                                       *proto::LoadCurvePublicKey(k + "server.pub")};
  const proto::CurveClientKeys wrong_server{*proto::LoadCurveKeyPair(k + "allowed/w1.key"),
                                            *proto::LoadCurvePublicKey(k + "rogue.pub")};
  Stranger s1(endpoint, &unknown), s2(endpoint, &wrong_server), s3(endpoint, nullptr);
  EXPECT_EQ(s1.Try(1s), 0);
  EXPECT_EQ(s2.Try(200ms), 0);
  EXPECT_EQ(s3.Try(200ms), 0);

  std::vector<std::unique_ptr<Process>> workers;
  for (const char* w : {"w1", "w2"}) {
    workers.push_back(std::make_unique<Process>(
        std::vector<std::string>{"worker", "--connect", endpoint, "--name", w, "--curve-secret",
                                 k + "allowed/" + w + ".key", "--curve-server-key",
                                 k + "server.pub"},
        dir + "/" + w + ".log"));
  }
  ASSERT_EQ(coordinator.Wait(120s), 0) << ReadFile(dir + "/coordinator.log");
  EXPECT_EQ(testing::EsParams(run),
            testing::EsParams(dir + "/plain"));  // CURVE changes nothing in the result
  EXPECT_EQ(rogue.Wait(20s), 1) << ReadFile(dir + "/rogue.log");
  EXPECT_EQ(plain.Wait(20s), 1) << ReadFile(dir + "/plain.log");
  EXPECT_NE(ReadFile(dir + "/rogue.log").find("--curve-allow"), std::string::npos);
  for (auto& w : workers) EXPECT_EQ(w->Wait(20s), 0);

  const std::string log = ReadFile(dir + "/coordinator.log");
  EXPECT_NE(log.find("worker w1 joined"), std::string::npos) << log;
  EXPECT_NE(log.find("worker w2 joined"), std::string::npos) << log;
  EXPECT_EQ(log.find("worker rogue joined"), std::string::npos) << log;
  EXPECT_EQ(log.find("worker plain joined"), std::string::npos) << log;
  EXPECT_EQ(log.find("worker stranger joined"), std::string::npos) << log;
  EXPECT_NE(log.find("is not in the allowlist"), std::string::npos) << log;
  // The last metrics row: denials counted; nothing from a stranger ever reached the decoder.
  const std::string metrics = ReadFile(run + "/metrics.jsonl");
  const auto last = metrics.rfind('\n', metrics.size() - 2);
  const auto row = nlohmann::json::parse(metrics.substr(last == std::string::npos ? 0 : last + 1));
  EXPECT_TRUE(row["auth"]["curve"].get<bool>());
  EXPECT_GE(row["auth"]["allowed"].get<int>(), 2);
  EXPECT_GE(row["auth"]["denied"].get<int>(), 2) << row.dump();  // s1 and the rogue worker
  EXPECT_GE(row["auth"]["handshake_failed"].get<int>(), 3) << row.dump();
  // s3 and plain fail their handshakes too. Which side sees the mechanism mismatch first is a
  // race: when the client hangs up before its greeting reaches the coordinator, the failure
  // carries no detail and is counted as "other", not "no_curve". Either way it is counted.
  const int failed = row["auth"]["handshake_failed"].get<int>();
  EXPECT_GE(failed - row["auth"]["wrong_server_key"].get<int>(), 2) << row.dump();
  EXPECT_GE(row["auth"]["wrong_server_key"].get<int>(), 1) << row.dump();  // s2
  EXPECT_NE(log.find("without CURVE"), std::string::npos) << log;
  for (const char* kind : {"garbage", "truncated", "unexpected", "invalid", "wrong_run"}) {
    EXPECT_EQ(row["rejected"][kind].get<int>(), 0) << kind;  // stale/duplicate: the real workers
  }
}

}  // namespace
}  // namespace strider
