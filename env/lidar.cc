#include "env/lidar.h"

#include <cmath>

#include "env/bodies.h"
#include "env/constants.h"

namespace strider::env {
namespace {

class ClosestTerrainHit : public b2RayCastCallback {
 public:
  float ReportFixture(b2Fixture* fixture, const b2Vec2& /*point*/, const b2Vec2& /*normal*/,
                      float fraction) override {
    if ((fixture->GetFilterData().categoryBits & kTerrainCategory) == 0) return -1.0f;
    fraction_ = fraction;
    return fraction;  // clip the ray: later hits can only be closer
  }
  float fraction() const { return fraction_; }

 private:
  float fraction_ = 1.0f;
};

// sin and cos of the ray angles, computed once in double as the reference does.
struct RayDirections {
  double sin[kLidarRays];
  double cos[kLidarRays];
  RayDirections() {
    for (int k = 0; k < kLidarRays; ++k) {
      sin[k] = std::sin(1.5 * k / 10.0);
      cos[k] = std::cos(1.5 * k / 10.0);
    }
  }
};

}  // namespace

Lidar CastLidar(const b2World& world, b2Vec2 origin) {
  static const RayDirections kDirections;
  Lidar out{};
  for (int k = 0; k < kLidarRays; ++k) {
    const b2Vec2 end(static_cast<float>(origin.x + kDirections.sin[k] * kLidarRange),
                     static_cast<float>(origin.y - kDirections.cos[k] * kLidarRange));
    ClosestTerrainHit hit;
    world.RayCast(&hit, origin, end);
    out[k] = hit.fraction();
  }
  return out;
}

}  // namespace strider::env
