#include "render/episode_render.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <system_error>

#include "env/constants.h"
#include "render/scene.h"
#include "render/video_sink.h"

namespace strider::render {

StatusOr<RenderSummary> RenderEpisode(const RenderOptions& o, EpisodePolicy& policy) {
  if (o.every < 1)
    return Status::InvalidArgument("--every must be at least 1, not " + std::to_string(o.every));
  if (o.out.empty() && o.frames_dir.empty()) {
    return Status::InvalidArgument(
        "nothing to write: give an output file (.gif or .mp4) or a frames folder");
  }
  if (!o.frames_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.frames_dir, ec);
    if (ec)
      return Status::FileError(ec,
                               "cannot create frames folder " + o.frames_dir + ": " + ec.message());
  }
  SceneRenderer scene(o.scale);
  std::unique_ptr<VideoSink> video;
  if (!o.out.empty()) {
    auto v =
        OpenVideo(o.out, scene.width(), scene.height(), static_cast<double>(o.every) / env::kFps);
    if (!v.ok()) return v.status();
    video = std::move(*v);
  }

  RenderSummary sum;
  sum.width = scene.width();
  sum.height = scene.height();
  env::BipedalWalker walker(o.walker);
  auto emit = [&]() -> Status {
    const RgbImage frame = scene.Draw(walker, Overlay{sum.steps, sum.ret, policy.name()});
    if (video) {
      if (Status s = video->Add(frame); !s.ok()) return s;
    }
    if (!o.frames_dir.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "frame-%05d.png", sum.frames);
      if (Status s = WritePng(frame, (std::filesystem::path(o.frames_dir) / name).string());
          !s.ok()) {
        return s;
      }
    }
    ++sum.frames;
    return Status::Ok();
  };

  env::Observation obs = walker.Reset(o.seed);
  policy.Reset(o.seed);
  if (Status s = emit(); !s.ok()) return s;
  while (o.max_steps <= 0 || sum.steps < o.max_steps) {
    const auto r = walker.Step(policy.Act(obs));
    if (!r.ok()) return r.status().Context("the policy's action was refused");
    ++sum.steps;
    sum.ret += r->reward;
    obs = r->obs;
    sum.terminated = r->terminated;
    sum.truncated = r->truncated;
    const bool last = r->terminated || r->truncated || sum.steps == o.max_steps;
    if (sum.steps % o.every == 0 || last) {
      if (Status s = emit(); !s.ok()) return s;
    }
    if (last) break;
  }
  if (video) {
    if (Status s = video->Finish(); !s.ok()) return s;
  }
  return sum;
}

}  // namespace strider::render
