#include "app/fall_table.h"

#include <cstdio>

namespace strider::app {
namespace {

double Percent(int part, int whole) { return whole > 0 ? 100.0 * part / whole : 0.0; }

}  // namespace

EndTally TallyEnds(const std::vector<worker::EpisodeOutcome>& outcomes) {
  EndTally t;
  double share = 0;
  for (const worker::EpisodeOutcome& o : outcomes) {
    ++t.episodes;
    share += env::CourseShare(o.final_hull_x);
    const auto at = static_cast<size_t>(o.obstacle);
    switch (o.end) {
      case env::EpisodeEnd::kFinished:
        ++t.finished;
        break;
      case env::EpisodeEnd::kTimedOut:
        ++t.timed_out;
        ++t.timeouts_at[at];
        break;
      case env::EpisodeEnd::kFallen:
        ++t.fallen;
        ++t.falls_at[at];
        break;
    }
  }
  if (t.episodes > 0) t.course_share = share / t.episodes;
  return t;
}

std::string FormatEndTally(const EndTally& t, bool hardcore) {
  char line[256];
  std::snprintf(line, sizeof line,
                "ends: finished %d (%.1f%%), timed out %d (%.1f%%), fallen %d (%.1f%%); course "
                "covered %.1f%% (mean final hull x / %.2f m)\n",
                t.finished, Percent(t.finished, t.episodes), t.timed_out,
                Percent(t.timed_out, t.episodes), t.fallen, Percent(t.fallen, t.episodes),
                100.0 * t.course_share, env::kCourseLength);
  std::string out = line;
  if (!hardcore) return out;
  std::snprintf(line, sizeof line,
                "falls by the obstacle at the hull (the nearest within a leg's reach, %.2f m):\n"
                "  obstacle   falls  of falls  timeouts\n",
                env::kLegReach);
  out += line;
  for (env::CourseFeature f : {env::CourseFeature::kStump, env::CourseFeature::kStairs,
                               env::CourseFeature::kPit, env::CourseFeature::kGrass}) {
    const auto k = static_cast<size_t>(f);
    std::snprintf(line, sizeof line, "  %-8s %7d %8.1f%% %9d\n", env::CourseFeatureName(f),
                  t.falls_at[k], Percent(t.falls_at[k], t.fallen), t.timeouts_at[k]);
    out += line;
  }
  return out;
}

}  // namespace strider::app
