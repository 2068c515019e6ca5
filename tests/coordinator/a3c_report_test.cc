// What the A3C parameter server reports, from given figures: the progress
// row's keys in order and its scalars, the status line's format, the
// evaluation's row and line, and the running mean of training returns.
#include "coordinator/a3c_report.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace strider::coordinator {
namespace {

// A run of 1000 env steps.
config::A3cConfig Small() {
  config::A3cConfig c;
  c.total_steps = 1000;
  return c;
}

std::vector<std::string> Keys(const RunReport& r) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : r.row().items()) keys.push_back(key);
  return keys;
}

std::vector<std::string> Tags(const RunReport& r) {
  std::vector<std::string> tags;
  for (const auto& [tag, value] : r.scalars()) tags.push_back(tag);
  return tags;
}

TEST(A3cReport, TheProgressRowLineAndScalarsComeFromTheFigures) {
  A3cRunRecord run(Small());
  run.counters.env_steps = 250;
  run.counters.episodes = 7;
  A3cInterval interval;
  interval.steps = 500;
  interval.pushes = 4;
  interval.policy_loss = 2.0;
  interval.value_loss = 8.0;
  interval.entropy = -4.0;
  const A3cProgressFigures f{.run = run,
                             .interval = interval,
                             .seconds = 2.0,
                             .elapsed_seconds = 60.0,
                             .train_return = 12.5,
                             .workers = 3,
                             .bytes_in = 4'000'000,
                             .bytes_out = 1'000'000,
                             .rejected = {{"garbage", 1}},
                             .auth = {{"curve", false}},
                             .last_eval = 3.25};
  const RunReport r = A3cProgressReport(f);
  EXPECT_EQ(Keys(r), (std::vector<std::string>{"row",
                                               "env_steps_total",
                                               "elapsed_seconds",
                                               "version",
                                               "mean_return",
                                               "eval_return",
                                               "episodes",
                                               "steps_per_second",
                                               "pushes_per_second",
                                               "pushes_applied",
                                               "pushes_stale",
                                               "pushes_duplicate",
                                               "pushes_invalid",
                                               "staleness_histogram",
                                               "staleness_mean",
                                               "lr_scale",
                                               "policy_loss",
                                               "value_loss",
                                               "entropy",
                                               "log_std",
                                               "workers",
                                               "bytes_in",
                                               "bytes_out",
                                               "bytes_in_per_second",
                                               "bytes_out_per_second",
                                               "rejected",
                                               "auth"}));
  EXPECT_EQ(Tags(r), (std::vector<std::string>{"train/mean_return", "perf/env_steps_per_second",
                                               "perf/pushes_per_second", "perf/staleness_mean",
                                               "train/policy_loss", "train/value_loss",
                                               "train/log_std", "run/workers"}));
  const auto& row = r.row();
  EXPECT_EQ(row["row"], "progress");
  EXPECT_EQ(row["env_steps_total"], 250u);
  EXPECT_TRUE(row["eval_return"].is_null());
  EXPECT_EQ(row["steps_per_second"], 250.0);
  EXPECT_EQ(row["pushes_per_second"], 2.0);
  EXPECT_EQ(row["lr_scale"], 0.75);
  EXPECT_EQ(row["policy_loss"], 0.5);  // per push
  EXPECT_EQ(row["value_loss"], 2.0);
  EXPECT_EQ(row["entropy"], -1.0);
  EXPECT_DOUBLE_EQ(row["log_std"].get<double>(), -0.5);  // the initial log-std
  EXPECT_EQ(row["staleness_mean"], 0.0);
  EXPECT_EQ(row["bytes_in_per_second"], 2e6);
  EXPECT_EQ(row["rejected"]["garbage"], 1);
  EXPECT_EQ(A3cProgressLine(f),
            "steps         250 / 1000 ( 25.0%)    250/s | pushes     2/s stale 0 dup 0 | return "
            "   12.50 | eval     3.25 | workers  3 | wire    2.0/   0.5 MB/s |    60.0 s, ETA     "
            "3 s");
}

TEST(A3cReport, BeforeAnyEvaluationTheLineShowsADash) {
  A3cRunRecord run(Small());
  A3cInterval interval;
  const A3cProgressFigures f{.run = run, .interval = interval, .seconds = 1.0};
  EXPECT_NE(A3cProgressLine(f).find("| eval        - |"), std::string::npos) << A3cProgressLine(f);
}

TEST(A3cReport, AnEvaluationHasItsRowAndLine) {
  A3cEvalSnapshot s;
  s.env_steps = 250;
  s.version = 9;
  s.elapsed = 30.0;
  s.train_return = 1.25;
  const A3cEvalResult result{.mean = 3.25, .std = 0.5, .steps = 1600};
  const RunReport r = A3cEvalReport(s, result);
  EXPECT_EQ(Keys(r),
            (std::vector<std::string>{"row", "env_steps_total", "elapsed_seconds", "version",
                                      "mean_return", "eval_return", "eval_std", "eval_steps"}));
  EXPECT_EQ(Tags(r), std::vector<std::string>{"eval/return"});
  EXPECT_EQ(r.row()["row"], "eval");
  EXPECT_EQ(r.row()["eval_steps"], 1600u);
  EXPECT_EQ(A3cEvalLine(s, result, 16, 1.0),
            "eval at 250 steps: 3.25 +- 0.50 over 16 episodes (best 3.25)");
  EXPECT_EQ(A3cEvalLine(s, result, 16, 5.0),
            "eval at 250 steps: 3.25 +- 0.50 over 16 episodes (best 5.00)");
}

TEST(A3cReport, TheTrainingReturnIsTheMeanOfTheLastHundredEpisodes) {
  RecentReturns returns;
  EXPECT_EQ(returns.mean(), 0.0);
  wire::A3cPush push;
  for (int k = 0; k < 150; ++k) push.add_episodes()->set_ret(k);
  returns.Add(push);
  EXPECT_DOUBLE_EQ(returns.mean(), 99.5);  // 50 .. 149
}

}  // namespace
}  // namespace strider::coordinator
