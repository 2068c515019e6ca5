// The frame loop: runs one episode with a policy and draws it, a frame after
// the reset and then every `every` steps (and always the last step), into an
// animation (.gif or .mp4) and/or numbered PNG files.
#pragma once

#include <string>

#include "base/status.h"
#include "env/walker.h"
#include "render/policy.h"

namespace strider::render {

struct RenderOptions {
  uint64_t seed = 0;
  env::WalkerOptions walker;  // hardcore, time limit
  int max_steps = 0;          // stop after this many steps; 0 = until the episode ends
  int every = 1;              // draw every k-th step (>= 1)
  double scale = 1.0;         // frame size 600x400 times this
  std::string out;            // .gif or .mp4; empty = none
  std::string frames_dir;     // frame-NNNNN.png files (created if missing); empty = none
};

struct RenderSummary {
  int steps = 0;
  double ret = 0;  // true return of the steps run
  bool terminated = false;
  bool truncated = false;
  int frames = 0;  // frames drawn (each went to every output)
  int width = 0, height = 0;
};

// Fails, naming the file and what to do, if an output cannot be written.
StatusOr<RenderSummary> RenderEpisode(const RenderOptions& options, EpisodePolicy& policy);

}  // namespace strider::render
