// A real `strider train` run's TensorBoard event file: one file, its first
// event the file version, then one summary a generation whose scalars are
// that generation's metrics row (the framing and the reader alone:
// tests/run/tensorboard_test.cc).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "run/tensorboard_reader.h"
#include "tests/support/event_files.h"
#include "tests/support/process.h"

namespace strider::run {
namespace {

using namespace std::chrono_literals;
using strider::testing::EventFiles;
using strider::testing::FreshDir;
using strider::testing::Process;
using strider::testing::ReadFile;

TEST(TensorBoard, TrainRunWritesTheMetricsAsScalars) {
  const std::string dir = FreshDir("tb-train");
  Process p({"train", "--workers", "1", "--generations", "3", "--population", "16", "--eval-every",
             "2", "--eval-episodes", "2", "--quiet", "--out", dir},
            dir + "/log");
  ASSERT_EQ(p.Wait(120s), 0) << ReadFile(dir + "/log");
  const std::vector<std::string> files = EventFiles(dir);
  ASSERT_EQ(files.size(), 1u);
  auto events = ReadEventFile(files[0]);
  ASSERT_TRUE(events.ok()) << events.status().message();
  ASSERT_FALSE(events->empty());
  EXPECT_EQ((*events)[0].file_version(), "brain.Event:2");

  std::vector<nlohmann::json> rows;
  std::ifstream metrics(dir + "/metrics.jsonl");
  for (std::string line; std::getline(metrics, line);) rows.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(rows.size(), 3u);

  std::vector<int64_t> steps;
  for (size_t i = 1; i < events->size(); ++i) {
    const tb::Event& e = (*events)[i];
    ASSERT_EQ(e.what_case(), tb::Event::kSummary);
    std::map<std::string, float> v;
    for (const auto& value : e.summary().value()) v[value.tag()] = value.simple_value();
    const nlohmann::json& row = rows.at(steps.size());
    EXPECT_EQ(e.step(), row["generation"].get<int64_t>());
    ASSERT_TRUE(v.count("train/mean_return"));
    EXPECT_EQ(v["train/mean_return"], static_cast<float>(row["mean_return"].get<double>()));
    EXPECT_EQ(v["train/max_return"], static_cast<float>(row["max_return"].get<double>()));
    EXPECT_EQ(v["train/min_return"], static_cast<float>(row["min_return"].get<double>()));
    EXPECT_EQ(v.count("eval/return"), row["eval_return"].is_null() ? 0u : 1u);
    if (!row["eval_return"].is_null()) {
      EXPECT_EQ(v["eval/return"], static_cast<float>(row["eval_return"].get<double>()));
    }
    EXPECT_EQ(v["run/env_steps_total"], static_cast<float>(row["env_steps_total"].get<uint64_t>()));
    EXPECT_EQ(v["run/workers"], static_cast<float>(row["workers"].get<int>()));
    for (const char* tag : {"perf/env_steps_per_second", "perf/bytes_in_per_second",
                            "perf/bytes_out_per_second", "perf/generation_seconds"}) {
      EXPECT_TRUE(v.count(tag)) << tag;
    }
    steps.push_back(e.step());
  }
  EXPECT_EQ(steps, (std::vector<int64_t>{0, 1, 2}));
}

}  // namespace
}  // namespace strider::run
