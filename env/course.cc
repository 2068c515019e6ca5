#include "env/course.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include "base/enum_names.h"

namespace strider::env {
namespace {

CourseFeature FeatureOf(ObstacleKind kind) {
  switch (kind) {
    case ObstacleKind::kStump:
      return CourseFeature::kStump;
    case ObstacleKind::kStair:
      return CourseFeature::kStairs;
    case ObstacleKind::kPitLeftWall:
    case ObstacleKind::kPitRightWall:
      return CourseFeature::kPit;
  }
  return CourseFeature::kGrass;
}

}  // namespace

const char* CourseFeatureName(CourseFeature feature) {
  static constexpr EnumName<CourseFeature> kNames[] = {
      {CourseFeature::kGrass, "grass"},
      {CourseFeature::kStump, "stump"},
      {CourseFeature::kStairs, "stairs"},
      {CourseFeature::kPit, "pit"},
  };
  return NameOf(kNames, feature);
}

std::vector<CourseObstacle> CourseObstacles(const Terrain& terrain) {
  // The polygons of one obstacle (a staircase's blocks, a pit's two walls)
  // share the terrain index they were created at, and come one after another.
  std::vector<CourseObstacle> out;
  int last_i = -1;
  for (const Obstacle& o : terrain.obstacles) {
    double x0 = o.vertices[0].x, x1 = o.vertices[0].x;
    for (const Point& p : o.vertices) {
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
    }
    if (!out.empty() && o.i == last_i) {
      out.back().x0 = std::min(out.back().x0, x0);
      out.back().x1 = std::max(out.back().x1, x1);
    } else {
      out.push_back(CourseObstacle{FeatureOf(o.kind), x0, x1});
    }
    last_i = o.i;
  }
  return out;
}

CourseFeature ObstacleAt(const Terrain& terrain, double hull_x) {
  CourseFeature best = CourseFeature::kGrass;
  double best_gap = std::numeric_limits<double>::infinity();
  for (const CourseObstacle& o : CourseObstacles(terrain)) {
    const double gap = std::max({o.x0 - (hull_x + kHullFront), (hull_x - kHullRear) - o.x1, 0.0});
    if (gap <= kLegReach && gap < best_gap) {
      best = o.feature;
      best_gap = gap;
    }
  }
  return best;
}

bool FeatureNear(const std::vector<CourseObstacle>& obstacles, CourseFeature feature, double hull_x,
                 double behind, double ahead) {
  for (const CourseObstacle& o : obstacles) {
    if (o.feature == feature && o.x1 >= hull_x - behind && o.x0 <= hull_x + ahead) return true;
  }
  return false;
}

double CourseShare(double hull_x) { return std::clamp(hull_x / kCourseLength, 0.0, 1.0); }

const char* EpisodeEndName(EpisodeEnd end) {
  static constexpr EnumName<EpisodeEnd> kNames[] = {
      {EpisodeEnd::kFinished, "finished"},
      {EpisodeEnd::kFallen, "fallen"},
      {EpisodeEnd::kTimedOut, "timed_out"},
  };
  return NameOf(kNames, end);
}

EpisodeEnd EndOf(bool terminated, bool game_over, double hull_x) {
  if (!terminated) return EpisodeEnd::kTimedOut;
  if (game_over || hull_x < 0) return EpisodeEnd::kFallen;
  return EpisodeEnd::kFinished;
}

}  // namespace strider::env
