// An MP4 written by the `ffmpeg` program: raw RGB24 frames are piped to
// `ffmpeg -f rawvideo -pixel_format rgb24 -video_size WxH -framerate F -i -`,
// which encodes them (its default MP4 codec, yuv420p, even-padded size).
// ffmpeg must be on PATH; Open fails with what to do when it is not.
// Writing to a closed pipe is reported as an error, not a signal (SIGPIPE is
// ignored from the first Open on).
#pragma once

#include <sys/types.h>

#include <memory>
#include <string>

#include "render/video_sink.h"

namespace strider::render {

class Mp4Pipe : public VideoSink {
 public:
  static StatusOr<std::unique_ptr<Mp4Pipe>> Open(const std::string& path, int width, int height,
                                                 double fps);
  ~Mp4Pipe() override;  // without Finish: closes the pipe and waits for ffmpeg

  Status Add(const RgbImage& frame) override;
  Status Finish() override;

  // The full path of `program` found on PATH, or "" if none.
  static std::string FindOnPath(const std::string& program);

 private:
  Mp4Pipe(pid_t pid, int fd, std::string path, int width, int height)
      : pid_(pid), fd_(fd), path_(std::move(path)), width_(width), height_(height) {}
  Status Close();

  pid_t pid_;
  int fd_;
  std::string path_;
  int width_, height_;
};

}  // namespace strider::render
