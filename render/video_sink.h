// Where rendered frames go: an animation file, written one frame at a time.
// OpenVideo picks the writer from the file's extension: .gif (GifWriter) or
// .mp4 (Mp4Pipe, through the ffmpeg program).
#pragma once

#include <memory>
#include <string>

#include "base/status.h"
#include "render/image.h"

namespace strider::render {

class VideoSink {
 public:
  virtual ~VideoSink() = default;
  // Appends a frame of the size given when the sink was opened.
  virtual Status Add(const RgbImage& frame) = 0;
  // Completes the file; call once, after the last Add. A sink destroyed
  // without Finish leaves an incomplete file.
  virtual Status Finish() = 0;
};

// A sink for `path` (.gif or .mp4) of width x height frames, each shown for
// `frame_seconds`. The error says which extensions work.
StatusOr<std::unique_ptr<VideoSink>> OpenVideo(const std::string& path, int width, int height,
                                               double frame_seconds);

}  // namespace strider::render
