// The ES coordinator's own evaluator of a unit (coordinator::UnitReferee):
// what settles a disagreement between two workers' results when a run
// verifies (config verify > 0). The same UnitEvaluator the workers run, so
// its result is the true one, bit for bit.
#pragma once

#include "coordinator/es_coordinator.h"

namespace strider::app {

coordinator::UnitReferee MakeUnitReferee();

}  // namespace strider::app
