// Terrain, clouds and initial force, bit-exact against golden/terrain.jsonl.
#include "env/terrain.h"

#include <gtest/gtest.h>

#include "tests/golden.h"

namespace strider::env {
namespace {

const char* MethodName(RngCall::Method m) {
  switch (m) {
    case RngCall::Method::kUniform:
      return "uniform";
    case RngCall::Method::kIntegers:
      return "integers";
    case RngCall::Method::kRandom:
      return "random";
  }
  return "?";
}

class TerrainGolden : public ::testing::Test {
 protected:
  void SetUp() override {
    cases_ = testing::ReadJsonLines(testing::GoldenPath("terrain.jsonl"));
    ASSERT_GE(cases_.size(), 60u) << "golden/terrain.jsonl not found beside the clone";
  }
  std::vector<nlohmann::json> cases_;
};

TEST_F(TerrainGolden, RngTraceMatchesCallByCall) {
  for (const auto& c : cases_) {
    Generator rng(c["seed"].get<uint64_t>());
    std::vector<RngCall> trace;
    GenerateTerrain(rng, c["hardcore"].get<bool>(), &trace);
    const auto& want = c["rng_trace"];
    ASSERT_EQ(trace.size(), want.size()) << c["variant"] << " seed " << c["seed"];
    for (size_t k = 0; k < trace.size(); ++k) {
      const auto& w = want[k];
      SCOPED_TRACE(w.dump());
      EXPECT_EQ(MethodName(trace[k].method), w[0].get<std::string>());
      EXPECT_EQ(trace[k].tag, w[4].get<std::string>());
      EXPECT_EQ(trace[k].value, w[3].get<double>());
      if (!w[1].is_null()) {
        EXPECT_EQ(trace[k].low, w[1].get<double>());
        EXPECT_EQ(trace[k].high, w[2].get<double>());
      }
    }
  }
}

TEST_F(TerrainGolden, ProfileObstaclesForceAndFinalStateAreBitExact) {
  for (const auto& c : cases_) {
    SCOPED_TRACE(c["variant"].get<std::string>() + " seed " + c["seed"].dump());
    Generator rng(c["seed"].get<uint64_t>());
    const Terrain t = GenerateTerrain(rng, c["hardcore"].get<bool>());
    for (int i = 0; i < kTerrainLength; ++i) {
      EXPECT_EQ(t.x[i], c["terrain_x"][i].get<double>()) << i;
      EXPECT_EQ(t.y[i], c["terrain_y"][i].get<double>()) << i;
    }
    EXPECT_EQ(t.init_force_x, c["init_force_x"].get<double>());
    const auto& obstacles = c["obstacles"];
    ASSERT_EQ(t.obstacles.size(), obstacles.size());
    for (size_t k = 0; k < obstacles.size(); ++k) {
      const auto& o = obstacles[k];
      EXPECT_EQ(ObstacleKindName(t.obstacles[k].kind), o["kind"].get<std::string>());
      EXPECT_EQ(t.obstacles[k].i, o["i"].get<int>());
      for (int v = 0; v < 4; ++v) {
        EXPECT_EQ(t.obstacles[k].vertices[v].x, o["input_vertices"][v][0].get<double>());
        EXPECT_EQ(t.obstacles[k].vertices[v].y, o["input_vertices"][v][1].get<double>());
      }
    }
    const auto& st = c["rng_state_after_reset"];
    EXPECT_EQ(rng.state().has_uint32, st["has_uint32"].get<int>() != 0);
    EXPECT_EQ(rng.state().uinteger, st["uinteger"].get<uint32_t>());
  }
}

TEST(Terrain, NormalTerrainHasNoObstacles) {
  for (uint64_t seed = 0; seed < 20; ++seed)
    EXPECT_TRUE(GenerateTerrain(seed, false).obstacles.empty());
}

TEST(Terrain, FirstObstacleStartsAtIndexTwenty) {
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const Terrain t = GenerateTerrain(seed, true);
    ASSERT_FALSE(t.obstacles.empty());
    EXPECT_EQ(t.obstacles.front().i, 20);
  }
}

}  // namespace
}  // namespace strider::env
