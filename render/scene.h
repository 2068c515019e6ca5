// Draws one frame of a walker episode as the reference's render() does
// (Gymnasium bipedal_walker.py, render_mode "rgb_array"), headless, with Cairo:
// a 600x400 viewport (times `scale`) whose camera follows the hull
// (scroll = hull.x - VIEWPORT_W / SCALE / 5), in this order: sky, clouds (with
// half-speed parallax), terrain polygons, lidar rays, ground edges, obstacles,
// the four leg segments (left lighter than right) and the hull from their Box2D
// fixtures, the start flag, then a one-line text overlay (step, return, policy).
//
// One difference, on purpose: the reference draws one lidar ray per frame in a
// 100-frame cycle; this draws all ten on every frame, each to its hit point.
//
// Reads the walker only (const). Not thread-safe; one SceneRenderer per thread.
#pragma once

#include <string>

#include "env/walker.h"
#include "render/image.h"

struct _cairo;
struct _cairo_surface;

namespace strider::render {

struct Overlay {
  int step = 0;
  double ret = 0;
  std::string policy;  // the policy's name
};

// World metres -> viewport pixels (600x400, y down) for a camera at `scroll`.
struct Camera {
  double scroll = 0;
  double px(double x) const;
  double py(double y) const;
  // The reference's scroll for the walker's current hull position.
  static Camera Following(const env::BipedalWalker& walker);
};

class SceneRenderer {
 public:
  // Frames of 600*scale x 400*scale pixels (rounded); scale in (0, 4].
  explicit SceneRenderer(double scale = 1.0);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  // The walker's current state (after Reset or a Step). Requires a Reset.
  RgbImage Draw(const env::BipedalWalker& walker, const Overlay& overlay);

 private:
  double scale_;
  int width_;
  int height_;
  _cairo_surface* surface_;
  _cairo* cr_;
};

}  // namespace strider::render
