// /metrics (metrics/, --metrics-listen) scraped from live runs of the real
// `strider` program with a real HTTP client (a GET over a TCP socket):
// the values against the run's metrics.jsonl, the loopback-only rule, a
// worker's endpoint, the A3C server's histograms, and that every metric the
// Grafana dashboard (deploy/grafana/) queries is served.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "metrics/exporter.h"
#include "metrics/listen_address.h"
#include "tests/support/process.h"
#include "tests/support/status_matchers.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using testing::FreshDir;
using testing::Process;
using testing::ReadFile;

// GET `path` from 127.0.0.1:`port`; the body, or "" if the request failed
// or the status was not 200.
std::string HttpGet(int port, const std::string& path = "/metrics") {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return "";
  timeval tv{5, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string response;
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
    const std::string request =
        "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
    if (send(fd, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size())) {
      char buf[8192];
      for (ssize_t n; (n = recv(fd, buf, sizeof buf, 0)) > 0;) response.append(buf, n);
    }
  }
  close(fd);
  if (response.rfind("HTTP/1.1 200", 0) != 0) return "";
  const size_t body = response.find("\r\n\r\n");
  return body == std::string::npos ? "" : response.substr(body + 4);
}

// A scrape's samples: "name{labels}" (as written) -> value.
std::map<std::string, double> Samples(const std::string& text) {
  std::map<std::string, double> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const size_t space = line.rfind(' ');
    if (space == std::string::npos) continue;
    out[line.substr(0, space)] = std::strtod(line.c_str() + space + 1, nullptr);
  }
  return out;
}

// The metric names of a scrape's samples (histograms' _bucket, _sum, _count).
std::set<std::string> Names(const std::string& text) {
  std::set<std::string> out;
  for (const auto& [sample, value] : Samples(text)) out.insert(sample.substr(0, sample.find('{')));
  return out;
}

// The port of the first "metrics: ROLE serving http://127.0.0.1:PORT/metrics"
// line in `log`, waited for; 0 if none came.
int MetricsPort(const std::string& log, const std::string& role) {
  const std::regex line("metrics: " + role + " serving http://127\\.0\\.0\\.1:([0-9]+)/metrics");
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < end) {
    std::smatch m;
    const std::string text = ReadFile(log);
    if (std::regex_search(text, m, line)) return std::stoi(m[1]);
    std::this_thread::sleep_for(20ms);
  }
  return 0;
}

// Scrapes `port` until `ready` holds for the samples (30 s at most); the
// last scrape's text.
template <typename Ready>
std::string ScrapeUntil(int port, Ready ready) {
  const auto end = std::chrono::steady_clock::now() + 30s;
  std::string text;
  while (std::chrono::steady_clock::now() < end) {
    text = HttpGet(port);
    if (!text.empty() && ready(Samples(text))) return text;
    std::this_thread::sleep_for(50ms);
  }
  return text;
}

double Get(const std::map<std::string, double>& s, const std::string& name) {
  const auto it = s.find(name);
  return it == s.end() ? NAN : it->second;
}

void ExpectSame(double scraped, double row, const std::string& what) {
  EXPECT_NEAR(scraped, row, 1e-12 * std::max(1.0, std::fabs(row))) << what;
}

