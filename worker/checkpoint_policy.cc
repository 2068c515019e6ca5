#include "worker/checkpoint_policy.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <memory>
#include <mutex>
#include <thread>

#include "common/policy_network.h"
#include "config/a3c_shape.h"
#include "proto/convert.h"
#include "run/a3c_checkpoint.h"
#include "run/run_files.h"
#include "worker/episode_runner.h"

namespace strider::worker {

namespace {

// An A3C checkpoint's noise-free policy (run::A3cPolicyParams).
StatusOr<CheckpointPolicy> FromA3c(const run::CheckpointBytes& file) {
  auto ckpt = run::ParseA3cCheckpoint(file.bytes, file.path);
  if (!ckpt.ok()) return ckpt.status();
  CheckpointPolicy p;
  p.algorithm = "a3c";
  p.config = config::PolicyConfigOf(ckpt->config);
  p.params = run::A3cPolicyParams(*ckpt);
  assert(static_cast<int>(p.params.size()) == common::PolicyNumParams(p.config));
  p.normalizer.Update(ckpt->obs_totals);
  p.obs_totals = ckpt->obs_totals;
  p.generation = ckpt->message.env_steps();
  return p;
}

}  // namespace

StatusOr<CheckpointPolicy> LoadCheckpointPolicy(const std::string& path) {
  auto file = run::ReadCheckpointBytes(path);
  if (!file.ok()) return file.status();
  auto kind = run::CheckpointAlgorithm(file->bytes, file->path);
  if (!kind.ok()) return kind.status();
  if (*kind == run::CheckpointKind::kA3c) {
    auto p = FromA3c(*file);
    if (p.ok()) p->checksummed = file->checksummed;
    return p;
  }
  auto ckpt = run::ParseCheckpoint(file->bytes, file->path);
  if (!ckpt.ok()) return ckpt.status();
  auto config = proto::FromWire(ckpt->config());
  if (!config.ok()) return config.status().Context("checkpoint " + path);
  auto stats = proto::FromWire(ckpt->obs_totals(), common::kPolicyObsSize);
  if (!stats.ok()) return stats.status().Context("checkpoint " + path);
  CheckpointPolicy p;
  p.config = *config;
  p.params.assign(ckpt->params().begin(), ckpt->params().end());
  p.normalizer.Update(*stats);
  p.obs_totals = *stats;
  p.generation = ckpt->generation();
  p.checksummed = file->checksummed;
  const int want = common::PolicyNumParams(p.config);
  if (static_cast<int>(p.params.size()) != want) {
    return Status::CorruptData("checkpoint " + path + " holds " + std::to_string(p.params.size()) +
                               " parameters, its configuration's network has " +
                               std::to_string(want));
  }
  return p;
}

void ForEachEpisode(size_t count, int threads,
                    const std::function<std::function<void(size_t k)>()>& make_episode,
                    const std::function<void(size_t done)>& progress) {
  std::atomic<size_t> next{0}, done{0};
  std::mutex mu;
  auto work = [&] {
    const std::function<void(size_t)> episode = make_episode();
    for (size_t k; (k = next.fetch_add(1)) < count;) {
      episode(k);
      const size_t d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> l(mu);
        progress(d);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(work);
  for (auto& t : pool) t.join();
}

std::vector<double> RunPolicyEpisodes(const CheckpointPolicy& policy,
                                      const std::vector<uint64_t>& seeds, int threads,
                                      const std::function<void(size_t done)>& progress) {
  std::vector<double> returns;
  for (const auto& o : RunPolicyOutcomes(policy, seeds, threads, progress))
    returns.push_back(o.ret);
  return returns;
}

std::vector<EpisodeOutcome> RunPolicyOutcomes(const CheckpointPolicy& policy,
                                              const std::vector<uint64_t>& seeds, int threads,
                                              const std::function<void(size_t done)>& progress,
                                              const env::TerrainOptions& terrain) {
  PolicySnapshot snap;
  snap.params = policy.params;
  snap.normalizer = policy.normalizer;
  std::vector<EpisodeOutcome> outcomes(seeds.size());
  ForEachEpisode(
      seeds.size(), threads,
      [&]() -> std::function<void(size_t)> {
        auto runner = std::make_shared<EpisodeRunner>(policy.config);
        runner->set_terrain(terrain);
        return [&, runner](size_t k) {
          outcomes[k] = runner->Run(snap.params.data(), snap, seeds[k], 0, true, nullptr);
        };
      },
      progress);
  return outcomes;
}

}  // namespace strider::worker
