// Curricula over the hardcore terrain's difficulty (env/terrain.h), for
// training episodes only: the terrain a training episode runs on as a pure
// function of the run's configuration and its progress, so that the ES
// coordinator and every worker compute the same value from the same
// (config, generation), bit for bit, whatever the number of workers.
// Validation and test episodes always run the unmodified terrain
// (env::TerrainOptions{}), the true BipedalWalkerHardcore-v3 task.
#pragma once

#include <cstdint>

#include "common/es_seeds.h"
#include "config/a3c_config.h"
#include "config/es_config.h"
#include "env/terrain.h"

namespace strider::config {

// The linear ramp from `start` at progress 0 to 1 at progress `length` and
// after; 1 throughout when length is 0.
inline double CurriculumDifficulty(double start, uint64_t length, uint64_t progress) {
  if (length == 0 || progress >= length || start >= 1.0) return 1.0;
  return start + (1.0 - start) * (static_cast<double>(progress) / static_cast<double>(length));
}

// ES: the terrain of generation `generation`'s training episodes (of those
// not on the mix course, below).
inline env::TerrainOptions EsTrainingTerrain(const EsConfig& c, uint64_t generation) {
  return env::TerrainOptions{
      .difficulty = CurriculumDifficulty(
          c.curriculum_start, static_cast<uint64_t>(c.curriculum_generations), generation),
      .obstacles = c.obstacles};
}

// ES: whether antithetic pair `pair` of generation `generation` runs on the
// mix course (EsConfig::mix_share), from a hash of its environment seed.
inline bool EsMixPair(const EsConfig& c, uint64_t generation, uint64_t pair) {
  if (c.mix_share <= 0) return false;
  const uint64_t h =
      common::SplitMix64(common::TrainEnvSeed(c.seed, generation, pair) ^ 0x6d69782d636f7572ull);
  return static_cast<double>(h >> 11) * 0x1.0p-53 < c.mix_share;
}

// ES: the mix course's terrain in generation `generation`.
inline env::TerrainOptions EsMixTerrain(const EsConfig& c, uint64_t generation) {
  return env::TerrainOptions{
      .difficulty = CurriculumDifficulty(
          c.mix_curriculum_start, static_cast<uint64_t>(c.curriculum_generations), generation),
      .obstacles = c.mix_obstacles};
}

// ES: the terrain of pair `pair` of generation `generation`: the mix course
// or the main one.
inline env::TerrainOptions EsTrainingTerrain(const EsConfig& c, uint64_t generation,
                                             uint64_t pair) {
  return EsMixPair(c, generation, pair) ? EsMixTerrain(c, generation)
                                        : EsTrainingTerrain(c, generation);
}

// A3C: the terrain of an episode a learner starts after `learner_steps` env
// steps of its own (all its walkers together).
inline env::TerrainOptions A3cTrainingTerrain(const A3cConfig& c, uint64_t learner_steps) {
  return env::TerrainOptions{
      .difficulty = CurriculumDifficulty(c.curriculum_start, c.curriculum_steps, learner_steps),
      .obstacles = c.obstacles};
}

}  // namespace strider::config
