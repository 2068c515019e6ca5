// Stands in for EnvPool's envpool/core/env.h when bench_envpool_walker
// compiles EnvPool's BipedalWalker alone (bench/envpool_walker.cc): the one
// declaration envpool/box2d/bipedal_walker_env.h needs from it.
#pragma once

#include <utility>

class RenderableEnv {
 public:
  virtual ~RenderableEnv() = default;
  virtual std::pair<int, int> RenderSize(int width, int height) const = 0;
  virtual void Render(int width, int height, int camera_id, unsigned char* rgb) = 0;
};
