// The reference's scripted walking controller (BipedalWalkerHeuristics,
// SEMANTICS.md section 13): a three-state gait machine with PD control of hip
// and knee targets. It averages about 102 on normal terrain and about -60 on
// hardcore over seeds 0..199. Holds state across steps: Reset() per episode.
#pragma once

#include "env/observation.h"

namespace strider::env {

class HeuristicController {
 public:
  void Reset() { *this = HeuristicController(); }
  // The action for observation `s` (floats promoted to double, as in Python).
  Action Act(const Observation& s);

 private:
  enum State { kStayOnOneLeg = 1, kPutOtherDown = 2, kPushOff = 3 };
  State state_ = kStayOnOneLeg;
  int moving_leg_ = 0;
  int supporting_leg_ = 1;
  double supporting_knee_angle_ = 0.1;
};

}  // namespace strider::env
