#include "render/image.h"

#include <cairo.h>

namespace strider::render {

Status WritePng(const RgbImage& image, const std::string& path) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return Status::IoError("cannot allocate a " + std::to_string(image.width) + "x" +
                           std::to_string(image.height) + " image for " + path);
  }
  cairo_surface_flush(s);
  unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < image.height; ++y) {
    auto* row = reinterpret_cast<uint32_t*>(data + static_cast<size_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const Rgb p = image.at(x, y);
      row[x] = (uint32_t{p.r} << 16) | (uint32_t{p.g} << 8) | p.b;
    }
  }
  cairo_surface_mark_dirty(s);
  const cairo_status_t st = cairo_surface_write_to_png(s, path.c_str());
  cairo_surface_destroy(s);
  if (st != CAIRO_STATUS_SUCCESS) {
    return Status::IoError("cannot write PNG " + path + ": " + cairo_status_to_string(st) +
                           "; check that its folder exists and is writable");
  }
  return Status::Ok();
}

StatusOr<RgbImage> ReadPng(const std::string& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  if (const cairo_status_t st = cairo_surface_status(s); st != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    const std::string what = "cannot read PNG " + path + ": " + cairo_status_to_string(st);
    return st == CAIRO_STATUS_FILE_NOT_FOUND ? Status::NotFound(what) : Status::CorruptData(what);
  }
  const cairo_format_t f = cairo_image_surface_get_format(s);
  if (f != CAIRO_FORMAT_RGB24 && f != CAIRO_FORMAT_ARGB32) {
    cairo_surface_destroy(s);
    return Status::CorruptData("PNG " + path + " is not an 8-bit colour image");
  }
  RgbImage img(cairo_image_surface_get_width(s), cairo_image_surface_get_height(s));
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < img.height; ++y) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * stride);
    for (int x = 0; x < img.width; ++x) {
      const size_t i = (static_cast<size_t>(y) * img.width + x) * 3;
      img.rgb[i] = static_cast<uint8_t>(row[x] >> 16);
      img.rgb[i + 1] = static_cast<uint8_t>(row[x] >> 8);
      img.rgb[i + 2] = static_cast<uint8_t>(row[x]);
    }
  }
  cairo_surface_destroy(s);
  return img;
}

}  // namespace strider::render