TEST(Metrics, ScrapeOfALiveEsRunAgreesWithMetricsJsonl) {
  const std::string dir = FreshDir("prom-es");
  Process p({"train", "--workers", "1", "--population", "8", "--generations", "100000", "--quiet",
             "--out", dir, "--metrics-listen", "127.0.0.1:0"},
            dir + "/log");
  const int port = MetricsPort(dir + "/log", "coordinator");
  ASSERT_GT(port, 0) << ReadFile(dir + "/log");
  const std::string text =
      ScrapeUntil(port, [](const auto& s) { return Get(s, "strider_generation") >= 3; });
  const auto s = Samples(text);
  ASSERT_GE(Get(s, "strider_generation"), 3) << text;
  // The row of the generation scraped: written to the file before /metrics showed it.
  nlohmann::json row;
  std::istringstream rows(ReadFile(dir + "/metrics.jsonl"));
  for (std::string line; std::getline(rows, line);) {
    auto r = nlohmann::json::parse(line);
    if (r["generation"].get<double>() == Get(s, "strider_generation")) row = r;
  }
  ASSERT_TRUE(row.is_object()) << "no row of generation " << Get(s, "strider_generation");
  for (const char* key : {"generation", "env_steps_total", "mean_return", "max_return",
                          "min_return", "workers", "units_reassigned", "units_backed_up"}) {
    ExpectSame(Get(s, std::string("strider_") + key), row[key].get<double>(), key);
  }
  EXPECT_GE(Get(s, "strider_eval_return"), -1000.0);  // generation 0 evaluates
  EXPECT_EQ(Get(s, "strider_workers"), 1);
  EXPECT_GT(Get(s, "strider_wire_bytes_total{direction=\"in\"}"), 0);
  EXPECT_GT(Get(s, "strider_wire_bytes_total{direction=\"out\"}"), 0);
  EXPECT_EQ(Get(s, "strider_rejected_messages_total{kind=\"garbage\"}"), 0);
  EXPECT_GT(Get(s, "strider_process_resident_memory_bytes"), 1e6);
  EXPECT_EQ(Get(s, "strider_info{role=\"coordinator\"}"), 1);
  EXPECT_NE(text.find("# TYPE strider_env_steps_total counter"), std::string::npos) << text;
  EXPECT_NE(text.find("# TYPE strider_mean_return gauge"), std::string::npos) << text;
  p.Signal(SIGTERM);
  EXPECT_EQ(p.Wait(30s), 0) << ReadFile(dir + "/log");
}

TEST(Metrics, RejectedMessagesAreCountedByKind) {
  const std::string dir = FreshDir("prom-reject");
  Process c({"coordinator", "--bind", "tcp://127.0.0.1:*", "--quiet", "--out", dir,
             "--metrics-listen", "127.0.0.1:0"},
            dir + "/log");
  const int port = MetricsPort(dir + "/log", "coordinator");
  ASSERT_GT(port, 0) << ReadFile(dir + "/log");
  const std::string endpoint = testing::WaitForFile(dir + "/endpoint", 30s);
  ASSERT_FALSE(endpoint.empty());
  // A worker of the other algorithm: its HELLO is refused as unexpected.
  Process w({"worker", "--algo", "a3c", "--connect", endpoint, "--give-up-after-ms", "3000"},
            dir + "/worker.log");
  const std::string unexpected = "strider_rejected_messages_total{kind=\"unexpected\"}";
  const std::string text =
      ScrapeUntil(port, [&](const auto& s) { return Get(s, unexpected) >= 1; });
  EXPECT_GE(Get(Samples(text), unexpected), 1) << text << ReadFile(dir + "/log");
  EXPECT_EQ(Get(Samples(text), "strider_rejected_messages_total{kind=\"garbage\"}"), 0);
  EXPECT_EQ(w.Wait(30s), 2) << ReadFile(dir + "/worker.log");
  c.Signal(SIGTERM);
  EXPECT_EQ(c.Wait(30s), 0) << ReadFile(dir + "/log");
}

