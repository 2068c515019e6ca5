// strider evaluate CHECKPOINT: the noise-free policy on test seeds (which no
// run ever sees; common/es_seeds.h) with the true reward; mean, std, min, max,
// whether it counts as solved, and how the episodes ended (on hardcore, where
// the walkers fell), optionally one JSON object per episode.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/env_flags.h"
#include "app/exit_codes.h"
#include "app/fall_table.h"
#include "app/seed_range.h"
#include "common/es_seeds.h"
#include "common/policy_network.h"
#include "common/return_stats.h"
#include "env/course.h"
#include "env/spaces.h"
#include "env/terrain.h"
#include "worker/checkpoint_policy.h"
#include "worker/episode_runner.h"

namespace strider::app {
namespace {

struct EvaluateOptions {
  std::string checkpoint;  // file, or run folder (its latest checkpoint)
  int episodes = 100;      // test seeds TestEnvSeed(0 .. episodes-1)
  std::string seeds;       // A:B instead; the output says which seed ranges they are in
  int threads = 0;         // 0 = one per core
  bool jsonl = false;      // one JSON object per episode on stdout; the rest on stderr
  bool hardcore = false;   // BipedalWalkerHardcore-v3 whatever the checkpoint trained on
  // A modified hardcore course (env::TerrainOptions), not the true task.
  std::string obstacles;  // "stump,pit"; empty = all
  double difficulty = 1.0;
};

// The seeds, and a line saying which ranges they are from.
StatusOr<std::vector<uint64_t>> ChooseSeeds(const EvaluateOptions& o, std::string* where) {
  std::vector<uint64_t> seeds;
  if (o.seeds.empty()) {
    for (int j = 0; j < o.episodes; ++j)
      seeds.push_back(common::TestEnvSeed(static_cast<uint64_t>(j)));
    *where = "seeds 2^31 + 0.." + std::to_string(o.episodes - 1) + ": the test range " +
             "[2^31, 2^32), which no run ever sees\n";
    return seeds;
  }
  auto r = ParseSeedRange(o.seeds);
  if (!r.ok()) return r.status();
  if (r->end - r->begin > 1000000) {
    return Status::InvalidArgument("seed range '" + o.seeds +
                                   "' holds more than 1000000 seeds; narrow it");
  }
  for (uint64_t s = r->begin; s < r->end; ++s) seeds.push_back(s);
  std::string sets;
  bool honest = true;
  for (common::SeedSet set : SeedSetsOf(*r)) {
    if (!sets.empty()) sets += " and ";
    sets += common::SeedSetName(set);
    honest = honest && set != common::SeedSet::kTraining && set != common::SeedSet::kValidation;
  }
  *where = "seeds " + o.seeds + ": in the " + sets + " range" +
           (SeedSetsOf(*r).size() > 1 ? "s" : "") + "\n";
  if (!honest) {
    *where +=
        "warning: these seeds overlap the training or validation range: not an honest "
        "test score (runs train on training seeds and pick best.pb on validation seeds; "
        "leave out --seeds for the test range)\n";
  }
  return seeds;
}

void PrintEpisodeJson(uint64_t seed, const worker::EpisodeOutcome& e) {
  nlohmann::ordered_json j;
  j["seed"] = seed;
  j["ret"] = e.ret;
  j["steps"] = e.steps;
  j["end"] = env::EpisodeEndName(e.end);
  j["obstacle"] = e.end == env::EpisodeEnd::kFinished
                      ? nlohmann::ordered_json(nullptr)
                      : nlohmann::ordered_json(env::CourseFeatureName(e.obstacle));
  j["final_hull_x"] = static_cast<double>(e.final_hull_x);
  j["course_share"] = env::CourseShare(e.final_hull_x);
  std::printf("%s\n", j.dump().c_str());
}

int RunEvaluate(const EvaluateOptions& o) {
  auto fail = [](const Status& s) { return Fail("evaluate", s); };
  auto ckpt = worker::LoadCheckpointPolicy(o.checkpoint);
  if (!ckpt.ok()) return fail(ckpt.status());
  if (!ckpt->checksummed) {
    std::fprintf(stderr,
                 "strider evaluate: note: %s has no checksum (written by an older strider): it "
                 "cannot be checked\n",
                 o.checkpoint.c_str());
  }
  if (o.hardcore) ckpt->config.hardcore = true;
  const config::EsConfig& config = ckpt->config;
  env::TerrainOptions terrain{.difficulty = o.difficulty};
  if (!o.obstacles.empty()) {
    auto mask = env::ParseObstacleMask(o.obstacles);
    if (!mask.ok()) return fail(mask.status());
    terrain.obstacles = *mask;
  }
  if (Status s = env::ValidateTerrainOptions(terrain); !s.ok()) return fail(s);
  if (!terrain.reference() && !config.hardcore) {
    return fail(Status::InvalidArgument(
        "--obstacles and --difficulty change the hardcore course; add --hardcore"));
  }
  std::string where;
  auto seeds = ChooseSeeds(o, &where);
  if (!seeds.ok()) return fail(seeds.status());
  // With --jsonl stdout holds only the episodes' JSON Lines.
  std::FILE* info = o.jsonl ? stderr : stdout;
  const int threads = ThreadCount(o.threads);
  std::fprintf(info, "evaluating %s (%s %s %llu, %s, policy %s) on %zu episodes, %d thread(s)\n%s",
               o.checkpoint.c_str(), ckpt->algorithm == "a3c" ? "A3C" : "ES",
               ckpt->algorithm == "a3c" ? "after env steps" : "generation",
               static_cast<unsigned long long>(ckpt->generation), env::EnvId(config.hardcore),
               common::DescribePolicy(config).c_str(), seeds->size(), threads, where.c_str());
  if (!terrain.reference()) {
    std::fprintf(info,
                 "terrain: difficulty %g, obstacles %s: a modified course, not a "
                 "BipedalWalkerHardcore-v3 score\n",
                 terrain.difficulty, env::ObstacleMaskToString(terrain.obstacles).c_str());
  }
  const auto t0 = std::chrono::steady_clock::now();
  const size_t n_seeds = seeds->size();
  const std::vector<worker::EpisodeOutcome> outcomes = worker::RunPolicyOutcomes(
      *ckpt, *seeds, threads,
      [&](size_t d) {
        if (d % 10 == 0 || d == n_seeds) {
          std::fprintf(
              stderr, "  %zu/%zu episodes (%.1f s)\n", d, n_seeds,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
      },
      terrain);
  if (o.jsonl) {
    for (size_t k = 0; k < outcomes.size(); ++k) PrintEpisodeJson((*seeds)[k], outcomes[k]);
    std::fflush(stdout);
  }
  common::ReturnStats stats;
  for (const auto& e : outcomes) stats.Add(e.ret);
  const bool solved = outcomes.size() >= 100 && stats.mean() >= 300.0;
  std::fprintf(info, "episodes=%zu mean=%.2f std=%.2f min=%.2f max=%.2f solved=%s%s\n",
               outcomes.size(), stats.mean(), stats.std(), stats.min(), stats.max(),
               solved ? "yes" : "no",
               outcomes.size() < 100 ? " (solved needs >= 100 episodes)" : "");
  std::fputs(FormatEndTally(TallyEnds(outcomes), config.hardcore).c_str(), info);
  return 0;
}

}  // namespace

void RegisterEvaluate(CLI::App& app, Commands& commands) {
  auto [cmd, o] = commands.Add<EvaluateOptions>(
      app, "evaluate",
      "Run a checkpoint's policy on test seeds (2^31 + j, never seen by a run): return "
      "statistics, solved = mean >= 300 over 100, and how the episodes ended",
      RunEvaluate);
  cmd->add_option("checkpoint", o->checkpoint, "Checkpoint file or run folder")->required();
  cmd->add_option("--episodes", o->episodes, "Episodes, on the test seeds 2^31 + 0, 1, ...")
      ->check(CLI::Range(1, 1000000));
  AddSeedsFlag(cmd, &o->seeds,
               " instead of the test ones (the output says which ranges they are in: training "
               "[0, 2^30), validation [2^30, 2^31), test [2^31, 2^32))");
  AddThreadsFlag(cmd, &o->threads);
  AddEpisodeJsonlFlag(cmd, &o->jsonl,
                      "seed, ret, steps, end, obstacle, final_hull_x, course_share");
  cmd->add_flag("--hardcore", o->hardcore,
                "Evaluate on BipedalWalkerHardcore-v3, whatever the checkpoint was trained on");
  cmd->add_option("--obstacles", o->obstacles,
                  "With --hardcore: only these obstacle kinds (stump,stairs,pit), a modified "
                  "course for diagnosis, not the true task");
  cmd->add_option("--difficulty", o->difficulty,
                  "With --hardcore: obstacles this often and this big, in [0, 1] (env/terrain.h); "
                  "a modified course for diagnosis, not the true task");
}

}  // namespace strider::app
