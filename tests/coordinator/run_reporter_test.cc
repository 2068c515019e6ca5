// The servers' run reporter: one list of named values written as the
// metrics row (every value, in order), the TensorBoard scalars (the tagged
// ones) and the console line; a failed write is named.
#include "coordinator/run_reporter.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "run/tensorboard_reader.h"
#include "tests/support/process.h"
#include "tests/support/status_matchers.h"

namespace strider::coordinator {
namespace {

std::string EventFile(const std::string& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().filename().string().rfind("events.out.tfevents.", 0) == 0) return e.path();
  }
  return "";
}

TEST(RunReporter, WritesTheRowInOrderAndTheTaggedValuesAsScalars) {
  const std::string dir = testing::FreshDir("run_reporter_row");
  auto reporter = RunReporter::Open(dir, /*quiet=*/true);
  ASSERT_TRUE(reporter.ok()) << reporter.status().message();
  RunReport r;
  r.Add("generation", uint64_t{3})
      .Add("mean_return", -12.5, "train/mean_return")
      .Add("eval_return", std::optional<double>(), "eval/return")
      .Add("workers", 2, "run/workers")
      .Add("peers", {{"trusted", 1}, {"banned", 0}})
      .Board("perf/bytes_in_per_second", 1000.0);
  ASSERT_OK(reporter->Write(3, r, "of generation 3", "a line"));
  std::ifstream metrics(dir + "/metrics.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(metrics, line));
  EXPECT_EQ(line, R"({"generation":3,"mean_return":-12.5,"eval_return":null,"workers":2,)"
                  R"("peers":{"trusted":1,"banned":0}})");
  EXPECT_FALSE(std::getline(metrics, line));  // one row

  auto events = run::ReadEventFile(EventFile(dir));
  ASSERT_TRUE(events.ok()) << events.status().message();
  ASSERT_EQ(events->size(), 2u);  // the file version, then the report
  const tb::Event& e = (*events)[1];
  EXPECT_EQ(e.step(), 3);
  std::vector<std::string> tags;
  std::map<std::string, float> v;
  for (const auto& value : e.summary().value()) {
    tags.push_back(value.tag());
    v[value.tag()] = value.simple_value();
  }
  EXPECT_EQ(tags, (std::vector<std::string>{"train/mean_return", "run/workers",
                                            "perf/bytes_in_per_second"}));  // no eval: absent
  EXPECT_EQ(v["train/mean_return"], -12.5f);
  EXPECT_EQ(v["run/workers"], 2.0f);
  EXPECT_EQ(v["perf/bytes_in_per_second"], 1000.0f);
}

TEST(RunReporter, AFailedRowIsNamedWithWhereItWas) {
  const std::string dir = testing::FreshDir("run_reporter_fail");
  auto reporter = RunReporter::Open(dir, /*quiet=*/true);
  ASSERT_TRUE(reporter.ok()) << reporter.status().message();
  // metrics.jsonl as a folder: the row cannot be appended.
  std::filesystem::create_directories(dir + "/metrics.jsonl");
  RunReport r;
  r.Add("env_steps_total", uint64_t{100}, "run/env_steps_total");
  const Status st = reporter->Write(100, r, "at 100 env steps", "");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message().rfind("metrics row at 100 env steps: ", 0), 0u) << st.message();
  auto events = run::ReadEventFile(EventFile(dir));
  ASSERT_OK(events);
  EXPECT_EQ(events->size(), 1u);  // no scalars after a failed row
}

}  // namespace
}  // namespace strider::coordinator
