#include "app/unit_referee.h"

#include "worker/unit_evaluator.h"

namespace strider::app {

coordinator::UnitReferee MakeUnitReferee() {
  return [](const config::EsConfig& config, const wire::WorkUnit& unit) {
    worker::UnitEvaluator evaluator(config);
    return evaluator.Evaluate(unit, worker::SnapshotFromWire(unit.data()));
  };
}

}  // namespace strider::app
