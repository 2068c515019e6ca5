// The 10 lidar rays (SEMANTICS.md section 10): from the hull origin, at
// 1.5*k/10 rad from straight down towards forward, 160/30 m long. Each ray
// reports the closest terrain hit (walker fixtures are ignored) as a fraction
// of its length, 1.0 when nothing is in range. The end point is computed in
// double and rounded to float, as the reference passes it to Box2D.
#pragma once

#include <Box2D/Box2D.h>

#include "env/observation.h"

namespace strider::env {

Lidar CastLidar(const b2World& world, b2Vec2 origin);

}  // namespace strider::env
