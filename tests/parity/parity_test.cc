// The parity checker (parity/parity.h) on the reference's golden files: every
// exact check passes on every case and step, and every episode's trajectory
// from reset(seed), stepped with the recorded actions, is bit-identical to
// the recording at every step. Also: bad input fails cleanly, and a changed
// action is a trajectory mismatch from its step (the `strider parity`
// program's exit code: tests/process/parity_program_test.cc).
#include "parity/parity.h"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "parity/parity_format.h"
#include "tests/support/golden.h"

namespace strider::parity {
namespace {

std::string Describe(const CaseReport& r) { return FormatCase(r); }

// "normal_zero.jsonl" -> "normal_zero", for test names.
std::string FileStem(const ::testing::TestParamInfo<const char*>& param) {
  const std::string n = param.param;
  return n.substr(0, n.find('.'));
}

// ---------------------------------------------------------------------------
// Exact checks: all golden files.

class ParityGoldenFile : public ::testing::TestWithParam<const char*> {};

TEST_P(ParityGoldenFile, EveryExactCheckPassesOnEveryCase) {
  const std::string name = GetParam();
  const std::vector<CaseReport> reports = CheckGoldenFile(testing::GoldenPath(name));
  ASSERT_FALSE(reports.empty());
  ASSERT_NE(reports.front().kind, "input")
      << Describe(reports.front()) << " (golden files not found beside the clone?)";
  for (const CaseReport& r : reports) {
    SCOPED_TRACE(Describe(r));
    EXPECT_TRUE(r.input_errors.empty());
    EXPECT_TRUE(r.exact_ok());
    EXPECT_GT(r.exact_compared(), 0);
    for (const CheckGroup& g : r.groups) {
      // Every group of checks really compared something.
      EXPECT_GT(g.compared(), 0) << g.name();
    }
  }
  if (name == "rng.jsonl") {
    EXPECT_EQ(reports.size(), 13u);
  }
  if (name == "terrain.jsonl") {
    EXPECT_EQ(reports.size(), 60u);
  }
}

INSTANTIATE_TEST_SUITE_P(Golden, ParityGoldenFile,
                         ::testing::Values("rng.jsonl", "terrain.jsonl", "normal_zero.jsonl",
                                           "normal_random.jsonl", "normal_heuristic.jsonl",
                                           "hardcore_zero.jsonl", "hardcore_random.jsonl",
                                           "hardcore_heuristic.jsonl"),
                         FileStem);

// ---------------------------------------------------------------------------
// Episodes: the whole trajectory from reset, and the formulas, on every step.

class ParityEpisodes : public ::testing::TestWithParam<const char*> {};

TEST_P(ParityEpisodes, EveryStepOfEveryEpisodeFromResetIsBitIdentical) {
  const std::string name = GetParam();
  const std::vector<CaseReport> reports = CheckGoldenFile(testing::GoldenPath(name));
  ASSERT_EQ(reports.size(), 7u) << "seeds 0..6 expected in " << name;
  for (size_t k = 0; k < reports.size(); ++k) {
    const CaseReport& r = reports[k];
    SCOPED_TRACE(Describe(r));
    ASSERT_TRUE(r.ok());  // SCOPED_TRACE above says why not
    ASSERT_TRUE(r.episode.has_value());
    const EpisodeMeasures& e = *r.episode;
    const TrajectoryMeasures& m = e.trajectory;
    EXPECT_EQ(e.seed, static_cast<int64_t>(k));
    // Every recorded step was stepped and compared, and recomputed from its state.
    EXPECT_GT(m.ref_steps, 0);
    EXPECT_EQ(m.our_steps, m.ref_steps);
    EXPECT_EQ(e.formula_steps, m.ref_steps);
    EXPECT_EQ(m.first_mismatch, -1);
    EXPECT_EQ(std::bit_cast<uint64_t>(m.our_return), std::bit_cast<uint64_t>(m.ref_return));
    // 24 + 5 flags + 6 hull + 8 joint values a step, and the state after reset.
    const CheckGroup* trajectory = nullptr;
    for (const CheckGroup& g : r.groups) {
      if (g.name() == "trajectory") trajectory = &g;
    }
    ASSERT_NE(trajectory, nullptr);
    EXPECT_GE(trajectory->compared(), 43 * m.ref_steps + 30);
  }
}

INSTANTIATE_TEST_SUITE_P(Golden, ParityEpisodes,
                         ::testing::Values("normal_zero.jsonl", "normal_random.jsonl",
                                           "normal_heuristic.jsonl", "hardcore_zero.jsonl",
                                           "hardcore_random.jsonl", "hardcore_heuristic.jsonl"),
                         FileStem);

// ---------------------------------------------------------------------------
// Bad input.

std::string WriteTemp(const std::string& name, const std::vector<std::string>& lines) {
  return testing::WriteTempLines("parity_test_" + name, lines);
}
using testing::GoldenLines;

bool AnyErrorContains(const std::vector<CaseReport>& reports, const std::string& text) {
  for (const CaseReport& r : reports) {
    for (const std::string& m : r.input_errors.messages()) {
      if (m.find(text) != std::string::npos) return true;
    }
  }
  return false;
}

bool AllOk(const std::vector<CaseReport>& reports) {
  for (const CaseReport& r : reports) {
    if (!r.ok()) return false;
  }
  return true;
}

TEST(ParityBadInput, TruncatedFileIsAnErrorNamingFileAndLine) {
  std::vector<std::string> lines = GoldenLines("normal_zero.jsonl", 30);
  ASSERT_EQ(lines.size(), 30u);
  lines.back().resize(lines.back().size() / 2);  // cut the last line in the middle
  const std::string path = WriteTemp("truncated.jsonl", lines);
  const auto reports = CheckGoldenFile(path);
  EXPECT_FALSE(AllOk(reports));
  EXPECT_TRUE(AnyErrorContains(reports, path + ":30: not valid JSON"));
  EXPECT_TRUE(AnyErrorContains(reports, "has no end line"));
}

TEST(ParityBadInput, MissingAndMistypedKeysAreNamed) {
  std::vector<std::string> lines = GoldenLines("normal_zero.jsonl", 6);
  ASSERT_EQ(lines.size(), 6u);
  auto step = nlohmann::json::parse(lines[2]);  // t = 2
  step.erase("hull");
  lines[2] = step.dump();
  step = nlohmann::json::parse(lines[3]);  // t = 3
  step["reward"] = "a string";
  lines[3] = step.dump();
  auto reset = nlohmann::json::parse(lines[0]);
  reset["terrain"]["terrain_y"].erase(5);
  lines[0] = reset.dump();
  const std::string path = WriteTemp("keys.jsonl", lines);
  const auto reports = CheckGoldenFile(path);
  ASSERT_FALSE(reports.empty());
  EXPECT_FALSE(AllOk(reports));
  EXPECT_TRUE(AnyErrorContains(reports, path + ":3: key 'hull': missing"));
  EXPECT_TRUE(AnyErrorContains(reports, path + ":4: key 'reward': expected a number"));
  EXPECT_TRUE(AnyErrorContains(reports, path + ":1: key 'terrain.terrain_y': expected 200"));
}

TEST(ParityBadInput, GarbageStrayLinesAndMissingFilesFailWithoutCrashing) {
  const std::string path =
      WriteTemp("garbage.jsonl",
                {"{\"type\":\"step\",\"t\":1}", "[1,2,3]", "{\"type\":\"x\"}", "\x01\x02 not json",
                 "{\"type\":\"rng\",\"seed\":-3}", "{\"type\":\"reset\",\"seed\":0}"});
  const auto reports = CheckGoldenFile(path);
  EXPECT_FALSE(AllOk(reports));
  EXPECT_TRUE(AnyErrorContains(reports, ":1: key 'type': a 'step' line outside an episode"));
  EXPECT_TRUE(AnyErrorContains(reports, ":2: expected an object with key 'type'"));
  EXPECT_TRUE(AnyErrorContains(reports, ":3: key 'type': unknown line type 'x'"));
  EXPECT_TRUE(AnyErrorContains(reports, ":4: not valid JSON"));
  EXPECT_TRUE(AnyErrorContains(reports, ":5: key 'seed': expected a non-negative integer"));
  EXPECT_TRUE(AnyErrorContains(reports, ":6: key 'hardcore': missing"));

  const auto missing = CheckGoldenFile(::testing::TempDir() + "/no_such_golden_file.jsonl");
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_FALSE(missing[0].ok());
  EXPECT_TRUE(AnyErrorContains(missing, "cannot open"));
}

// ---------------------------------------------------------------------------
// A changed recording.

// A trajectory that differs from the recording is a failure, and the report
// says at which step it starts: here the recorded action of step 40 is
// changed, so our trajectory (stepped with it) leaves the recording there,
// while the formulas (recomputed from the recorded state) still hold.
TEST(ParityProgram, ADifferentActionMakesTheTrajectoryDifferFromThatStep) {
  std::vector<std::string> lines = GoldenLines("normal_random.jsonl", 2000);
  size_t end = 1;
  while (end < lines.size() && nlohmann::json::parse(lines[end])["type"] != "end") ++end;
  ASSERT_LT(end, lines.size());
  lines.resize(end + 1);  // the first episode
  auto step = nlohmann::json::parse(lines[40]);
  ASSERT_EQ(step["t"], 40);
  step["action"][0] = -step["action"][0].get<double>();
  lines[40] = step.dump();
  const auto reports = CheckGoldenFile(WriteTemp("other_action.jsonl", lines));
  ASSERT_EQ(reports.size(), 1u);
  const CaseReport& r = reports[0];
  EXPECT_FALSE(r.ok());
  ASSERT_TRUE(r.episode.has_value());
  EXPECT_EQ(r.episode->trajectory.first_mismatch, 40) << Describe(r);
  for (const CheckGroup& g : r.groups) {
    if (g.name() == "trajectory") {
      EXPECT_GT(g.mismatches(), 0);
    } else if (g.name() != "policy") {  // the random policy's recomputed action differs too
      EXPECT_TRUE(g.ok()) << g.name() << ": " << Describe(r);
    }
  }
  EXPECT_NE(Describe(r).find("first differs at step 40"), std::string::npos) << Describe(r);
}

}  // namespace
}  // namespace strider::parity
