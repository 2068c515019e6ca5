// The parity checker (parity/parity.h) on the reference's golden files: every
// exact check passes on every case and step, mass data is within tolerance,
// and the open-loop replay stays within bounds measured on these files
// (docs/parity.md explains each bound). Also: bad input fails cleanly, and the
// `strider parity` program's exit code reports an exact mismatch.
#include "parity/parity.h"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "parity/parity_format.h"
#include "tests/golden.h"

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
    EXPECT_TRUE(r.tolerance_failures.empty());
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
// Episodes: formulas on every step, mass tolerance, replay bounds.

class ParityEpisodes : public ::testing::TestWithParam<const char*> {};

TEST_P(ParityEpisodes, FormulasOnEveryStepMassWithinToleranceReplayWithinBounds) {
  const std::string name = GetParam();
  const std::vector<CaseReport> reports = CheckGoldenFile(testing::GoldenPath(name));
  ASSERT_EQ(reports.size(), 7u) << "seeds 0..6 expected in " << name;
  const bool zero = name.find("_zero") != std::string::npos;
  const bool random = name.find("_random") != std::string::npos;
  for (size_t k = 0; k < reports.size(); ++k) {
    const CaseReport& r = reports[k];
    SCOPED_TRACE(Describe(r));
    ASSERT_TRUE(r.ok());
    ASSERT_TRUE(r.episode.has_value());
    const EpisodeMeasures& e = *r.episode;
    const ReplayMeasures& m = e.replay;
    EXPECT_EQ(e.seed, static_cast<int64_t>(k));
    // Every recorded step had its observation, reward and flags recomputed.
    EXPECT_GT(e.formula_steps, 0);
    EXPECT_EQ(e.formula_steps, m.ref_steps);

    // Mass data: 2.4.1 vs 2.3 differ in the last bits only (measured: mass
    // and inertia 3.3e-7 relative, centre 6e-8 m).
    EXPECT_GE(e.mass_rel_error, 0);
    EXPECT_LE(e.mass_rel_error, EpisodeMeasures::kMassTolerance);
    EXPECT_LE(e.center_abs_error, EpisodeMeasures::kMassTolerance);

    // Right after reset (one internal zero-action step, no contact solved
    // yet): measured at most 9.5e-7 state and 1.9e-6 observation drift.
    EXPECT_LE(m.reset_state_drift, 1e-5);
    EXPECT_LE(m.reset_obs_drift, 1e-5);

    if (random) {
      // Random torques on step 1: Box2D 2.3 lets a joint whose limit was
      // inactive overshoot it within the step (up to 0.84 rad in the golden
      // data), 2.4.1's speculative limit does not; observed obs drift up to
      // 1.6 (knee angle) but the hull stays within 3.3e-2 m over 10 steps.
      EXPECT_LE(m.step1_drift, 2.5);
      EXPECT_LE(m.steps1_10_hull_x_drift, 0.1);
    } else {
      // Zero action on step 1 (zero and heuristic policies): the first step
      // that solves foot contacts; measured 3.5e-2..3.6e-2 obs drift in every
      // episode, hull x within 8.5e-5 m over 10 steps.
      EXPECT_LE(m.step1_drift, 0.05);
      EXPECT_LE(m.steps1_10_drift, 0.05);
      EXPECT_LE(m.steps1_10_hull_x_drift, 1e-3);
      // Drift past 0.1 (a contact flag flipping, mostly) came at t = 11..12
      // for zero and t = 51 for heuristic in every episode.
      EXPECT_TRUE(m.first_over_1e1 == 0 || m.first_over_1e1 >= (zero ? 8 : 30)) << m.first_over_1e1;
    }
    if (zero) {
      // The zero policy falls after 111..122 steps; measured length
      // differences up to 5 steps and return differences up to 0.26.
      EXPECT_TRUE(m.our_terminated);
      EXPECT_LE(std::abs(m.our_steps - m.ref_steps), 8);
      EXPECT_LE(std::abs(m.our_return - m.ref_return), 1.0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Golden, ParityEpisodes,
                         ::testing::Values("normal_zero.jsonl", "normal_random.jsonl",
                                           "normal_heuristic.jsonl", "hardcore_zero.jsonl",
                                           "hardcore_random.jsonl", "hardcore_heuristic.jsonl"),
                         FileStem);

// ---------------------------------------------------------------------------
// Bad input.

std::vector<std::string> GoldenLines(const std::string& name, size_t n) {
  std::ifstream in(testing::GoldenPath(name));
  std::vector<std::string> out;
  std::string line;
  while (out.size() < n && std::getline(in, line)) out.push_back(line);
  return out;
}

std::string WriteTemp(const std::string& name, const std::vector<std::string>& lines) {
  const std::string path = ::testing::TempDir() + "/parity_test_" + name;
  std::ofstream out(path, std::ios::trunc);
  for (const std::string& l : lines) out << l << "\n";
  return path;
}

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
// The real program.

int RunStrider(const std::string& args) {
  const std::string cmd = std::string(STRIDER_BINARY) + " parity " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ParityProgram, ExitsZeroOnAGoldenFileAndNonZeroOnATamperedCopy) {
  const std::string golden = testing::GoldenPath("hardcore_zero.jsonl");
  EXPECT_EQ(RunStrider("--quiet " + golden), 0);

  // One observation entry of one step line changed by one float32 ulp.
  std::vector<std::string> lines = GoldenLines("hardcore_zero.jsonl", 117);
  ASSERT_EQ(lines.size(), 117u);
  auto step = nlohmann::json::parse(lines[10]);
  ASSERT_EQ(step["type"], "step");
  const float v = static_cast<float>(step["obs"][5].get<double>());
  step["obs"][5] = static_cast<double>(std::nextafter(v, 1.0f));
  lines[10] = step.dump();
  const std::string tampered = WriteTemp("tampered.jsonl", lines);
  EXPECT_EQ(RunStrider("--quiet " + tampered), 1);
  // And the untampered first episode alone still passes.
  lines = GoldenLines("hardcore_zero.jsonl", 117);
  EXPECT_EQ(RunStrider(WriteTemp("untampered.jsonl", lines)), 0);
}

}  // namespace
}  // namespace strider::parity
