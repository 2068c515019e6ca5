// Fuzz target: a run configuration file's text, through ParseEsConfig (what
// `--config F.toml` applies). Invariants: no exception escapes, a refusal is
// a Status with a message; an accepted configuration is valid, holds exactly
// the values the file gives its keys (no silent narrowing), and reads back
// the same from the TOML that `strider train` saves (EsConfigToToml).
#include <cstring>
#include <functional>
#include <map>
#include <optional>

#include <toml++/toml.h>

#include "fuzz/fuzz_support.h"
#include "proto/convert.h"
#include "run/config_file.h"

namespace strider::fuzz {
namespace {

// Whether the field `key` of `c` holds the file's value `n`.
bool Holds(const config::EsConfig& c, const std::string& key, const toml::node& n) {
  using I = std::function<int64_t(const config::EsConfig&)>;
  using D = std::function<double(const config::EsConfig&)>;
  using B = std::function<bool(const config::EsConfig&)>;
  static const std::map<std::string, I> ints = {
      {"history", [](const config::EsConfig& x) { return x.history; }},
      {"max_episode_steps", [](const config::EsConfig& x) { return x.max_episode_steps; }},
      {"seed", [](const config::EsConfig& x) { return static_cast<int64_t>(x.seed); }},
      {"population", [](const config::EsConfig& x) { return x.population; }},
      {"pairs_per_unit", [](const config::EsConfig& x) { return x.pairs_per_unit; }},
      {"episodes_per_candidate",
       [](const config::EsConfig& x) { return x.episodes_per_candidate; }},
      {"generations", [](const config::EsConfig& x) { return x.generations; }},
      {"eval_every", [](const config::EsConfig& x) { return x.eval_every; }},
      {"eval_episodes", [](const config::EsConfig& x) { return x.eval_episodes; }},
      {"checkpoint_every", [](const config::EsConfig& x) { return x.checkpoint_every; }},
      {"lease_ms", [](const config::EsConfig& x) { return x.lease_ms; }},
      {"heartbeat_ms", [](const config::EsConfig& x) { return x.heartbeat_ms; }},
      {"lstm_size", [](const config::EsConfig& x) { return x.lstm_size; }},
      {"curriculum_generations",
       [](const config::EsConfig& x) { return x.curriculum_generations; }},
      {"stall_steps", [](const config::EsConfig& x) { return x.stall_steps; }},
  };
  static const std::map<std::string, D> reals = {
      {"sigma", [](const config::EsConfig& x) { return x.sigma; }},
      {"step_size", [](const config::EsConfig& x) { return x.step_size; }},
      {"l2_coeff", [](const config::EsConfig& x) { return x.l2_coeff; }},
      {"curriculum_start", [](const config::EsConfig& x) { return x.curriculum_start; }},
      {"verify", [](const config::EsConfig& x) { return x.verify; }},
      {"stall_penalty", [](const config::EsConfig& x) { return x.stall_penalty; }},
      {"mix_share", [](const config::EsConfig& x) { return x.mix_share; }},
      {"mix_curriculum_start", [](const config::EsConfig& x) { return x.mix_curriculum_start; }},
  };
  static const std::map<std::string, B> bools = {
      {"hardcore", [](const config::EsConfig& x) { return x.hardcore; }},
      {"fall_penalty", [](const config::EsConfig& x) { return x.fall_penalty; }},
      {"adaptive_episode_cap", [](const config::EsConfig& x) { return x.adaptive_episode_cap; }},
      {"mix_fall_penalty",
       [](const config::EsConfig& x) { return x.mix_fall_penalty.value_or(false); }},
  };
  if (auto it = ints.find(key); it != ints.end()) {
    const auto v = n.value<int64_t>();
    return v && *v == it->second(c);
  }
  if (auto it = reals.find(key); it != reals.end()) {
    const auto v = n.value<double>();
    const double field = it->second(c);
    return v && std::memcmp(&*v, &field, sizeof field) == 0;  // the same bits
  }
  if (auto it = bools.find(key); it != bools.end()) {
    return n.is_boolean() && *n.value<bool>() == it->second(c);
  }
  if (key == "policy") {
    const auto v = n.value<std::string>();
    return n.is_string() && v && common::ParsePolicyKind(*v) == c.policy;
  }
  if (key == "activation" || key == "mean_output" || key == "obs_transform") {
    const auto v = n.value<std::string>();
    if (!n.is_string() || !v) return false;
    if (key == "activation") return common::ParseActivation(*v) == c.activation;
    if (key == "mean_output") return common::ParseMeanOutput(*v) == c.mean_output;
    return common::ParseObsTransform(*v) == c.obs_transform;
  }
  if (key == "hidden" || key == "conv" || key == "conv_kernels") {
    const std::vector<int>& field = key == "hidden" ? c.hidden
                                    : key == "conv" ? c.conv
                                                    : c.conv_kernels;
    const toml::array* a = n.as_array();
    if (a == nullptr || a->size() != field.size()) return false;
    for (size_t k = 0; k < a->size(); ++k) {
      const auto v = (*a)[k].value<int64_t>();
      if (!v || *v != field[k]) return false;
    }
    return true;
  }
  if (key == "obstacles" || key == "mix_obstacles") {  // names, each once, as the mask
    const toml::array* a = n.as_array();
    if (a == nullptr) return false;
    uint32_t mask = 0;
    for (const auto& e : *a) {
      const auto name = e.value<std::string>();
      const auto bit = name ? env::ObstacleBitFromName(*name) : std::nullopt;
      if (!bit || (mask & *bit)) return false;
      mask |= *bit;
    }
    return mask == (key == "obstacles" ? c.obstacles : c.mix_obstacles);
  }
  return false;  // an unknown key was accepted
}

}  // namespace

void OneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto config = run::ParseEsConfig(text, "fuzz.toml", config::EsConfig{});
  if (!config.ok()) {
    STRIDER_FUZZ_CHECK(!config.status().message().empty());
    return;
  }
  STRIDER_FUZZ_CHECK(config::ValidateEsConfig(*config).ok());
  const toml::table table =
      toml::parse(text, std::string("fuzz.toml"));  // it parsed once: no throw
  for (const auto& [key, node] : table) {
    const bool holds = Holds(*config, std::string(key.str()), node);
    if (!holds)
      std::fprintf(stderr, "key '%s' not held as written\n", std::string(key.str()).c_str());
    STRIDER_FUZZ_CHECK(holds);
  }
  config::EsConfig other;
  other.population = 2;
  other.hidden = {1};
  const auto back = run::ParseEsConfig(run::EsConfigToToml(*config), "saved.toml", other);
  STRIDER_FUZZ_CHECK(back.ok() && proto::SameEsConfig(*back, *config));
}

}  // namespace strider::fuzz
