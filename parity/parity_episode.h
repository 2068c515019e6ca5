// Parity of one recorded episode (a reset line, its step lines, an end line),
// every check exact: terrain, RNG, bodies (mass data included), joints and
// the pre-step state of our environment on the episode's seed; the
// trajectory from reset(seed) with the recorded actions, every step
// (parity_trajectory.h); and, as the diagnostic that says where a trajectory
// mismatch starts, the observation, reward and termination recomputed from
// the RECORDED state of every step, and the policy's actions recomputed from
// the recorded observations.
#pragma once

#include <vector>

#include "parity/golden_json.h"
#include "parity/parity_report.h"

namespace strider::parity {

struct EpisodeLines {
  const GoldenLine* reset = nullptr;
  std::vector<const GoldenLine*> steps;
  const GoldenLine* end = nullptr;  // nullptr if the file ended (or a reset came) first
};

// Checks one episode into `report` (kind "episode", with episode measures).
void CheckEpisode(const EpisodeLines& lines, CaseReport& report);

}  // namespace strider::parity
