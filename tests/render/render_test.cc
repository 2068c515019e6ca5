// render/: a heuristic episode drawn to PNG frames and an animated GIF, read
// back and checked pixel by pixel against the reference's colours at places
// whose content is known (sky, terrain, the hull at its projected position).
#include <gif_lib.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "env/bodies.h"
#include "env/constants.h"
#include "env/episode.h"
#include "render/colors.h"
#include "render/episode_render.h"
#include "render/gif_writer.h"
#include "render/image.h"
#include "render/scene.h"

namespace strider::render {

// For gtest's messages (found by argument-dependent lookup).
std::ostream& operator<<(std::ostream& os, Rgb c) {
  return os << "(" << int{c.r} << ", " << int{c.g} << ", " << int{c.b} << ")";
}

namespace {

namespace fs = std::filesystem;

std::string FreshDir(const std::string& name) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("strider-render-" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// Whether screen point (x, y) is inside a cloud drawn with the camera `cam`.
bool InCloud(const env::Terrain& t, const Camera& cam, double x, double y) {
  for (const env::Cloud& c : t.clouds) {
    bool in = false;
    for (size_t i = 0, j = c.poly.size() - 1; i < c.poly.size(); j = i++) {
      const double xi = (c.poly[i].x - cam.scroll / 2) * env::kScale, yi = cam.py(c.poly[i].y);
      const double xj = (c.poly[j].x - cam.scroll / 2) * env::kScale, yj = cam.py(c.poly[j].y);
      if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
    }
    if (in) return true;
  }
  return false;
}

// The frame's known pixels, for the walker in the state the frame shows.
void CheckKnownPixels(const RgbImage& img, const env::BipedalWalker& walker) {
  ASSERT_EQ(img.width, 600);
  ASSERT_EQ(img.height, 400);
  const Camera cam = Camera::Following(walker);
  // Sky: the first spot in the top right (clear of the text overlay) with no
  // cloud within 3 px.
  int sky_x = -1;
  for (int x = 597; x >= 320 && sky_x < 0; --x) {
    bool clear = true;
    for (int dx = -3; dx <= 3 && clear; ++dx)
      for (int dy = 0; dy <= 6 && clear; ++dy) clear = !InCloud(walker.terrain(), cam, x + dx, dy);
    if (clear) sky_x = x;
  }
  ASSERT_GE(sky_x, 0) << "clouds cover the whole top right on this seed; pick another";
  EXPECT_EQ(img.at(sky_x, 3), colors::kSky) << "at x=" << sky_x;
  // Terrain: the bottom rows are under the ground everywhere on normal terrain.
  EXPECT_EQ(img.at(300, 397), colors::kTerrainFill);
  EXPECT_EQ(img.at(20, 395), colors::kTerrainFill);
  // Hull: its origin lies inside its polygon, drawn over the lidar rays.
  const b2Vec2 h = walker.bodies().hull->GetPosition();
  const int hx = static_cast<int>(cam.px(h.x)), hy = static_cast<int>(cam.py(h.y));
  EXPECT_EQ(hx, 120);  // the camera keeps the hull a fifth into the view
  EXPECT_EQ(img.at(hx, hy), colors::kHullFill) << "at (" << hx << ", " << hy << ")";
}

constexpr uint64_t kSeed = 7;

TEST(Render, HeuristicEpisodeToPngAndGif) {
  const std::string dir = FreshDir("episode");
  RenderOptions o;
  o.seed = kSeed;
  o.max_steps = 30;
  o.every = 10;
  o.out = dir + "/walk.gif";
  o.frames_dir = dir + "/frames";
  env::ScriptedPolicy reference(env::ScriptedPolicyKind::kHeuristic);
  ScriptedEpisodePolicy policy(env::ScriptedPolicyKind::kHeuristic);
  const auto sum = RenderEpisode(o, policy);
  ASSERT_TRUE(sum.ok()) << sum.status().message();
  EXPECT_EQ(sum->steps, 30);
  EXPECT_EQ(sum->frames, 4);  // after reset, steps 10, 20, 30
  EXPECT_EQ(sum->width, 600);
  EXPECT_EQ(sum->height, 400);

  // The walker in the states of frame 0 (after reset) and frame 3 (step 30).
  env::BipedalWalker walker;
  env::Observation obs = walker.Reset(kSeed);
  reference.Reset(kSeed);
  auto png0 = ReadPng(o.frames_dir + "/frame-00000.png");
  ASSERT_TRUE(png0.ok()) << png0.status().message();
  CheckKnownPixels(*png0, walker);
  for (int s = 0; s < 30; ++s) obs = walker.Step(reference.Act(obs))->obs;
  auto png3 = ReadPng(o.frames_dir + "/frame-00003.png");
  ASSERT_TRUE(png3.ok()) << png3.status().message();
  CheckKnownPixels(*png3, walker);
  EXPECT_FALSE(fs::exists(o.frames_dir + "/frame-00004.png"));

  // The GIF: a GIF89a of four 600x400 frames whose palette holds the scene's
  // colours exactly.
  std::ifstream in(o.out, std::ios::binary);
  char magic[6] = {};
  in.read(magic, 6);
  EXPECT_EQ(std::string(magic, 6), "GIF89a");
  int err = 0;
  GifFileType* gif = DGifOpenFileName(o.out.c_str(), &err);
  ASSERT_NE(gif, nullptr) << GifErrorString(err);
  ASSERT_EQ(DGifSlurp(gif), GIF_OK) << GifErrorString(gif->Error);
  EXPECT_EQ(gif->SWidth, 600);
  EXPECT_EQ(gif->SHeight, 400);
  EXPECT_EQ(gif->ImageCount, 4);
  ASSERT_NE(gif->SColorMap, nullptr);
  // Frame 3's pixels in the GIF equal the PNG's wherever the PNG has a scene colour.
  const SavedImage& last = gif->SavedImages[gif->ImageCount - 1];
  ASSERT_EQ(last.ImageDesc.Width, 600);
  int exact = 0, scene = 0;
  for (int y = 0; y < 400; ++y) {
    for (int x = 0; x < 600; ++x) {
      const Rgb want = png3->at(x, y);
      bool in_scene = false;
      for (Rgb c : colors::kScene) in_scene = in_scene || c == want;
      if (!in_scene) continue;
      ++scene;
      const GifColorType g = gif->SColorMap->Colors[last.RasterBits[y * 600 + x]];
      exact += (Rgb{g.Red, g.Green, g.Blue} == want);
    }
  }
  EXPECT_GT(scene, 600 * 400 * 9 / 10);
  EXPECT_EQ(exact, scene);
  // 4 frames of 10 steps at 50 fps: 0.2 s each, 20 hundredths.
  GraphicsControlBlock gcb{};
  ASSERT_EQ(DGifSavedExtensionToGCB(gif, 1, &gcb), GIF_OK);
  EXPECT_EQ(gcb.DelayTime, 20);
  DGifCloseFile(gif, &err);
}

TEST(Render, FollowsTheSameEpisodeAsRollout) {
  const std::string dir = FreshDir("whole");
  env::ScriptedPolicy scripted(env::ScriptedPolicyKind::kHeuristic);
  env::BipedalWalker walker;
  const env::EpisodeResult want = env::RunEpisode(walker, kSeed, scripted);
  RenderOptions o;
  o.seed = kSeed;
  o.every = 100000;  // frames after reset and at the end only
  o.scale = 0.5;
  o.out = dir + "/whole.gif";
  ScriptedEpisodePolicy policy(env::ScriptedPolicyKind::kHeuristic);
  const auto sum = RenderEpisode(o, policy);
  ASSERT_TRUE(sum.ok()) << sum.status().message();
  EXPECT_EQ(sum->steps, want.steps);
  EXPECT_EQ(sum->ret, want.ret);
  EXPECT_EQ(sum->terminated, want.terminated);
  EXPECT_EQ(sum->frames, 2);
  EXPECT_EQ(sum->width, 300);
  EXPECT_EQ(sum->height, 200);
}

TEST(Render, RefusesUnknownExtensionsAndMissingFfmpegClearly) {
  const std::string dir = FreshDir("errors");
  ScriptedEpisodePolicy policy(env::ScriptedPolicyKind::kZero);
  RenderOptions o;
  o.max_steps = 2;
  o.out = dir + "/walk.avi";
  auto r = RenderEpisode(o, policy);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find(".gif"), std::string::npos) << r.status().message();

  const std::string saved = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  setenv("PATH", (dir + "/nowhere").c_str(), 1);
  o.out = dir + "/walk.mp4";
  r = RenderEpisode(o, policy);
  setenv("PATH", saved.c_str(), 1);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("ffmpeg"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find(".gif"), std::string::npos) << r.status().message();

  o.out = "/nonexistent-dir/walk.gif";
  r = RenderEpisode(o, policy);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("/nonexistent-dir/walk.gif"), std::string::npos);
}

TEST(Render, GifPaletteHoldsEverySceneColourExactly) {
  const auto& pal = GifWriter::Palette();
  for (Rgb c : colors::kScene) {
    bool found = false;
    for (Rgb p : pal) found = found || p == c;
    EXPECT_TRUE(found) << c;
  }
}

}  // namespace
}  // namespace strider::render