TEST(Metrics, CurveAuthenticationsAreCountedByKind) {
  const std::string dir = FreshDir("prom-curve");
  for (const char* prefix : {"/server", "/worker"}) {
    Process k({"keygen", "--out", dir + prefix}, dir + "/keygen.log");
    ASSERT_EQ(k.Wait(30s), 0) << ReadFile(dir + "/keygen.log");
  }
  Process c({"coordinator", "--bind", "tcp://127.0.0.1:*", "--population", "8", "--generations",
             "100000", "--quiet", "--out", dir + "/run", "--curve-secret", dir + "/server.key",
             "--curve-allow", dir + "/worker.pub", "--metrics-listen", "127.0.0.1:0"},
            dir + "/log");
  const int port = MetricsPort(dir + "/log", "coordinator");
  ASSERT_GT(port, 0) << ReadFile(dir + "/log");
  const std::string endpoint = testing::WaitForFile(dir + "/run/endpoint", 30s);
  ASSERT_FALSE(endpoint.empty());
  // One worker without CURVE (refused in the handshake), one with its allowed key.
  Process plain({"worker", "--connect", endpoint, "--give-up-after-ms", "20000"},
                dir + "/plain.log");
  Process good({"worker", "--connect", endpoint, "--curve-secret", dir + "/worker.key",
                "--curve-server-key", dir + "/server.pub"},
               dir + "/good.log");
  const std::string no_curve = "strider_auth_failures_total{kind=\"no_curve\"}";
  const std::string text = ScrapeUntil(port, [&](const auto& s) {
    return Get(s, no_curve) >= 1 && Get(s, "strider_auth_allowed_total") >= 1;
  });
  const auto s = Samples(text);
  EXPECT_GE(Get(s, no_curve), 1) << text << ReadFile(dir + "/log");
  EXPECT_GE(Get(s, "strider_auth_failures_total{kind=\"handshake_failed\"}"), Get(s, no_curve));
  EXPECT_GE(Get(s, "strider_auth_allowed_total"), 1) << text;
  EXPECT_EQ(Get(s, "strider_auth_failures_total{kind=\"denied\"}"), 0);
  c.Signal(SIGTERM);
  EXPECT_EQ(c.Wait(30s), 0) << ReadFile(dir + "/log");
}

TEST(Metrics, ListenAddressIsLoopbackUnlessAllowed) {
  EXPECT_OK(metrics::ParseListenAddress("127.0.0.1:9464", false));
  EXPECT_OK(metrics::ParseListenAddress("127.3.0.1:0", false));
  EXPECT_OK(metrics::ParseListenAddress("localhost:9464", false));
  EXPECT_OK(metrics::ParseListenAddress("[::1]:9464", false));
  for (const char* remote : {"0.0.0.0:9464", "10.1.2.3:9464", "[::]:9464"}) {
    auto a = metrics::ParseListenAddress(remote, false);
    ASSERT_FALSE(a.ok()) << remote;
    EXPECT_NE(a.status().message().find("--metrics-allow-remote"), std::string::npos);
    EXPECT_TRUE(metrics::ParseListenAddress(remote, true).ok()) << remote;
  }
  for (const char* bad : {"9464", "127.0.0.1", "127.0.0.1:x", "127.0.0.1:70000", "host.name:1",
                          "[::1]9464", ":9464"}) {
    auto a = metrics::ParseListenAddress(bad, true);
    ASSERT_FALSE(a.ok()) << bad;
    EXPECT_NE(a.status().message().find("HOST:PORT"), std::string::npos) << bad;
  }
}

TEST(Metrics, ProgramsRefuseARemoteAddressWithoutTheFlag) {
  const std::string dir = FreshDir("prom-remote");
  Process c({"coordinator", "--quiet", "--out", dir + "/run", "--metrics-listen", "0.0.0.0:0"},
            dir + "/log");
  EXPECT_EQ(c.Wait(30s), 2);
  EXPECT_NE(ReadFile(dir + "/log").find("--metrics-allow-remote"), std::string::npos)
      << ReadFile(dir + "/log");
  Process w({"worker", "--metrics-listen", "10.9.9.9:9464"}, dir + "/wlog");
  EXPECT_EQ(w.Wait(30s), 2);
  EXPECT_NE(ReadFile(dir + "/wlog").find("refusing a non-loopback address"), std::string::npos)
      << ReadFile(dir + "/wlog");
  // Allowed: an endpoint on every interface, scraped here over loopback.
  auto a = metrics::ParseListenAddress("0.0.0.0:0", true);
  ASSERT_OK(a);
  auto e = metrics::Exporter::Start(*a, "test");
  ASSERT_TRUE(e.ok()) << e.status().message();
  EXPECT_NE(HttpGet((*e)->port()).find("strider_info{role=\"test\"} 1"), std::string::npos);
}

