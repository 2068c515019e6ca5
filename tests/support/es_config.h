// A small ES config for the coordinator's tests, by the few keys it sets (the
// others EsConfig's defaults):
//
//   SmallEsConfig({.population = 10, .pairs_per_unit = 2, .generations = 10})
#pragma once

#include <optional>

#include "config/es_config.h"

namespace strider::testing {

// The keys, in EsConfig's order; one left out keeps its default.
struct EsKeys {
  std::optional<int> population = std::nullopt;
  std::optional<int> episodes_per_candidate = std::nullopt;
  std::optional<int> pairs_per_unit = std::nullopt;
  std::optional<int> generations = std::nullopt;
  std::optional<int> eval_every = std::nullopt;
  std::optional<int> eval_episodes = std::nullopt;
};

inline config::EsConfig SmallEsConfig(const EsKeys& k) {
  config::EsConfig c;
  c.population = k.population.value_or(c.population);
  c.episodes_per_candidate = k.episodes_per_candidate.value_or(c.episodes_per_candidate);
  c.pairs_per_unit = k.pairs_per_unit.value_or(c.pairs_per_unit);
  c.generations = k.generations.value_or(c.generations);
  c.eval_every = k.eval_every.value_or(c.eval_every);
  c.eval_episodes = k.eval_episodes.value_or(c.eval_episodes);
  return c;
}

}  // namespace strider::testing
