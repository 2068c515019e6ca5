// Frames of the Python environments: a slot's current state drawn by the
// project's renderer (render::SceneRenderer) as a (400*scale, 600*scale, 3)
// uint8 RGB array. One renderer is kept for the last scale asked for.
#pragma once

#include <cstdint>
#include <memory>

#include <pybind11/numpy.h>

#include "python/src/env_slot.h"
#include "render/scene.h"

namespace strider::python {

class FrameRenderer {
 public:
  // Throws ResetNeeded before the slot's first reset, ValueError for a scale
  // outside (0, 4].
  pybind11::array_t<uint8_t> Draw(const EnvSlot& slot, double scale);

 private:
  std::unique_ptr<render::SceneRenderer> renderer_;
  double scale_ = 0;
};

}  // namespace strider::python
