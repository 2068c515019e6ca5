#include "render/scene.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Box2D/Box2D.h>

#include "env/bodies.h"
#include "env/constants.h"
#include "render/colors.h"

namespace strider::render {
namespace {

using env::kScale;
using env::kViewportH;
using env::kViewportW;

void SetColor(cairo_t* cr, Rgb c) {
  cairo_set_source_rgb(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0);
}

// Lines one viewport pixel wide whatever the output scale.
void SetLineWidth(cairo_t* cr) {
  double w = 1, unused = 0;
  cairo_device_to_user_distance(cr, &w, &unused);
  cairo_set_line_width(cr, std::abs(w));
}

// Fills the closed path with `fill`, then strokes it with `outline`.
void FillAndStroke(cairo_t* cr, Rgb fill, Rgb outline) {
  cairo_close_path(cr);
  SetColor(cr, fill);
  cairo_fill_preserve(cr);
  SetColor(cr, outline);
  cairo_stroke(cr);
}

// Each polygon fixture of `body`, transformed by the body's pose.
void DrawBody(cairo_t* cr, const Camera& cam, const b2Body& body, Rgb fill, Rgb outline) {
  const b2Transform& xf = body.GetTransform();
  for (const b2Fixture* f = body.GetFixtureList(); f != nullptr; f = f->GetNext()) {
    if (f->GetType() != b2Shape::e_polygon) continue;
    const auto* poly = static_cast<const b2PolygonShape*>(f->GetShape());
    for (int k = 0; k < poly->m_count; ++k) {
      const b2Vec2 p = b2Mul(xf, poly->m_vertices[k]);
      (k == 0 ? cairo_move_to : cairo_line_to)(cr, cam.px(p.x), cam.py(p.y));
    }
    FillAndStroke(cr, fill, outline);
  }
}

void DrawClouds(cairo_t* cr, const env::Terrain& t, const Camera& cam) {
  // Clouds move at half the camera's speed: drawn at x - scroll / 2.
  const double half = cam.scroll / 2;
  SetColor(cr, colors::kCloud);
  for (const env::Cloud& c : t.clouds) {
    if (c.x2 < half || c.x1 > half + kViewportW / kScale) continue;
    for (size_t k = 0; k < c.poly.size(); ++k) {
      const double x = (c.poly[k].x - half) * kScale, y = cam.py(c.poly[k].y);
      (k == 0 ? cairo_move_to : cairo_line_to)(cr, x, y);
    }
    cairo_close_path(cr);
    cairo_fill(cr);
  }
}

void DrawTerrain(cairo_t* cr, const env::Terrain& t, const Camera& cam) {
  // The 199 terrain_poly quads [(x_i, y_i), (x_i+1, y_i+1), (x_i+1, 0), (x_i, 0)]
  // as one path: all have the same orientation, so their union fills without
  // the hairline seams that separately antialiased neighbours would leave.
  for (int i = 0; i + 1 < env::kTerrainLength; ++i) {
    if (t.x[i + 1] < cam.scroll || t.x[i] > cam.scroll + kViewportW / kScale) continue;
    cairo_move_to(cr, cam.px(t.x[i]), cam.py(t.y[i]));
    cairo_line_to(cr, cam.px(t.x[i + 1]), cam.py(t.y[i + 1]));
    cairo_line_to(cr, cam.px(t.x[i + 1]), cam.py(0));
    cairo_line_to(cr, cam.px(t.x[i]), cam.py(0));
    cairo_close_path(cr);
  }
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  SetColor(cr, colors::kTerrainFill);
  cairo_fill(cr);
}

void DrawLidar(cairo_t* cr, const env::BipedalWalker& walker, const Camera& cam) {
  const b2Vec2 o = walker.bodies().hull->GetPosition();
  const env::Lidar lidar = walker.CastLidarFrom(o.x, o.y);
  SetColor(cr, colors::kLidar);
  for (int k = 0; k < env::kLidarRays; ++k) {
    const double a = 1.5 * k / 10.0;
    const double f = lidar[k];
    const double x = o.x + f * std::sin(a) * env::kLidarRange;
    const double y = o.y - f * std::cos(a) * env::kLidarRange;
    cairo_move_to(cr, cam.px(o.x), cam.py(o.y));
    cairo_line_to(cr, cam.px(x), cam.py(y));
    cairo_stroke(cr);
  }
}

void DrawEdgesAndObstacles(cairo_t* cr, const env::Terrain& t, const Camera& cam) {
  for (int i = 0; i + 1 < env::kTerrainLength; ++i) {
    if (t.x[i + 1] < cam.scroll || t.x[i] > cam.scroll + kViewportW / kScale) continue;
    SetColor(cr, i % 2 == 0 ? colors::kTerrainEdgeEven : colors::kTerrainEdgeOdd);
    cairo_move_to(cr, cam.px(t.x[i]), cam.py(t.y[i]));
    cairo_line_to(cr, cam.px(t.x[i + 1]), cam.py(t.y[i + 1]));
    cairo_stroke(cr);
  }
  for (const env::Obstacle& ob : t.obstacles) {
    for (size_t k = 0; k < ob.vertices.size(); ++k) {
      (k == 0 ? cairo_move_to : cairo_line_to)(cr, cam.px(ob.vertices[k].x),
                                               cam.py(ob.vertices[k].y));
    }
    FillAndStroke(cr, colors::kObstacleFill, colors::kObstacleOutline);
  }
}

void DrawFlag(cairo_t* cr, const Camera& cam) {
  // In the reference's pixels (y up): pole from TERRAIN_HEIGHT * SCALE to 50 px
  // above it at x = 3 * TERRAIN_STEP * SCALE, a 25x10 px pennant at its top.
  const double x = cam.px(3 * env::kTerrainStep);
  const double y1 = cam.py(env::kTerrainHeight);
  const double y2 = y1 - 50;
  SetColor(cr, colors::kBlack);
  cairo_move_to(cr, x, y1);
  cairo_line_to(cr, x, y2);
  cairo_stroke(cr);
  cairo_move_to(cr, x, y2);
  cairo_line_to(cr, x, y2 + 10);
  cairo_line_to(cr, x + 25, y2 + 5);
  FillAndStroke(cr, colors::kFlag, colors::kBlack);
}

void DrawOverlay(cairo_t* cr, const Overlay& o) {
  char text[256];
  std::snprintf(text, sizeof text, "step %d   return %.1f   %s", o.step, o.ret, o.policy.c_str());
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 13);
  SetColor(cr, colors::kBlack);
  cairo_move_to(cr, 8, 18);
  cairo_show_text(cr, text);
}

}  // namespace

