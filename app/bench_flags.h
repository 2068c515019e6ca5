// The flags that the `strider bench ...` subcommands share, each defined once
// with one meaning: how many repetitions (the benchmarks quote medians over
// them), generations, the population, and the folder the runs go to.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace strider::app {

// --repetitions: 1 to 1000; `help` says what is repeated where it is not the
// whole measurement.
inline CLI::Option* AddRepetitionsFlag(CLI::App* cmd, int* repetitions,
                                       const std::string& help =
                                           "Repetitions; medians are "
                                           "reported") {
  return cmd->add_option("--repetitions", *repetitions, help)->check(CLI::Range(1, 1000));
}

// --generations: at least `min` (the benchmarks that drop 2 warm-up
// generations need 3).
inline CLI::Option* AddGenerationsFlag(CLI::App* cmd, int* generations, const std::string& help,
                                       int min = 3) {
  return cmd->add_option("--generations", *generations, help)->check(CLI::Range(min, 100000));
}

// --population: episodes per generation.
inline CLI::Option* AddPopulationFlag(CLI::App* cmd, int* population) {
  return cmd->add_option("--population", *population, "Episodes per generation");
}

// --out: the folder the benchmark's runs (or its one run) go to.
inline CLI::Option* AddBenchOutFlag(CLI::App* cmd, std::string* out, const std::string& help) {
  return cmd->add_option("--out", *out, help);
}

}  // namespace strider::app
