#include "render/video_sink.h"

#include <algorithm>
#include <cctype>

#include "render/gif_writer.h"
#include "render/mp4_pipe.h"

namespace strider::render {
namespace {

bool EndsWith(std::string s, const std::string& suffix) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

StatusOr<std::unique_ptr<VideoSink>> OpenVideo(const std::string& path, int width, int height,
                                               double frame_seconds) {
  if (EndsWith(path, ".gif")) {
    auto w = GifWriter::Open(path, width, height, frame_seconds);
    if (!w.ok()) return w.status();
    return std::unique_ptr<VideoSink>(std::move(*w));
  }
  if (EndsWith(path, ".mp4")) {
    auto p = Mp4Pipe::Open(path, width, height, 1.0 / frame_seconds);
    if (!p.ok()) return p.status();
    return std::unique_ptr<VideoSink>(std::move(*p));
  }
  return Status::InvalidArgument("output " + path +
                                 " has an unknown extension; use a name ending in .gif "
                                 "or .mp4");
}

}  // namespace strider::render
