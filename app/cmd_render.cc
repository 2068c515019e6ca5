// strider render CHECKPOINT|--policy NAME: draws one episode headless into an
// animated GIF or an MP4, and optionally PNG frames (render/).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/commands.h"
#include "app/env_flags.h"
#include "app/exit_codes.h"
#include "common/es_seeds.h"
#include "common/policy_spec.h"
#include "render/episode_render.h"
#include "render/policy.h"
#include "worker/checkpoint_policy.h"

namespace strider::app {
namespace {

struct RenderCmdOptions {
  std::string checkpoint;  // file or run folder; or empty with --policy
  std::string policy;      // zero | random | heuristic
  bool hardcore = false;
  uint64_t seed = common::TestEnvSeed(0);  // the first test seed, 2^31
  int max_steps = 0;
  std::string out;
  std::string frames;
  int every = 1;
  double scale = 1.0;
};

// The policy and the walker options it runs with.
StatusOr<std::unique_ptr<render::EpisodePolicy>> MakePolicy(const RenderCmdOptions& o,
                                                            env::WalkerOptions* walker) {
  walker->hardcore = o.hardcore;
  if (!o.policy.empty()) {
    const auto kind = env::ParseScriptedPolicy(o.policy);
    if (!kind) {
      return Status::InvalidArgument("unknown policy '" + o.policy +
                                     "'; use zero, random or heuristic");
    }
    return std::unique_ptr<render::EpisodePolicy>(new render::ScriptedEpisodePolicy(*kind));
  }
  auto ckpt = worker::LoadCheckpointPolicy(o.checkpoint);
  if (!ckpt.ok()) return ckpt.status();
  if (!ckpt->checksummed) {
    std::fprintf(stderr,
                 "strider render: note: %s has no checksum (written by an older strider): it "
                 "cannot be checked\n",
                 o.checkpoint.c_str());
  }
  walker->hardcore = o.hardcore || ckpt->config.hardcore;
  walker->max_episode_steps = ckpt->config.max_episode_steps;
  auto p =
      render::TrainedEpisodePolicy::Create(std::filesystem::path(o.checkpoint).filename().string(),
                                           ckpt->config, std::move(ckpt->params), ckpt->normalizer);
  if (!p.ok()) return p.status().Context("checkpoint " + o.checkpoint);
  return std::unique_ptr<render::EpisodePolicy>(std::move(*p));
}

int RunRender(const RenderCmdOptions& o) {
  if (o.checkpoint.empty() == o.policy.empty()) {
    std::fprintf(stderr,
                 "strider render: give either a CHECKPOINT (file or run folder) or --policy "
                 "heuristic|zero|random, not %s\n",
                 o.checkpoint.empty() ? "neither" : "both");
    return 2;
  }
  render::RenderOptions r;
  auto policy = MakePolicy(o, &r.walker);
  if (!policy.ok()) {
    return Fail("render", policy.status());
  }
  r.seed = o.seed;
  r.max_steps = o.max_steps;
  r.every = o.every;
  r.scale = o.scale;
  r.out = o.out;
  r.frames_dir = o.frames;
  const auto sum = render::RenderEpisode(r, **policy);
  if (!sum.ok()) {
    return Fail("render", sum.status());
  }
  std::printf(
      "rendered %s seed=%llu steps=%d ret=%.3f terminated=%d truncated=%d: %d frames of "
      "%dx%d to %s%s%s\n",
      (*policy)->name().c_str(), static_cast<unsigned long long>(o.seed), sum->steps, sum->ret,
      sum->terminated ? 1 : 0, sum->truncated ? 1 : 0, sum->frames, sum->width, sum->height,
      o.out.c_str(), o.frames.empty() ? "" : " and PNGs in ", o.frames.c_str());
  return 0;
}

}  // namespace

void RegisterRender(CLI::App& app, Commands& commands) {
  auto [cmd, o] = commands.Add<RenderCmdOptions>(
      app, "render",
      "Draw one episode (as the reference's render) into a GIF or MP4 and PNG frames", RunRender);
  cmd->add_option("checkpoint", o->checkpoint, "Checkpoint file or run folder (or use --policy)");
  AddScriptedPolicyFlag(cmd, &o->policy, "A scripted policy instead: heuristic | zero | random");
  AddHardcoreFlag(cmd, &o->hardcore);
  cmd->add_option("--seed", o->seed, "Environment seed (default the first test seed, 2^31)");
  cmd->add_option("--max-steps", o->max_steps, "Stop after N steps (0 = until the episode ends)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", o->out, "Animation file: NAME.gif, or NAME.mp4 (needs ffmpeg on PATH)")
      ->required();
  cmd->add_option("--frames", o->frames, "Also write frame-NNNNN.png files into this folder");
  cmd->add_option("--every", o->every, "Draw every K-th step (the animation plays in real time)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--scale", o->scale, "Frame size: 600x400 times this (smaller files)")
      ->check(CLI::Range(0.1, 4.0));
}

}  // namespace strider::app
