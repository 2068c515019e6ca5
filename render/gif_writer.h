// An animated GIF89a written with giflib, one frame at a time, looping forever.
//
// Palette: one fixed global 256-colour table for every frame, so no per-frame
// quantisation is needed. It holds the scene's 15 colours exactly
// (render/colors.h), then a 6x6x6 colour cube (levels 0, 51, ..., 255), then
// greys; each pixel maps to the nearest entry (squared RGB distance). The
// flat-coloured scene therefore comes out exact and only antialiased edges and
// text are approximated.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "render/video_sink.h"

struct GifFileType;

namespace strider::render {

class GifWriter : public VideoSink {
 public:
  // Creates `path`; frames are width x height, each shown `frame_seconds`
  // (GIF delays are in 1/100 s; rounding is carried over so the total is right).
  static StatusOr<std::unique_ptr<GifWriter>> Open(const std::string& path, int width, int height,
                                                   double frame_seconds);
  ~GifWriter() override;

  Status Add(const RgbImage& frame) override;
  Status Finish() override;

  // The palette index for a colour (exposed for tests).
  uint8_t IndexOf(Rgb c);
  static const std::array<Rgb, 256>& Palette();

 private:
  GifWriter(GifFileType* gif, std::string path, int width, int height, double frame_seconds);

  GifFileType* gif_;
  std::string path_;
  int width_, height_;
  double frame_centis_;
  double shown_centis_ = 0;  // exact time of the frames so far
  long long written_centis_ = 0;
  std::vector<uint8_t> row_;
  std::unordered_map<uint32_t, uint8_t> cache_;
};

}  // namespace strider::render
