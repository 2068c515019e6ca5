// The ES run's record beside its state: a checkpoint made of state, record
// and socket resumes to the same counters, state and traffic (through real
// files); a new run checks its config and warm-starts; best.pb holds the
// parameters that were evaluated.
#include "coordinator/es_run_record.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "run/run_files.h"
#include "tests/support/es_config.h"
#include "tests/support/process.h"
#include "tests/support/resumed_run.h"
#include "tests/support/status_matchers.h"

namespace strider::coordinator {
namespace {

// 5 pairs a generation, 10 generations, evaluated every 10th and in the last.
config::EsConfig Small() { return testing::SmallEsConfig({.population = 10, .generations = 10}); }

// `state` moved to `generation` (as a checkpoint of it would restore it).
void MoveTo(EsState* state, uint64_t generation) {
  wire::EsCheckpoint c;
  state->SaveTo(&c);
  c.set_generation(generation);
  ASSERT_OK(state->RestoreFrom(c));
}

TEST(EsRunRecord, ACheckpointResumesToTheSameStateCountersAndTraffic) {
  const std::string dir = testing::FreshDir("es_run_record_resume");
  EsState state(Small());
  MoveTo(&state, 3);
  EsRunRecord record;
  record.totals = {.env_steps = 12345, .episodes = 67, .late_backup_results = 8};
  record.elapsed_before = 100.5;
  record.best_eval = 42.25;
  ServerSocket socket;
  socket.set_run_id("run-es-1");
  socket.RestoreTraffic(1000, 2000);
  const wire::EsCheckpoint made = MakeEsCheckpoint(state, record, socket);
  ASSERT_OK(run::SaveCheckpoint(dir, made));
  {
    std::ofstream metrics(dir + "/metrics.jsonl");
    for (int g = 0; g < 5; ++g) metrics << "{\"generation\":" << g << "}\n";
  }

  config::EsConfig other;  // the checkpoint's config is the one taken
  other.population = 20;
  EsState resumed(other);
  EsRunRecord back;
  ServerSocket socket_back;
  ASSERT_OK(ResumeEsRun(dir, /*fall_back=*/false, &resumed, &back, &socket_back));
  EXPECT_EQ(resumed.config().population, 10);
  EXPECT_EQ(resumed.generation(), 3u);
  EXPECT_EQ(resumed.params(), state.params());
  EXPECT_EQ(back.totals.env_steps, 12345u);
  EXPECT_EQ(back.totals.episodes, 67u);
  EXPECT_EQ(back.totals.late_backup_results, 0u);  // this session's only
  EXPECT_EQ(back.elapsed_before, made.elapsed_seconds());
  EXPECT_GE(back.elapsed_before, 100.5);
  EXPECT_EQ(back.best_eval, 42.25);
  testing::ExpectSameRunAndTraffic(socket, socket_back);
  // The same checkpoint again, but for the seconds that passed.
  EXPECT_EQ(testing::BytesButSeconds(MakeEsCheckpoint(resumed, back, socket_back)),
            testing::BytesButSeconds(made));
  // The rows of generations 3 and 4 are done again: dropped.
  std::ifstream metrics(dir + "/metrics.jsonl");
  std::string line, kept;
  while (std::getline(metrics, line)) kept += line + ";";
  EXPECT_EQ(kept, "{\"generation\":0};{\"generation\":1};{\"generation\":2};");
}

TEST(EsRunRecord, ResumingAFolderWithoutACheckpointSaysSo) {
  const std::string dir = testing::FreshDir("es_run_record_none");
  EsState state(Small());
  EsRunRecord record;
  ServerSocket socket;
  const Status s = ResumeEsRun(dir, false, &state, &record, &socket);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind("cannot resume: ", 0), 0u) << s.message();
}

TEST(EsRunRecord, ANewRunChecksItsConfigAndWarmStarts) {
  config::EsConfig bad = Small();
  bad.population = 9;  // odd: no pairs
  EsState invalid(bad);
  ServerSocket socket;
  EXPECT_FALSE(StartEsRun("", &invalid, &socket).ok());

  const std::string dir = testing::FreshDir("es_run_record_warm");
  config::EsConfig seeded = Small();
  seeded.seed = 99;
  EsState from(seeded);
  const EsRunRecord fresh;
  ASSERT_OK(run::WriteCheckpointFile(dir + "/from.pb", MakeEsCheckpoint(from, fresh, socket)));
  EsState state(Small());
  ASSERT_NE(state.params(), from.params());
  ASSERT_OK(StartEsRun(dir + "/from.pb", &state, &socket));
  EXPECT_EQ(state.params(), from.params());
  EXPECT_EQ(state.generation(), 0u);
  EXPECT_FALSE(socket.run_id().empty());
  const Status missing = StartEsRun(dir + "/missing.pb", &state, &socket);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.message().rfind("cannot warm-start: ", 0), 0u) << missing.message();
}

TEST(EsRunRecord, TheBestCheckpointHoldsTheParametersEvaluated) {
  EsState state(Small());
  EsRunRecord record;
  record.KeepEvaluated(state);  // generation 0 evaluates
  const std::vector<float> evaluated = state.params();
  MoveTo(&state, 1);  // as if updated; generation 1 does not evaluate
  wire::EsCheckpoint changed;
  state.SaveTo(&changed);
  changed.set_params(0, changed.params(0) + 1.0f);
  ASSERT_OK(state.RestoreFrom(changed));
  record.KeepEvaluated(state);  // keeps generation 0's
  ServerSocket socket;
  const wire::EsCheckpoint best = MakeEsBestCheckpoint(state, record, socket, 0);
  EXPECT_EQ(best.generation(), 0u);
  EXPECT_EQ(std::vector<float>(best.params().begin(), best.params().end()), evaluated);
}

}  // namespace
}  // namespace strider::coordinator
