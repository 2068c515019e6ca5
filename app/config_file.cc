#include "app/config_file.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

#include <toml++/toml.h>

namespace strider::app {
namespace {

using Setter = std::function<std::optional<std::string>(const toml::node&, common::EsConfig&)>;

template <typename T>
Setter Int(T common::EsConfig::*field) {
  return [field](const toml::node& n, common::EsConfig& c) -> std::optional<std::string> {
    // Integers only: toml++ converts a float like 4e22 to int64_t without a
    // range check (undefined behaviour; found by fuzz/config_fuzz.cc).
    const auto v = n.is_integer() ? n.value<int64_t>() : std::nullopt;
    if (!v) return "must be an integer";
    if (*v < 0) return "must not be negative";
    // Not narrowed: 4294967298 must not become population 2.
    if (static_cast<uint64_t>(*v) > static_cast<uint64_t>(std::numeric_limits<T>::max()))
      return "must be at most " + std::to_string(std::numeric_limits<T>::max());
    c.*field = static_cast<T>(*v);
    return std::nullopt;
  };
}
Setter Real(double common::EsConfig::*field) {
  return [field](const toml::node& n, common::EsConfig& c) -> std::optional<std::string> {
    const auto v = n.value<double>();
    if (!v) return "must be a number";
    c.*field = *v;
    return std::nullopt;
  };
}
Setter Bool(bool common::EsConfig::*field) {
  return [field](const toml::node& n, common::EsConfig& c) -> std::optional<std::string> {
    if (!n.is_boolean()) return "must be true or false";
    c.*field = *n.value<bool>();
    return std::nullopt;
  };
}

const std::map<std::string, Setter>& Keys() {
  static const std::map<std::string, Setter> keys = {
      {"hardcore", Bool(&common::EsConfig::hardcore)},
      {"history", Int(&common::EsConfig::history)},
      {"max_episode_steps", Int(&common::EsConfig::max_episode_steps)},
      {"hidden",
       [](const toml::node& n, common::EsConfig& c) -> std::optional<std::string> {
         const toml::array* a = n.as_array();
         if (a == nullptr || a->empty() || a->size() > 8) return "must be a list of 1 to 8 sizes";
         c.hidden.clear();
         for (const auto& e : *a) {
           const auto v = e.is_integer() ? e.value<int64_t>() : std::nullopt;
           if (!v || *v < 1 || *v > 4096) return "sizes must be integers in [1, 4096]";
           c.hidden.push_back(static_cast<int>(*v));
         }
         return std::nullopt;
       }},
      {"seed", Int(&common::EsConfig::seed)},
      {"population", Int(&common::EsConfig::population)},
      {"pairs_per_unit", Int(&common::EsConfig::pairs_per_unit)},
      {"sigma", Real(&common::EsConfig::sigma)},
      {"step_size", Real(&common::EsConfig::step_size)},
      {"l2_coeff", Real(&common::EsConfig::l2_coeff)},
      {"fall_penalty", Bool(&common::EsConfig::fall_penalty)},
      {"adaptive_episode_cap", Bool(&common::EsConfig::adaptive_episode_cap)},
      {"generations", Int(&common::EsConfig::generations)},
      {"eval_every", Int(&common::EsConfig::eval_every)},
      {"eval_episodes", Int(&common::EsConfig::eval_episodes)},
      {"checkpoint_every", Int(&common::EsConfig::checkpoint_every)},
      {"lease_ms", Int(&common::EsConfig::lease_ms)},
      {"heartbeat_ms", Int(&common::EsConfig::heartbeat_ms)},
  };
  return keys;
}

}  // namespace

StatusOr<common::EsConfig> LoadEsConfigFile(const std::string& path, common::EsConfig c) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return Status::Error("cannot read config " + path + ": " + ec.message());
  if (size > kMaxConfigBytes) {
    return Status::Error("config " + path + " is larger than " + std::to_string(kMaxConfigBytes) +
                         " bytes");
  }
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return ParseEsConfig(text.str(), path, std::move(c));
}

StatusOr<common::EsConfig> ParseEsConfig(std::string_view text, const std::string& path,
                                         common::EsConfig c) {
  if (text.size() > kMaxConfigBytes) {
    return Status::Error("config " + path + " is larger than " + std::to_string(kMaxConfigBytes) +
                         " bytes");
  }
  toml::table table;
  try {  // this toml++ build reports syntax errors by exception; none escapes here
    table = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << "config " << path << ":" << e.source().begin.line << ": " << e.description();
    return Status::Error(msg.str());
  }
  for (const auto& [key, node] : table) {
    const std::string k(key.str());
    auto it = Keys().find(k);
    if (it == Keys().end()) {
      std::string known;
      for (const auto& [name, setter] : Keys()) known += (known.empty() ? "" : ", ") + name;
      return Status::Error("config " + path + ": unknown key '" + k + "'; known keys: " + known);
    }
    if (auto err = it->second(node, c)) {
      return Status::Error("config " + path + ": " + k + " " + *err);
    }
  }
  if (Status s = common::ValidateEsConfig(c); !s.ok()) {
    return Status::Error(s.message() + " (in " + path + ")");
  }
  return c;
}

std::string EsConfigToToml(const common::EsConfig& c) {
  std::ostringstream o;
  o.precision(17);
  o << "# strider ES run configuration (keys: see common/es_config.h)\n";
  o << "hardcore = " << (c.hardcore ? "true" : "false") << "\n";
  o << "history = " << c.history << "\nmax_episode_steps = " << c.max_episode_steps << "\n";
  o << "hidden = [";
  for (size_t k = 0; k < c.hidden.size(); ++k) o << (k ? ", " : "") << c.hidden[k];
  o << "]\nseed = " << c.seed << "\npopulation = " << c.population
    << "\npairs_per_unit = " << c.pairs_per_unit << "\nsigma = " << c.sigma
    << "\nstep_size = " << c.step_size << "\nl2_coeff = " << c.l2_coeff
    << "\nfall_penalty = " << (c.fall_penalty ? "true" : "false")
    << "\nadaptive_episode_cap = " << (c.adaptive_episode_cap ? "true" : "false")
    << "\ngenerations = " << c.generations << "\neval_every = " << c.eval_every
    << "\neval_episodes = " << c.eval_episodes << "\ncheckpoint_every = " << c.checkpoint_every
    << "\nlease_ms = " << c.lease_ms << "\nheartbeat_ms = " << c.heartbeat_ms << "\n";
  return o.str();
}

}  // namespace strider::app