TEST(Metrics, ReportRowsBecomeSamples) {
  auto a = metrics::ParseListenAddress("127.0.0.1:0", false);
  ASSERT_OK(a);
  auto e = metrics::Exporter::Start(*a, "parameter_server");
  ASSERT_TRUE(e.ok()) << e.status().message();
  EXPECT_EQ(HttpGet((*e)->port(), "/elsewhere"), "");  // only /metrics is served
  nlohmann::ordered_json progress = {{"row", "progress"},
                                     {"env_steps_total", 5000},
                                     {"mean_return", -12.5},
                                     {"eval_return", nullptr},
                                     {"staleness_histogram", {1, 2}},
                                     {"auth", {{"curve", true}}},
                                     {"ok", true}};
  (*e)->Report(progress);
  auto s = Samples(HttpGet((*e)->port()));
  EXPECT_EQ(Get(s, "strider_env_steps_total"), 5000);
  EXPECT_EQ(Get(s, "strider_mean_return"), -12.5);
  EXPECT_EQ(Get(s, "strider_ok"), 1);
  for (const char* absent :
       {"strider_eval_return", "strider_row", "strider_staleness_histogram", "strider_auth"}) {
    EXPECT_TRUE(std::isnan(Get(s, absent))) << absent;
  }
  // An evaluation of an older snapshot: only its eval_* figures count.
  (*e)->Report({{"row", "eval"}, {"env_steps_total", 4000}, {"eval_return", 88.25}});
  s = Samples(HttpGet((*e)->port()));
  EXPECT_EQ(Get(s, "strider_env_steps_total"), 5000);
  EXPECT_EQ(Get(s, "strider_eval_return"), 88.25);
  // A null keeps the last value; a later number replaces it.
  progress["env_steps_total"] = 6000;
  (*e)->Report(progress);
  s = Samples(HttpGet((*e)->port()));
  EXPECT_EQ(Get(s, "strider_env_steps_total"), 6000);
  EXPECT_EQ(Get(s, "strider_eval_return"), 88.25);
  const std::string text = HttpGet((*e)->port());
  EXPECT_NE(text.find("# TYPE strider_env_steps_total counter"), std::string::npos);
  EXPECT_NE(text.find("# TYPE strider_eval_return gauge"), std::string::npos);
  EXPECT_GT(Get(s, "strider_process_resident_memory_bytes"), 1e6);
}

// An ES coordinator and a worker, each with its own /metrics: the two scrapes.
std::pair<std::string, std::string> ScrapeEsCoordinatorAndWorker(const std::string& dir) {
  Process c({"coordinator", "--bind", "tcp://127.0.0.1:*", "--population", "8", "--generations",
             "100000", "--quiet", "--out", dir, "--metrics-listen", "127.0.0.1:0"},
            dir + "/log");
  const int cport = MetricsPort(dir + "/log", "coordinator");
  const std::string endpoint = testing::WaitForFile(dir + "/endpoint", 30s);
  Process w({"worker", "--connect", endpoint, "--metrics-listen", "127.0.0.1:0"},
            dir + "/worker.log");
  const int wport = MetricsPort(dir + "/worker.log", "worker");
  if (cport == 0 || wport == 0) return {};
  std::string worker =
      ScrapeUntil(wport, [](const auto& s) { return Get(s, "strider_worker_units_total") >= 20; });
  std::string coordinator =
      ScrapeUntil(cport, [](const auto& s) { return Get(s, "strider_generation") >= 1; });
  w.Signal(SIGTERM);
  w.Wait(30s);
  c.Signal(SIGTERM);
  c.Wait(30s);
  return {coordinator, worker};
}

TEST(Metrics, AWorkerServesItsOwnEndpoint) {
  const std::string dir = FreshDir("prom-worker");
  const auto [coordinator, worker] = ScrapeEsCoordinatorAndWorker(dir);
  ASSERT_FALSE(worker.empty()) << ReadFile(dir + "/worker.log");
  const auto s = Samples(worker);
  EXPECT_EQ(Get(s, "strider_info{role=\"worker\"}"), 1) << worker;
  EXPECT_GE(Get(s, "strider_worker_units_total"), 20) << worker;
  // Every unit's episodes ran at least one step each.
  EXPECT_GE(Get(s, "strider_worker_env_steps_total"), Get(s, "strider_worker_units_total"));
  EXPECT_GT(Get(s, "strider_wire_bytes_total{direction=\"in\"}"), 0);
  EXPECT_GT(Get(s, "strider_wire_bytes_total{direction=\"out\"}"), 0);
  EXPECT_GT(Get(s, "strider_process_resident_memory_bytes"), 1e6);
  EXPECT_TRUE(std::isnan(Get(s, "strider_generation")));  // a worker has no run report
  EXPECT_GE(Get(Samples(coordinator), "strider_generation"), 1) << coordinator;
}

