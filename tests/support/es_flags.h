// The command-line flags of a small ES run, by name, for the process tests:
//
//   const std::vector<std::string> kRun =
//       EsFlags({.seed = 7, .generations = 4, .population = 24, .eval_every = 3});
//
// gives {"--seed", "7", "--generations", "4", "--population", "24",
// "--eval-every", "3"}; a field left out passes no flag of its own (the
// config's value holds), but for eval_every, always passed.
#pragma once

#include <string>
#include <vector>

namespace strider::testing {

// The committed walking policy, to start a run from (--init-from): its
// episodes run long (~0.5 s a generation on 2 cores), so that a kill lands
// mid-run.
inline constexpr char kCommittedWalker[] = STRIDER_SOURCE_DIR "/policies/es_bipedal_walker.pb";

struct EsRun {
  int seed = 0;
  int generations = 0;
  const char* init_from = nullptr;  // --init-from a checkpoint; none: from scratch
  int population = 0;
  int eval_every = 0;
  int eval_episodes = 0;               // 0: the config's
  std::vector<std::string> more = {};  // any other flags, after those above
  bool quiet = false;                  // --quiet, last
};

inline std::vector<std::string> EsFlags(const EsRun& r) {
  std::vector<std::string> f = {"--seed", std::to_string(r.seed), "--generations",
                                std::to_string(r.generations)};
  if (r.init_from != nullptr) f.insert(f.end(), {"--init-from", r.init_from});
  f.insert(f.end(), {"--population", std::to_string(r.population), "--eval-every",
                     std::to_string(r.eval_every)});
  if (r.eval_episodes != 0) f.insert(f.end(), {"--eval-episodes", std::to_string(r.eval_episodes)});
  f.insert(f.end(), r.more.begin(), r.more.end());
  if (r.quiet) f.push_back("--quiet");
  return f;
}

}  // namespace strider::testing
