// An RGB image in memory (8 bits per channel, rows top to bottom, no padding),
// the one frame format every output of the renderer takes, and its PNG file
// form (written and read through Cairo).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/status.h"

namespace strider::render {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3 bytes

  RgbImage() = default;
  RgbImage(int w, int h) : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3) {}
  // Requires 0 <= x < width and 0 <= y < height (y = 0 is the top row).
  Rgb at(int x, int y) const {
    const size_t i = (static_cast<size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

// Writes `image` as an 8-bit RGB PNG; the error names the file.
Status WritePng(const RgbImage& image, const std::string& path);
// Reads a PNG (any format Cairo reads; alpha is dropped).
StatusOr<RgbImage> ReadPng(const std::string& path);

}  // namespace strider::render
