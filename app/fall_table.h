// How the episodes of an evaluation ended, as `strider evaluate` reports
// them: finished, timed out or fallen; each fall (and time-out) by the
// obstacle at the hull where it happened (env/course.h); and the share of
// the course covered.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "env/course.h"
#include "worker/episode_runner.h"

namespace strider::app {

struct EndTally {
  int episodes = 0;
  int finished = 0;
  int timed_out = 0;
  int fallen = 0;
  std::array<int, env::kNumCourseFeatures> falls_at{};     // index: env::CourseFeature
  std::array<int, env::kNumCourseFeatures> timeouts_at{};  // where time-outs stopped
  double course_share = 0;  // mean of env::CourseShare(final hull x) over the episodes
};

EndTally TallyEnds(const std::vector<worker::EpisodeOutcome>& outcomes);

// Text lines: the ends and the course covered; with `hardcore`, then the
// table of falls and time-outs by obstacle, one row per kind:
//   "  stump          3    60.0%         1"
std::string FormatEndTally(const EndTally& tally, bool hardcore);

}  // namespace strider::app