// A local A3C run's parameter server scraped after some pushes.
std::string ScrapeA3cServer(const std::string& dir) {
  Process p({"train", "--algo", "a3c", "--workers", "1", "--total-steps", "100000000", "--quiet",
             "--out", dir, "--metrics-listen", "127.0.0.1:0"},
            dir + "/log");
  const int port = MetricsPort(dir + "/log", "parameter_server");
  if (port == 0) return "";
  // A progress row comes every 2 s.
  std::string text = ScrapeUntil(port, [](const auto& s) {
    return Get(s, "strider_a3c_push_seconds_count") >= 5 && Get(s, "strider_env_steps_total") > 0;
  });
  p.Signal(SIGTERM);
  p.Wait(30s);
  return text;
}

TEST(Metrics, A3cServerHasPushHistogramsAfterPushes) {
  const std::string dir = FreshDir("prom-a3c");
  const std::string text = ScrapeA3cServer(dir);
  const auto s = Samples(text);
  ASSERT_GE(Get(s, "strider_a3c_push_seconds_count"), 5) << text << ReadFile(dir + "/log");
  EXPECT_EQ(Get(s, "strider_info{role=\"parameter_server\"}"), 1);
  EXPECT_NE(text.find("# TYPE strider_a3c_push_seconds histogram"), std::string::npos);
  EXPECT_NE(text.find("# TYPE strider_a3c_push_staleness histogram"), std::string::npos);
  EXPECT_GE(Get(s, "strider_a3c_push_staleness_count"), 1);
  EXPECT_EQ(Get(s, "strider_a3c_push_seconds_bucket{le=\"+Inf\"}"),
            Get(s, "strider_a3c_push_seconds_count"));
  EXPECT_GT(Get(s, "strider_a3c_push_seconds_sum"), 0);
  // One learner: every push is computed on the parameters it was last sent.
  EXPECT_EQ(Get(s, "strider_a3c_push_staleness_bucket{le=\"0\"}"),
            Get(s, "strider_a3c_push_staleness_count"));
  EXPECT_GT(Get(s, "strider_env_steps_total"), 0);
  EXPECT_EQ(Get(s, "strider_workers"), 1);
}

TEST(Metrics, EveryMetricTheGrafanaDashboardQueriesIsServed) {
  std::ifstream in(std::string(STRIDER_SOURCE_DIR) + "/deploy/grafana/strider-dashboard.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json dashboard = nlohmann::json::parse(in);  // throws (fails) if not JSON
  std::set<std::string> queried;
  const std::regex name("strider_[A-Za-z0-9_]+");
  std::function<void(const nlohmann::json&)> walk = [&](const nlohmann::json& j) {
    if (j.is_object()) {
      for (const auto& [k, v] : j.items()) {
        if (k == "expr" && v.is_string()) {
          const std::string expr = v.get<std::string>();
          for (auto it = std::sregex_iterator(expr.begin(), expr.end(), name);
               it != std::sregex_iterator(); ++it) {
            queried.insert(it->str());
          }
        }
        walk(v);
      }
    } else if (j.is_array()) {
      for (const auto& v : j) walk(v);
    }
  };
  walk(dashboard);
  ASSERT_GE(queried.size(), 10u);
  const auto [coordinator, worker] = ScrapeEsCoordinatorAndWorker(FreshDir("prom-dash-es"));
  const std::string a3c = ScrapeA3cServer(FreshDir("prom-dash-a3c"));
  std::set<std::string> served;
  for (const std::string* t : {&coordinator, &worker, &a3c}) {
    for (const auto& n : Names(*t)) served.insert(n);
  }
  for (const auto& q : queried) EXPECT_TRUE(served.count(q)) << q << " is queried, not served";
}

}  // namespace
}  // namespace strider
