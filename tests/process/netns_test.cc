// Several hosts on one machine: a coordinator and three workers, each in its
// own network namespace with its own address on a bridge (itself in a
// namespace of its own, so nothing is added to the host's interfaces or
// routes), talking CURVE over real TCP. One worker's link is cut for longer
// than its lease and healed: its units are redone by the others, it rejoins,
// and the final parameters are bit-identical to an undisturbed run.
//
// Needs root and iproute2; otherwise the test is SKIPPED with the reason.
// Everything it makes is named strider-t<pid>-* and removed when it ends,
// also when it fails; leftovers of a killed run are removed by the next one.
#include <dirent.h>
#include <signal.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/es_params.h"
#include "tests/support/process.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using namespace testing;  // tests/support/process.h and the other helpers

std::string IpBinary() {
  for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"}) {
    if (::access(p, X_OK) == 0) return p;
  }
  return "";
}

// Runs a command line, its output appended to `log`; true if it succeeded.
bool Sh(const std::string& cmd, const std::string& log) {
  std::ofstream(log, std::ios::app) << "$ " << cmd << "\n";
  return std::system((cmd + " >>" + log + " 2>&1").c_str()) == 0;
}

// Namespaces named PREFIX-NODE around a bridge in PREFIX-br; each node's
// eth0 is one end of a veth pair whose other end, p-NODE, is a bridge port.
class Lab {
 public:
  // Empty if this machine can make network namespaces; else why not.
  static std::string Unavailable(const std::string& log) {
    if (::geteuid() != 0) return "needs root to make network namespaces";
    if (IpBinary().empty()) return "no `ip` (iproute2) in /usr/sbin, /sbin, /usr/bin or /bin";
    const std::string probe = "strider-t" + std::to_string(::getpid()) + "-probe";
    if (!Sh(IpBinary() + " netns add " + probe, log)) {
      return "`ip netns add` failed: " + ReadFile(log);
    }
    Sh(IpBinary() + " netns del " + probe, log);
    return "";
  }
  // Namespaces of earlier runs whose test process is gone (killed before it
  // could clean up), and the processes still inside them.
  static void RemoveLeftovers(const std::string& log) {
    DIR* d = ::opendir("/run/netns");
    if (d == nullptr) return;
    std::vector<std::string> stale;
    while (dirent* e = ::readdir(d)) {
      const std::string name = e->d_name;
      if (name.rfind("strider-t", 0) != 0) continue;
      const long pid = std::strtol(name.c_str() + 9, nullptr, 10);
      if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
        stale.push_back(name);
      }
    }
    ::closedir(d);
    for (const auto& n : stale) {
      Sh("for p in $(" + IpBinary() + " netns pids " + n + "); do kill -9 $p; done", log);
      Sh(IpBinary() + " netns del " + n, log);
    }
  }

  Lab(std::string prefix, std::string log) : prefix_(std::move(prefix)), log_(std::move(log)) {
    ok_ = Add(prefix_ + "-br") && Ip("-n " + prefix_ + "-br link add br0 type bridge") &&
          Ip("-n " + prefix_ + "-br link set br0 up");
  }
  ~Lab() {
    for (auto it = made_.rbegin(); it != made_.rend(); ++it) Ip("netns del " + *it);
  }
  bool ok() const { return ok_; }

  // A host: namespace PREFIX-node with eth0 at address/24 on the bridge.
  bool AddNode(const std::string& node, const std::string& address) {
    const std::string ns = prefix_ + "-" + node, br = "-n " + prefix_ + "-br ";
    return ok_ && Add(ns) &&
           Ip(br + "link add p-" + node + " type veth peer name eth0 netns " + ns) &&
           Ip(br + "link set p-" + node + " master br0") && Ip(br + "link set p-" + node + " up") &&
           Ip("-n " + ns + " addr add " + address + "/24 dev eth0") &&
           Ip("-n " + ns + " link set eth0 up") && Ip("-n " + ns + " link set lo up");
  }
  // Sets the node's bridge port down (its packets go nowhere) or up.
  bool SetLink(const std::string& node, bool up) {
    return Ip("-n " + prefix_ + "-br link set p-" + node + (up ? " up" : " down"));
  }
  // The prefix that runs a program inside the node's namespace.
  std::vector<std::string> In(const std::string& node) const {
    return {IpBinary(), "netns", "exec", prefix_ + "-" + node};
  }

 private:
  bool Ip(const std::string& args) { return Sh(IpBinary() + " " + args, log_); }
  bool Add(const std::string& ns) {
    if (!Ip("netns add " + ns)) return false;
    made_.push_back(ns);
    return true;
  }
  std::string prefix_, log_;
  std::vector<std::string> made_;
  bool ok_ = false;
};

// From the committed walking policy, so that episodes run long (~0.5 s a
// generation on 2 cores) and the run outlasts the cut and the rejoin.
const std::vector<std::string> kRun = {
    "--seed",        "9",
    "--generations", "16",
    "--init-from",   STRIDER_SOURCE_DIR "/policies/es_bipedal_walker.pb",
    "--population",  "16",
    "--eval-every",  "0",
    "--quiet"};
constexpr auto kCut = 4s;  // longer than the lease (1.5 s) and 3 heartbeats (0.75 s)

