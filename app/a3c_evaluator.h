// The A3C parameter server's evaluation: the noise-free policy (the mean
// network, run as an ES policy by worker::EpisodeRunner, with the config's
// input transform) on the validation seeds ValidationEnvSeed(0..eval_episodes-1)
// with the true reward on the unmodified terrain, as `strider evaluate` runs
// a checkpoint (on test seeds).
#pragma once

#include "coordinator/a3c_server.h"

namespace strider::app {

coordinator::A3cEvaluator MakeA3cEvaluator();

}  // namespace strider::app
