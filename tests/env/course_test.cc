// env/course.h: the obstacle at the hull on hand-made and generated courses,
// how episodes end, and real episodes of scripted policies on courses built
// so that they fall at one kind of obstacle.
#include "env/course.h"

#include <array>
#include <utility>

#include <gtest/gtest.h>

#include "env/episode.h"
#include "env/scripted_policy.h"
#include "env/walker.h"

namespace strider::env {
namespace {

constexpr double kStep = kTerrainStep;

// A box obstacle polygon from x0 to x1 (metres), as the generator orders them.
Obstacle Box(ObstacleKind kind, int i, int step, double x0, double x1) {
  return Obstacle{kind, i, step, {Point{x0, 5}, Point{x1, 5}, Point{x1, 4}, Point{x0, 4}}};
}

// A stump over points 30..31, a staircase of 3 blocks over 50..62, a pit
// whose walls are at 80..81 and 83..84.
Terrain HandMadeCourse() {
  Terrain t;
  t.hardcore = true;
  t.obstacles.push_back(Box(ObstacleKind::kStump, 30, 0, 30 * kStep, 31 * kStep));
  for (int s = 0; s < 3; ++s) {
    t.obstacles.push_back(
        Box(ObstacleKind::kStair, 50, s, (50 + 4 * s) * kStep, (54 + 4 * s) * kStep));
  }
  t.obstacles.push_back(Box(ObstacleKind::kPitLeftWall, 80, 0, 80 * kStep, 81 * kStep));
  t.obstacles.push_back(Box(ObstacleKind::kPitRightWall, 80, 0, 83 * kStep, 84 * kStep));
  return t;
}

TEST(Course, ObstaclesGroupStaircasesAndPitWalls) {
  const std::vector<CourseObstacle> o = CourseObstacles(HandMadeCourse());
  ASSERT_EQ(o.size(), 3u);
  EXPECT_EQ(o[0].feature, CourseFeature::kStump);
  EXPECT_EQ(o[1].feature, CourseFeature::kStairs);
  EXPECT_DOUBLE_EQ(o[1].x0, 50 * kStep);
  EXPECT_DOUBLE_EQ(o[1].x1, 62 * kStep);
  EXPECT_EQ(o[2].feature, CourseFeature::kPit);
  EXPECT_DOUBLE_EQ(o[2].x0, 80 * kStep);
  EXPECT_DOUBLE_EQ(o[2].x1, 84 * kStep);
}

TEST(Course, ObstacleAtTheHullIsTheNearestWithinALegsReach) {
  const Terrain t = HandMadeCourse();
  EXPECT_EQ(ObstacleAt(t, 30.5 * kStep), CourseFeature::kStump);  // over it
  // Behind it, the hull's rear within a leg's reach; ahead of it, its front.
  EXPECT_EQ(ObstacleAt(t, 31 * kStep + kHullRear + kLegReach - 0.01), CourseFeature::kStump);
  EXPECT_EQ(ObstacleAt(t, 31 * kStep + kHullRear + kLegReach + 0.01), CourseFeature::kGrass);
  EXPECT_EQ(ObstacleAt(t, 30 * kStep - kHullFront - kLegReach + 0.01), CourseFeature::kStump);
  EXPECT_EQ(ObstacleAt(t, 30 * kStep - kHullFront - kLegReach - 0.01), CourseFeature::kGrass);
  EXPECT_EQ(ObstacleAt(t, 10 * kStep), CourseFeature::kGrass);   // the start pad
  EXPECT_EQ(ObstacleAt(t, 56 * kStep), CourseFeature::kStairs);  // on the second block
  EXPECT_EQ(ObstacleAt(t, 82 * kStep), CourseFeature::kPit);     // in the gap
  EXPECT_EQ(ObstacleAt(t, 84 * kStep + 2.0), CourseFeature::kPit);
  EXPECT_EQ(ObstacleAt(t, -1.0), CourseFeature::kGrass);  // left the map
  // Between the staircase (ends at 62) and a pit from 70, the nearer wins.
  Terrain close = t;
  close.obstacles.back() = Box(ObstacleKind::kPitRightWall, 70, 0, 73 * kStep, 74 * kStep);
  close.obstacles[close.obstacles.size() - 2] =
      Box(ObstacleKind::kPitLeftWall, 70, 0, 70 * kStep, 71 * kStep);
  EXPECT_EQ(ObstacleAt(close, 63 * kStep), CourseFeature::kStairs);
  EXPECT_EQ(ObstacleAt(close, 69 * kStep), CourseFeature::kPit);
}

TEST(Course, NormalTerrainIsAllGrass) {
  const Terrain t = GenerateTerrain(3, false);
  for (double x = 0; x < kCourseLength; x += 1.0)
    EXPECT_EQ(ObstacleAt(t, x), CourseFeature::kGrass);
}

TEST(Course, GeneratedCoursesHaveEveryKindWhereTheGeneratorPutIt) {
  const Terrain t = GenerateTerrain(0, true);
  for (const CourseObstacle& o : CourseObstacles(t)) {
    EXPECT_LT(o.x0, o.x1);
    EXPECT_EQ(ObstacleAt(t, (o.x0 + o.x1) / 2), o.feature) << CourseFeatureName(o.feature);
  }
}

TEST(Course, ShareIsTheHullsXOverTheCourseClamped) {
  EXPECT_DOUBLE_EQ(kCourseLength, (kTerrainLength - kTerrainGrass) * kStep);
  EXPECT_DOUBLE_EQ(CourseShare(kCourseLength / 2), 0.5);
  EXPECT_EQ(CourseShare(-3.0), 0.0);
  EXPECT_EQ(CourseShare(kCourseLength + 0.2), 1.0);
}

TEST(Course, EndOfAnEpisode) {
  EXPECT_EQ(EndOf(true, false, kCourseLength + 0.1), EpisodeEnd::kFinished);
  EXPECT_EQ(EndOf(true, true, 30.0), EpisodeEnd::kFallen);
  EXPECT_EQ(EndOf(true, false, -0.01), EpisodeEnd::kFallen);               // left the map
  EXPECT_EQ(EndOf(true, true, kCourseLength + 0.1), EpisodeEnd::kFallen);  // reward -100
  EXPECT_EQ(EndOf(false, false, 30.0), EpisodeEnd::kTimedOut);
}

struct Ending {
  EpisodeEnd end;
  CourseFeature at;
};

// One episode of `kind` on `options`; how and where it ended.
Ending Play(ScriptedPolicyKind kind, const WalkerOptions& options, uint64_t seed) {
  BipedalWalker walker(options);
  ScriptedPolicy policy(kind);
  const EpisodeResult e = RunEpisode(walker, seed, policy);
  return {EndOf(e.terminated, walker.game_over(), e.final_hull_x),
          ObstacleAt(walker.terrain(), e.final_hull_x)};
}

// The heuristic controller (written for normal terrain) falls at obstacles:
// on a course with only one kind, its falls are at that kind. (Some of its
// falls on stump courses are backwards, more than a leg's reach before a
// 2-step stump that stopped it: those count as grass.)
TEST(Course, HeuristicFallsAtTheOnlyKindOnTheCourse) {
  const std::pair<uint32_t, CourseFeature> kinds[] = {{kStumpBit, CourseFeature::kStump},
                                                      {kStairsBit, CourseFeature::kStairs},
                                                      {kPitBit, CourseFeature::kPit}};
  for (const auto& [bit, feature] : kinds) {
    SCOPED_TRACE(CourseFeatureName(feature));
    std::array<int, kNumCourseFeatures> falls{};
    int timeouts = 0;
    for (uint64_t seed = 0; seed < 20; ++seed) {
      const Ending e = Play(ScriptedPolicyKind::kHeuristic,
                            {.hardcore = true, .terrain = {.obstacles = bit}}, seed);
      if (e.end == EpisodeEnd::kFallen) ++falls[static_cast<size_t>(e.at)];
      if (e.end == EpisodeEnd::kTimedOut) ++timeouts;
    }
    const int fallen = falls[0] + falls[1] + falls[2] + falls[3];
    EXPECT_GE(fallen, 15);
    EXPECT_GE(4 * falls[static_cast<size_t>(feature)], 3 * fallen);
    EXPECT_EQ(falls[static_cast<size_t>(feature)] + falls[0], fallen);  // no other kind
    EXPECT_EQ(fallen + timeouts, 20);                                   // it finishes none
  }
}

TEST(Course, HeuristicFinishesNormalTerrain) {
  // As in the reference (episode_stats_seeds_0_199.jsonl): seed 3 passes the
  // finish line at step 1596; seed 21 is 1.3 m short of it at the time limit.
  EXPECT_EQ(Play(ScriptedPolicyKind::kHeuristic, {}, 3).end, EpisodeEnd::kFinished);
  EXPECT_EQ(Play(ScriptedPolicyKind::kHeuristic, {}, 21).end, EpisodeEnd::kTimedOut);
}

TEST(Course, ShortTimeLimitTimesOut) {
  const Ending e = Play(ScriptedPolicyKind::kHeuristic, {.max_episode_steps = 50}, 0);
  EXPECT_EQ(e.end, EpisodeEnd::kTimedOut);
  EXPECT_EQ(e.at, CourseFeature::kGrass);
}

}  // namespace
}  // namespace strider::env