TEST(Netns, CutWorkerIsReplacedRejoinsAndTheRunIsBitIdentical) {
  const std::string dir = FreshDir("netns");
  const std::string ip_log = dir + "/ip.log";
  if (const std::string why = Lab::Unavailable(ip_log); !why.empty()) GTEST_SKIP() << why;
  Lab::RemoveLeftovers(ip_log);
  std::ofstream(dir + "/fast.toml") << "heartbeat_ms = 250\nlease_ms = 1500\n";
  const std::vector<std::string> run = With(kRun, {"--config", dir + "/fast.toml"});

  // The undisturbed run, on loopback.
  Process reference(With({"train", "--workers", "2", "--out", dir + "/reference"}, run),
                    dir + "/reference.log");
  ASSERT_EQ(reference.Wait(180s), 0) << ReadFile(dir + "/reference.log");

  const std::string k = dir + "/keys/";
  std::filesystem::create_directories(k + "allowed");
  for (const std::string name : {"server", "allowed/w1", "allowed/w2", "allowed/w3"}) {
    Process p({"keygen", "--out", k + name}, dir + "/keygen.log");
    ASSERT_EQ(p.Wait(10s), 0) << ReadFile(dir + "/keygen.log");
  }

  Lab lab("strider-t" + std::to_string(::getpid()), ip_log);
  ASSERT_TRUE(lab.ok()) << ReadFile(ip_log);
  ASSERT_TRUE(lab.AddNode("c", "10.213.7.1")) << ReadFile(ip_log);
  for (int w = 1; w <= 3; ++w) {
    ASSERT_TRUE(lab.AddNode("w" + std::to_string(w), "10.213.7." + std::to_string(10 + w)))
        << ReadFile(ip_log);
  }
  const std::string run_dir = dir + "/run", log = dir + "/coordinator.log";
  const std::string endpoint = "tcp://10.213.7.1:5555";
  Process coordinator(With({"coordinator", "--bind", endpoint, "--out", run_dir, "--curve-secret",
                            k + "server.key", "--curve-allow", k + "allowed"},
                           run),
                      log, lab.In("c"));
  ASSERT_EQ(testing::WaitForFile(run_dir + "/endpoint", 10s), endpoint) << ReadFile(log);
  std::vector<std::unique_ptr<Process>> workers;
  auto start_worker = [&](const std::string& w) {
    workers.push_back(std::make_unique<Process>(
        std::vector<std::string>{"worker", "--connect", endpoint, "--name", w, "--curve-secret",
                                 k + "allowed/" + w + ".key", "--curve-server-key",
                                 k + "server.pub", "--give-up-after-ms", "60000"},
        dir + "/" + w + ".log", lab.In(w)));
  };
  // w3 first and alone, so that it surely holds units of generation 0 when
  // its link is cut (it keeps two in flight, and a unit takes ~0.3 s).
  start_worker("w3");
  ASSERT_GE(WaitFor(log, "worker w3 joined", 1, 30s), 0) << ReadFile(log);
  // Its WELCOME handled (it asks for units right then), and time for them to
  // arrive: on a quiet machine 100 ms after the join was sometimes too soon.
  ASSERT_GE(WaitFor(dir + "/w3.log", "joined run", 1, 30s), 0) << ReadFile(dir + "/w3.log");
  std::this_thread::sleep_for(150ms);
  ASSERT_TRUE(lab.SetLink("w3", false)) << ReadFile(ip_log);
  const auto cut = Clock::now();
  // The others start once w3 is presumed dead: started at once, they took
  // w3's units as backup copies at the generation's tail and finished them
  // before the coordinator noticed (a quiet machine), leaving none to redo.
  const double presumed_dead = WaitFor(log, "worker w3 is silent", 1, kCut);
  start_worker("w1");
  start_worker("w2");
  std::this_thread::sleep_until(cut + kCut);
  ASSERT_TRUE(lab.SetLink("w3", true)) << ReadFile(ip_log);
  const double rejoined = WaitFor(log, "worker w3 joined", 2, 30s);
  ASSERT_EQ(coordinator.Wait(180s), 0) << ReadFile(log);
  for (auto& w : workers) EXPECT_EQ(w->Wait(20s), 0);

  std::printf("link cut -> w3 presumed dead %.2f s; link healed -> w3 rejoined %.2f s\n",
              presumed_dead, rejoined);
  RecordProperty("cut_to_presumed_dead_ms", static_cast<int>(presumed_dead * 1000));
  RecordProperty("heal_to_rejoin_ms", static_cast<int>(rejoined * 1000));
  EXPECT_GE(presumed_dead, 0) << ReadFile(log);
  EXPECT_GE(rejoined, 0) << ReadFile(log);
  EXPECT_EQ(testing::EsParams(run_dir), testing::EsParams(dir + "/reference"));

  // The cut worker's units were redone elsewhere; the run went on with two
  // workers, then three again.
  const std::string text = ReadFile(log);
  const size_t dead = text.find("worker w3 is silent");
  ASSERT_NE(dead, std::string::npos) << text;
  int released = 0;
  ASSERT_EQ(std::sscanf(text.c_str() + text.find("presumed dead, ", dead), "presumed dead, %d",
                        &released),
            1);
  EXPECT_GE(released, 1) << text;
  int reassigned = 0, rows_with_two = 0, rows_with_three_after = 0;
  std::istringstream rows(ReadFile(run_dir + "/metrics.jsonl"));
  for (std::string line; std::getline(rows, line);) {
    const auto row = nlohmann::json::parse(line);
    reassigned += row["units_reassigned"].get<int>();
    const int n = row["workers"].get<int>();
    if (n == 2) ++rows_with_two;
    if (n == 3 && rows_with_two > 0) ++rows_with_three_after;
    EXPECT_TRUE(row["auth"]["curve"].get<bool>());
  }
  EXPECT_GT(reassigned, 0);
  EXPECT_GT(rows_with_two, 0);
  EXPECT_GT(rows_with_three_after, 0);
  EXPECT_EQ(testing::Count(ReadFile(log), "worker w1 joined"), 1u);  // the others never lost theirs
  EXPECT_EQ(testing::Count(ReadFile(log), "worker w2 joined"), 1u);
}

}  // namespace
}  // namespace strider
