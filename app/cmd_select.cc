// strider select RUN_DIR|CHECKPOINT...: which checkpoint to keep, chosen on
// validation episodes that no run's own evaluations used. Every candidate
// (each run folder's checkpoints/*.pb but latest.pb, a copy of the newest;
// and each checkpoint file named) plays the same episodes, noise-free, with
// the true reward; the table gives each one's mean, how its episodes ended,
// and its paired difference from the best (the same seeds, so the terrain's
// noise cancels) with that difference's standard error. --out copies the best
// one. A checkpoint that does not load is skipped and named, the others kept. Test seeds are
// refused: a score that picked a checkpoint is no longer an honest report of it (docs/seeds.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "app/commands.h"
#include "app/env_flags.h"
#include "app/exit_codes.h"
#include "app/fall_table.h"
#include "app/seed_range.h"
#include "base/str_format.h"
#include "common/es_seeds.h"
#include "common/return_stats.h"
#include "config/size_limits.h"
#include "env/spaces.h"
#include "run/atomic_file.h"
#include "worker/checkpoint_policy.h"

namespace strider::app {
namespace {

namespace fs = std::filesystem;

struct SelectOptions {
  std::vector<std::string> candidates;  // run folders and checkpoint files
  int episodes = 500;                   // SelectionEnvSeed(0 .. episodes-1)
  std::string seeds;                    // A:B instead, inside the validation range
  int threads = 0;                      // 0 = one per core
  bool hardcore = false;                // score every candidate on hardcore
  std::string out;                      // copy the best checkpoint here
};

// The checkpoint files the arguments name, in order: a folder's
// checkpoints/*.pb by name, latest.pb left out.
StatusOr<std::vector<std::string>> CandidateFiles(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  for (const std::string& arg : args) {
    std::error_code ec;
    if (!fs::is_directory(arg, ec)) {
      if (!fs::is_regular_file(arg, ec)) {
        return Status::NotFound(arg + " is neither a run folder nor a checkpoint file");
      }
      files.push_back(arg);
      continue;
    }
    const fs::path dir = fs::path(arg) / "checkpoints";
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (e.path().extension() == ".pb" && e.path().filename() != "latest.pb") {
        found.push_back(e.path().string());
      }
    }
    if (ec || found.empty()) {
      return Status::NotFound(arg + " has no checkpoints (" + dir.string() +
                              "/*.pb); give a run folder or checkpoint files");
    }
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

// The episodes' seeds: the selection seeds by default; --seeds must lie in
// the validation range.
StatusOr<std::vector<uint64_t>> SelectionSeeds(const SelectOptions& o, std::string* where) {
  std::vector<uint64_t> seeds;
  if (o.seeds.empty()) {
    for (int j = 0; j < o.episodes; ++j) {
      seeds.push_back(common::SelectionEnvSeed(static_cast<uint64_t>(j)));
    }
    *where = "seeds 2^30 + 2^29 + 0.." + std::to_string(o.episodes - 1) +
             ": validation seeds no run's evaluations use";
    return seeds;
  }
  auto r = ParseSeedRange(o.seeds);
  if (!r.ok()) return r.status();
  const std::vector<common::SeedSet> sets = SeedSetsOf(*r);
  if (sets.size() != 1 || sets[0] != common::SeedSet::kValidation) {
    return Status::InvalidArgument(
        "--seeds " + o.seeds +
        " is not inside the validation range [2^30, 2^31): select picks on validation seeds "
        "(training seeds are what a run learned on; a test seed that picks a checkpoint no "
        "longer reports it honestly); leave out --seeds for fresh validation seeds");
  }
  if (r->end - r->begin > 100000) {
    return Status::InvalidArgument("--seeds " + o.seeds + " holds more than 100000 seeds");
  }
  for (uint64_t s = r->begin; s < r->end; ++s) seeds.push_back(s);
  *where = "seeds " + o.seeds + ": in the validation range";
  return seeds;
}

struct Scored {
  std::string file;
  std::vector<double> returns;
  EndTally ends;
  double mean = 0, std = 0;
};

Scored Score(const std::string& file, std::vector<worker::EpisodeOutcome> outcomes) {
  Scored s;
  s.file = file;
  s.ends = TallyEnds(outcomes);
  common::ReturnStats stats;
  for (const auto& e : outcomes) {
    s.returns.push_back(e.ret);
    stats.Add(e.ret);
  }
  s.mean = stats.mean();
  s.std = stats.std();
  return s;
}

// The mean of a - b over the same episodes and its standard error.
std::pair<double, double> PairedDifference(const Scored& a, const Scored& b) {
  const size_t n = a.returns.size();
  double sum = 0, sq = 0;
  for (size_t k = 0; k < n; ++k) {
    const double d = a.returns[k] - b.returns[k];
    sum += d;
    sq += d * d;
  }
  const double count = static_cast<double>(n);
  const double m = sum / count;
  const double var = n > 1 ? std::max(0.0, (sq - count * m * m) / (count - 1)) : 0.0;
  return {m, std::sqrt(var / count)};
}

Status CopyCheckpoint(const std::string& from, const std::string& to) {
  std::error_code ec;
  const auto size = fs::file_size(from, ec);
  if (ec) return Status::FileError(ec, "cannot read " + from + ": " + ec.message());
  if (size > config::kMaxCheckpointBytes) return Status::InvalidArgument(from + " is too large");
  std::ifstream in(from, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) return Status::IoError("cannot read " + from);
  return run::WriteFileAtomically(to, bytes.str());
}

int RunSelect(const SelectOptions& o) {
  auto fail = [](const Status& s) { return Fail("select", s); };
  auto files = CandidateFiles(o.candidates);
  if (!files.ok()) return fail(files.status());
  std::string where;
  auto seeds = SelectionSeeds(o, &where);
  if (!seeds.ok()) return fail(seeds.status());
  const int threads = ThreadCount(o.threads);
  std::fprintf(stderr, "selecting among %zu checkpoint(s) on %zu episodes (%s), %d thread(s)\n",
               files->size(), seeds->size(), where.c_str(), threads);
  std::vector<Scored> scored;
  std::vector<std::string> skipped;  // candidates that would not load
  std::optional<bool> hardcore;
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t k = 0; k < files->size(); ++k) {
    const std::string& file = (*files)[k];
    auto policy = worker::LoadCheckpointPolicy(file);
    if (!policy.ok()) {  // a damaged file costs its own row, not the others'
      std::fprintf(stderr, "  [%zu/%zu] skipped %s: %s\n", k + 1, files->size(), file.c_str(),
                   policy.status().message().c_str());
      skipped.push_back(file);
      continue;
    }
    if (o.hardcore) policy->config.hardcore = true;
    if (hardcore && *hardcore != policy->config.hardcore) {
      return fail(Status::InvalidArgument(
          file + " was trained on " + env::EnvId(policy->config.hardcore) + ", " +
          scored.front().file + " on " + env::EnvId(*hardcore) +
          ": their scores do not compare; add --hardcore to score every one on hardcore"));
    }
    hardcore = policy->config.hardcore;
    scored.push_back(Score(file, worker::RunPolicyOutcomes(*policy, *seeds, threads, {})));
    std::fprintf(stderr, "  [%zu/%zu] %s: mean %.2f (%.1f s)\n", k + 1, files->size(), file.c_str(),
                 scored.back().mean,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  if (scored.empty()) {
    return fail(Status::CorruptData("none of the " + std::to_string(files->size()) +
                                    " checkpoint(s) could be read (above: why)"));
  }
  size_t best = 0;
  for (size_t k = 1; k < scored.size(); ++k) {
    if (scored[k].mean > scored[best].mean) best = k;
  }
  std::printf("%s, %zu episodes, %s; noise-free, true reward\n\n", env::EnvId(*hardcore),
              seeds->size(), where.c_str());
  std::printf(
      "| checkpoint | mean | std | finished | fell | timed out | best minus it (paired) |\n"
      "|---|---|---|---|---|---|---|\n");
  std::vector<std::string> within;
  for (size_t k = 0; k < scored.size(); ++k) {
    const Scored& s = scored[k];
    std::string versus = "best";
    if (k != best) {
      const auto [diff, se] = PairedDifference(scored[best], s);
      versus = StrFormat("%.2f +- %.2f", diff, se);
      if (diff <= 2 * se) within.push_back(s.file);
    }
    std::printf("| %s | %.2f | %.1f | %d | %d | %d | %s |\n", s.file.c_str(), s.mean, s.std,
                s.ends.finished, s.ends.fallen, s.ends.timed_out, versus.c_str());
  }
  std::printf("\nbest: %s, mean %.2f\n", scored[best].file.c_str(), scored[best].mean);
  if (!skipped.empty()) {
    std::printf("skipped %zu checkpoint(s) that could not be read:", skipped.size());
    for (const auto& f : skipped) std::printf(" %s", f.c_str());
    std::printf("\n");
  }
  if (!within.empty()) {
    std::printf("within 2 standard errors of it (not told apart by these episodes):");
    for (const auto& f : within) std::printf(" %s", f.c_str());
    std::printf("\n");
  }
  if (!o.out.empty()) {
    if (Status s = CopyCheckpoint(scored[best].file, o.out); !s.ok()) return fail(s);
    std::printf(
        "wrote %s (a copy of %s); score it once on the test seeds with `strider "
        "evaluate %s`\n",
        o.out.c_str(), scored[best].file.c_str(), o.out.c_str());
  }
  return 0;
}

}  // namespace

void RegisterSelect(CLI::App& app, Commands& commands) {
  auto [cmd, o] = commands.Add<SelectOptions>(
      app, "select", "Pick the best of a run's checkpoints on fresh validation episodes",
      RunSelect);
  cmd->add_option("candidates", o->candidates, "Run folders and checkpoint files")->required();
  cmd->add_option("--episodes", o->episodes,
                  "Episodes, on the selection seeds 2^30 + 2^29 + 0, 1, ... (validation seeds "
                  "no run's own evaluations use)")
      ->check(CLI::Range(1, 100000));
  AddSeedsFlag(cmd, &o->seeds, " instead, inside the validation range [2^30, 2^31)");
  AddThreadsFlag(cmd, &o->threads);
  cmd->add_flag("--hardcore", o->hardcore,
                "Score every candidate on BipedalWalkerHardcore-v3, whatever it trained on");
  cmd->add_option("--out", o->out, "Copy the best checkpoint to this file");
}

}  // namespace strider::app
