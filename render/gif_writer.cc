#include "render/gif_writer.h"

#include <fcntl.h>
#include <gif_lib.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

#include "render/colors.h"

namespace strider::render {
namespace {

std::string GifError(int code) {
  const char* s = GifErrorString(code);
  return s != nullptr ? s : ("giflib error " + std::to_string(code));
}

}  // namespace

const std::array<Rgb, 256>& GifWriter::Palette() {
  static const std::array<Rgb, 256> table = [] {
    std::array<Rgb, 256> t{};
    size_t n = 0;
    for (Rgb c : colors::kScene) t[n++] = c;
    t[n++] = colors::kBlack;
    for (int r = 0; r < 6; ++r)
      for (int g = 0; g < 6; ++g)
        for (int b = 0; b < 6; ++b)
          t[n++] = Rgb{static_cast<uint8_t>(51 * r), static_cast<uint8_t>(51 * g),
                       static_cast<uint8_t>(51 * b)};
    // The rest: greys between the cube's levels.
    for (int k = 0; n < t.size(); ++k) {
      const auto v = static_cast<uint8_t>(8 + 10 * k);
      t[n++] = Rgb{v, v, v};
    }
    return t;
  }();
  return table;
}

uint8_t GifWriter::IndexOf(Rgb c) {
  const uint32_t key = (uint32_t{c.r} << 16) | (uint32_t{c.g} << 8) | c.b;
  if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  const auto& pal = Palette();
  int best = 0;
  int best_d = std::numeric_limits<int>::max();
  for (int i = 0; i < 256; ++i) {
    const int dr = c.r - pal[i].r, dg = c.g - pal[i].g, db = c.b - pal[i].b;
    const int d = dr * dr + dg * dg + db * db;
    if (d < best_d) {
      best_d = d;
      best = i;
      if (d == 0) break;
    }
  }
  cache_[key] = static_cast<uint8_t>(best);
  return static_cast<uint8_t>(best);
}

StatusOr<std::unique_ptr<GifWriter>> GifWriter::Open(const std::string& path, int width, int height,
                                                     double frame_seconds) {
  if (width <= 0 || height <= 0 || width > 65535 || height > 65535) {
    return Status::InvalidArgument("GIF frames must be 1..65535 pixels wide and high, not " +
                                   std::to_string(width) + "x" + std::to_string(height));
  }
  // Opened here rather than by EGifOpenFileName, which makes the file 0600.
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
  if (fd < 0) {
    return Status::FileError(errno, "cannot create GIF " + path + ": " + std::strerror(errno) +
                                        "; check that its folder exists and is writable");
  }
  int err = 0;
  GifFileType* gif = EGifOpenFileHandle(fd, &err);  // owns fd from here on
  if (gif == nullptr) {
    close(fd);
    return Status::IoError("cannot start GIF " + path + ": " + GifError(err));
  }
  EGifSetGifVersion(gif, true);  // GIF89a: frame delays and looping
  GifColorType colors[256];
  const auto& pal = Palette();
  for (int i = 0; i < 256; ++i) colors[i] = GifColorType{pal[i].r, pal[i].g, pal[i].b};
  ColorMapObject* map = GifMakeMapObject(256, colors);
  const bool ok = map != nullptr && EGifPutScreenDesc(gif, width, height, 8, 0, map) == GIF_OK;
  GifFreeMapObject(map);
  // The NETSCAPE2.0 application extension: loop forever.
  static const unsigned char kLoop[3] = {1, 0, 0};
  const bool looped = ok && EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_OK &&
                      EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0") == GIF_OK &&
                      EGifPutExtensionBlock(gif, 3, kLoop) == GIF_OK &&
                      EGifPutExtensionTrailer(gif) == GIF_OK;
  if (!looped) {
    const std::string why = GifError(gif->Error);
    EGifCloseFile(gif, &err);
    return Status::IoError("cannot write the GIF header of " + path + ": " + why);
  }
  return std::unique_ptr<GifWriter>(new GifWriter(gif, path, width, height, frame_seconds));
}

GifWriter::GifWriter(GifFileType* gif, std::string path, int width, int height,
                     double frame_seconds)
    : gif_(gif),
      path_(std::move(path)),
      width_(width),
      height_(height),
      frame_centis_(frame_seconds * 100.0),
      row_(static_cast<size_t>(width)) {}

GifWriter::~GifWriter() {
  if (gif_ != nullptr) {
    int err = 0;
    EGifCloseFile(gif_, &err);
  }
}

Status GifWriter::Add(const RgbImage& frame) {
  if (gif_ == nullptr) return Status::InvalidArgument("GIF " + path_ + " is already finished");
  if (frame.width != width_ || frame.height != height_) {
    return Status::InvalidArgument("frame is " + std::to_string(frame.width) + "x" +
                                   std::to_string(frame.height) + " but GIF " + path_ + " is " +
                                   std::to_string(width_) + "x" + std::to_string(height_));
  }
  shown_centis_ += frame_centis_;
  const long long until = std::llround(shown_centis_);
  const int delay = static_cast<int>(std::max(1LL, until - written_centis_));
  written_centis_ += delay;
  GraphicsControlBlock gcb{};
  gcb.DisposalMode = DISPOSAL_UNSPECIFIED;
  gcb.UserInputFlag = false;
  gcb.DelayTime = delay;
  gcb.TransparentColor = NO_TRANSPARENT_COLOR;
  GifByteType ext[4];
  EGifGCBToExtension(&gcb, ext);
  bool ok = EGifPutExtension(gif_, GRAPHICS_EXT_FUNC_CODE, 4, ext) == GIF_OK &&
            EGifPutImageDesc(gif_, 0, 0, width_, height_, false, nullptr) == GIF_OK;
  for (int y = 0; ok && y < height_; ++y) {
    for (int x = 0; x < width_; ++x) row_[x] = IndexOf(frame.at(x, y));
    ok = EGifPutLine(gif_, row_.data(), width_) == GIF_OK;
  }
  if (!ok)
    return Status::IoError("cannot write a frame to GIF " + path_ + ": " + GifError(gif_->Error));
  return Status::Ok();
}

Status GifWriter::Finish() {
  if (gif_ == nullptr) return Status::InvalidArgument("GIF " + path_ + " is already finished");
  int err = 0;
  const int rc = EGifCloseFile(gif_, &err);
  gif_ = nullptr;
  if (rc != GIF_OK) return Status::IoError("cannot complete GIF " + path_ + ": " + GifError(err));
  return Status::Ok();
}

}  // namespace strider::render
