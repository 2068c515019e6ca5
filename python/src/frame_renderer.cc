#include "python/src/frame_renderer.h"

#include <algorithm>
#include <string>

#include "python/src/bindings.h"

namespace strider::python {

pybind11::array_t<uint8_t> FrameRenderer::Draw(const EnvSlot& slot, double scale) {
  if (!slot.started()) throw ResetNeeded("render() before reset(): call reset() first");
  if (!(scale > 0 && scale <= 4)) {
    throw pybind11::value_error("render scale " + std::to_string(scale) + ": must be in (0, 4]");
  }
  if (!renderer_ || scale_ != scale) {
    renderer_ = std::make_unique<render::SceneRenderer>(scale);
    scale_ = scale;
  }
  const render::RgbImage image =
      renderer_->Draw(slot.walker(), render::Overlay{.step = slot.episode_length(),
                                                     .ret = slot.episode_return(),
                                                     .policy = "strider (Python)"});
  pybind11::array_t<uint8_t> frame({image.height, image.width, 3});
  std::copy(image.rgb.begin(), image.rgb.end(), frame.mutable_data());
  return frame;
}

}  // namespace strider::python
