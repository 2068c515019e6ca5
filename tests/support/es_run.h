// An ES run of real processes for the hostile-peer tests: the undisturbed
// run to compare with, a coordinator alone on a loopback port, a worker, the
// run's metrics rows, and a rogue's unit computed truly.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "proto/convert.h"
#include "tests/support/es_flags.h"
#include "tests/support/process.h"
#include "tests/support/rogue_client.h"
#include "tests/support/status_matchers.h"
#include "worker/unit_evaluator.h"

namespace strider::testing {

// A short run to disturb: 4 generations of 16 episodes, no evaluation.
inline const std::vector<std::string> kShortRun =
    EsFlags({.seed = 11, .generations = 4, .population = 16, .quiet = true});

// The undisturbed run of `flags`, with one worker, into `dir`.
inline void TrainClean(const std::string& dir, const std::vector<std::string>& flags) {
  Process p(With({"train", "--workers", "1", "--out", dir}, flags), dir + "/log");
  ASSERT_EQ(p.Wait(std::chrono::seconds(120)), 0);
}

// A coordinator of `flags` on a loopback port, into `dir`; *endpoint is where
// it listens (empty if it did not say within 10 s).
inline std::unique_ptr<Process> StartCoordinator(const std::string& dir,
                                                 const std::vector<std::string>& flags,
                                                 std::string* endpoint) {
  auto p = std::make_unique<Process>(
      With({"coordinator", "--bind", "tcp://127.0.0.1:*", "--out", dir}, flags),
      dir + "/coordinator.log");
  *endpoint = WaitForFile(dir + "/endpoint", std::chrono::seconds(10));
  return p;
}

// A run of `flags` for rogues to disturb: its undisturbed twin trained first
// (TrainClean, into `clean`: FreshDir(name + "-clean")), then its coordinator
// alone on a loopback port (into `dir`: FreshDir(name)), at `endpoint`; with
// `toml` as its config file if given (the twin's is the flags' alone).
struct DisturbedRun {
  std::string clean, dir, endpoint;
  std::unique_ptr<Process> coordinator;
};
inline void StartDisturbedRun(const std::string& name, const std::vector<std::string>& flags,
                              DisturbedRun* run, const std::string& toml = "") {
  run->clean = FreshDir(name + "-clean");
  ASSERT_NO_FATAL_FAILURE(TrainClean(run->clean, flags));
  run->dir = FreshDir(name);
  std::vector<std::string> disturbed = flags;
  if (!toml.empty()) {
    std::ofstream(run->dir + "/disturbed.toml") << toml;
    disturbed = With(flags, {"--config", run->dir + "/disturbed.toml"});
  }
  run->coordinator = StartCoordinator(run->dir, disturbed, &run->endpoint);
  ASSERT_FALSE(run->endpoint.empty());
}

// A real worker process named `name`, logging to dir/name.log.
inline std::unique_ptr<Process> StartWorker(const std::string& dir, const std::string& endpoint,
                                            const std::string& name) {
  return std::make_unique<Process>(
      std::vector<std::string>{"worker", "--connect", endpoint, "--name", name},
      dir + "/" + name + ".log");
}

// Takes one real unit and computes its true result, to replay it.
inline void TakeUnitAndComputeTruth(Rogue& rogue, const wire::Welcome& welcome,
                                    wire::UnitResult* truth) {
  rogue.Send(wire::WORK_REQUEST, wire::WorkRequest{});
  std::string body;
  ASSERT_TRUE(rogue.Expect(wire::WORK_UNIT, &body, std::chrono::seconds(10)));
  wire::WorkUnit unit;
  ASSERT_TRUE(unit.ParseFromString(body));
  ASSERT_TRUE(unit.has_data());
  const auto config = proto::FromWire(welcome.config());
  ASSERT_OK(config);
  worker::UnitEvaluator evaluator(*config);
  *truth = evaluator.Evaluate(unit, worker::SnapshotFromWire(unit.data()));
}

// Waits (up to 60 s) for the run's first metrics row, looking every `poll`.
inline void AwaitFirstRow(const std::string& dir, std::chrono::milliseconds poll) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (ReadFile(dir + "/metrics.jsonl").empty() && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(poll);
}

// Every metrics row of the run, in order.
inline std::vector<nlohmann::json> Rows(const std::string& dir) {
  std::ifstream metrics(dir + "/metrics.jsonl");
  std::vector<nlohmann::json> rows;
  for (std::string line; std::getline(metrics, line);) rows.push_back(nlohmann::json::parse(line));
  return rows;
}

// The last row of the run's metrics (and how many there are).
inline nlohmann::json LastRow(const std::string& dir, int* rows = nullptr) {
  const auto all = Rows(dir);
  if (rows != nullptr) *rows = static_cast<int>(all.size());
  return all.empty() ? nlohmann::json() : all.back();
}

}  // namespace strider::testing
