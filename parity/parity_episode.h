// Parity of one recorded episode (a reset line, its step lines, an end line):
//   exact      terrain, RNG, bodies, joints and the pre-step state of our
//              environment on the episode's seed; the observation, reward and
//              termination recomputed from the RECORDED state of every step;
//              the policy's actions recomputed from the recorded observations;
//   tolerance  mass data within 1e-6 (Box2D 2.4.1 computes it differently);
//   measured   an open-loop replay of the recorded actions (parity_replay.h).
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
