// Where on the course a walker is, and how its episode ended: the obstacle at
// the hull, the share of the course covered, and finished / fallen / timed
// out. Pure functions of a Terrain and the hull's state, for the table of
// where walkers fall (`strider evaluate`).
#pragma once

#include <vector>

#include "env/constants.h"
#include "env/terrain.h"

namespace strider::env {

// What the ground near a point of the course is: one of the three obstacles,
// or grass (plain ground: normal terrain, the start pad, between obstacles).
enum class CourseFeature { kGrass, kStump, kStairs, kPit };
inline constexpr int kNumCourseFeatures = 4;
const char* CourseFeatureName(CourseFeature feature);  // "grass", "stump", "stairs", "pit"

// The course's length: the finish line's x (SEMANTICS.md section 7), which
// the hull must pass to finish. The hull starts at kInitX = 4.67 m.
inline constexpr double kCourseLength = kFinishX;

// How far from the hull an obstacle still counts as at the hull: a leg's
// length (thigh + shin, 2 x 34/30 m), the farthest a foot reaches ahead of or
// behind the hull, where the walker trips or steps into a pit.
inline constexpr double kLegReach = 2 * kLegH;
// The hull's extent behind and ahead of its origin (the reference's HULL_POLY
// spans x = -30 .. +34 px), taken unrotated.
inline constexpr double kHullRear = 30.0 / kScale;
inline constexpr double kHullFront = 34.0 / kScale;

// One obstacle of a course with its x extent [x0, x1] (metres): a stump; a
// staircase (all its blocks); a pit (both walls and the gap between them).
struct CourseObstacle {
  CourseFeature feature = CourseFeature::kStump;
  double x0 = 0;
  double x1 = 0;
};

// The terrain's obstacles grouped as above, in course order (none on normal
// terrain).
std::vector<CourseObstacle> CourseObstacles(const Terrain& terrain);

// The obstacle at the hull whose origin is at `hull_x`: of the obstacles whose
// extent comes within kLegReach of the hull's [hull_x - kHullRear, hull_x +
// kHullFront], the nearest (distance 0 when they overlap; on a tie the one
// nearer the start); kGrass when there is none. So a hull that falls back
// off a stump it could not climb still counts as fallen at the stump.
CourseFeature ObstacleAt(const Terrain& terrain, double hull_x);

// Whether an obstacle of kind `feature` (of `obstacles`, CourseObstacles'
// list) has some of its extent within [hull_x - behind, hull_x + ahead]:
// what `strider mix` labels the states where a gate should pick its
// obstacle's expert.
bool FeatureNear(const std::vector<CourseObstacle>& obstacles, CourseFeature feature, double hull_x,
                 double behind, double ahead);

// The share of the course covered by a hull at `hull_x`: hull_x /
// kCourseLength, clamped to [0, 1] (a finished episode covers 1).
double CourseShare(double hull_x);

// How an episode ended.
enum class EpisodeEnd {
  kFinished,  // terminated past the finish line (hull x > kFinishX)
  kFallen,    // terminated by game over (the hull touched the ground) or hull x < 0: the -100 cases
  kTimedOut,  // not terminated: truncated by the time limit, or cut by a caller's step cap
};
const char* EpisodeEndName(EpisodeEnd end);  // "finished", "fallen", "timed_out"

// The end of an episode whose last step said `terminated`, with the walker's
// game_over() and the hull's x after that step. A fall on the finish line
// (both at once, reward -100) is a fall.
EpisodeEnd EndOf(bool terminated, bool game_over, double hull_x);

}  // namespace strider::env