double Camera::px(double x) const { return (x - scroll) * kScale; }
double Camera::py(double y) const { return kViewportH - y * kScale; }

Camera Camera::Following(const env::BipedalWalker& walker) {
  return Camera{walker.bodies().hull->GetPosition().x - kViewportW / kScale / 5};
}

SceneRenderer::SceneRenderer(double scale)
    : scale_(std::clamp(scale, 0.05, 4.0)),
      width_(std::max(1, static_cast<int>(std::lround(kViewportW * scale_)))),
      height_(std::max(1, static_cast<int>(std::lround(kViewportH * scale_)))),
      surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_, height_)),
      cr_(cairo_create(surface_)) {}

SceneRenderer::~SceneRenderer() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

RgbImage SceneRenderer::Draw(const env::BipedalWalker& walker, const Overlay& overlay) {
  cairo_t* cr = cr_;
  cairo_save(cr);
  cairo_scale(cr, static_cast<double>(width_) / kViewportW,
              static_cast<double>(height_) / kViewportH);
  SetLineWidth(cr);
  const Camera cam = Camera::Following(walker);
  const env::Terrain& terrain = walker.terrain();

  SetColor(cr, colors::kSky);
  cairo_rectangle(cr, 0, 0, kViewportW, kViewportH);
  cairo_fill(cr);
  DrawClouds(cr, terrain, cam);
  DrawTerrain(cr, terrain, cam);
  DrawLidar(cr, walker, cam);
  DrawEdgesAndObstacles(cr, terrain, cam);
  const env::WalkerBodies& b = walker.bodies();
  // env.legs order: thigh L, shin L, thigh R, shin R; the hull last, on top.
  for (int k = 0; k < 4; ++k) {
    const bool left = k < 2;
    DrawBody(cr, cam, *b.legs[k], left ? colors::kLeftLegFill : colors::kRightLegFill,
             left ? colors::kLeftLegOutline : colors::kRightLegOutline);
  }
  DrawBody(cr, cam, *b.hull, colors::kHullFill, colors::kHullOutline);
  DrawFlag(cr, cam);
  DrawOverlay(cr, overlay);
  cairo_restore(cr);

  cairo_surface_flush(surface_);
  RgbImage img(width_, height_);
  const unsigned char* data = cairo_image_surface_get_data(surface_);
  const int stride = cairo_image_surface_get_stride(surface_);
  for (int y = 0; y < height_; ++y) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * stride);
    uint8_t* out = img.rgb.data() + static_cast<size_t>(y) * width_ * 3;
    for (int x = 0; x < width_; ++x) {
      out[3 * x] = static_cast<uint8_t>(row[x] >> 16);
      out[3 * x + 1] = static_cast<uint8_t>(row[x] >> 8);
      out[3 * x + 2] = static_cast<uint8_t>(row[x]);
    }
  }
  return img;
}

}  // namespace strider::render
