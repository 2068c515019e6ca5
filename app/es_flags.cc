#include "app/es_flags.h"

#include <utility>

#include "app/run_config.h"
#include "app/unit_referee.h"
#include "run/config_file.h"

namespace strider::app {

void AddEsFlags(CLI::App* cmd, EsFlags* f) {
  cmd->add_option("--config", f->config_file, "TOML run configuration (keys: config/es_config.h)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", f->seed, "Run seed (noise, environment seeds, initial parameters)");
  cmd->add_option("--generations", f->generations, "Generations to run")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--population", f->population, "Episodes per generation (even)");
  cmd->add_option("--history", f->history, "Observations stacked as the policy's input");
  cmd->add_option("--policy", f->policy, "Policy network: mlp, or lstm (an LSTM cell, then an MLP)")
      ->check(CLI::IsMember({"mlp", "lstm"}));
  cmd->add_option("--lstm-size", f->lstm_size, "LSTM cell size (with --policy lstm)");
  cmd->add_option("--eval-every", f->eval_every, "Evaluate every K generations (0 = never)");
  cmd->add_option("--eval-episodes", f->eval_episodes, "Held-out episodes per evaluation");
  cmd->add_option("--sigma", f->sigma, "Noise standard deviation");
  cmd->add_option("--step-size", f->step_size, "Adam step size");
  cmd->add_flag("--hardcore", f->hardcore, "Train on BipedalWalkerHardcore-v3");
  cmd->add_option("--out", f->out, "Run folder: config.toml, checkpoints/, metrics.jsonl")
      ->capture_default_str();
  cmd->add_option("--init-from", f->init_from,
                  "Warm start: begin from this checkpoint's policy and observation statistics "
                  "(the same network, or an MLP into an LSTM with the same history and hidden "
                  "layers), with a fresh optimizer")
      ->check(CLI::ExistingPath);
  cmd->add_flag("--resume", f->resume,
                "Continue the run in --out from its latest checkpoint, bit-identically "
                "(its saved configuration is used)");
  cmd->add_flag("--fall-back", f->fall_back,
                "With --resume: if the latest checkpoint is damaged, resume from the newest good "
                "one (with a warning) instead of refusing");
}

StatusOr<config::EsConfig> ResolveEsConfig(const EsFlags& f) {
  return ResolveRunConfig(f, run::LoadEsConfigFile, config::ValidateEsConfig,
                          [&f](config::EsConfig& c) {
                            if (f.generations) c.generations = *f.generations;
                            if (f.population) c.population = *f.population;
                            if (f.history) c.history = *f.history;
                            if (f.policy)
                              c.policy = *common::ParsePolicyKind(*f.policy);  // checked by CLI11
                            if (f.lstm_size) c.lstm_size = *f.lstm_size;
                            if (f.eval_every) c.eval_every = *f.eval_every;
                            if (f.sigma) c.sigma = *f.sigma;
                            if (f.step_size) c.step_size = *f.step_size;
                          });
}

StatusOr<coordinator::CoordinatorOptions> CoordinatorOptionsFromFlags(
    const EsFlags& f, coordinator::ServerOptions server) {
  coordinator::CoordinatorOptions co;
  co.server = std::move(server);
  if (!f.resume) {
    auto config = SaveNewRunConfig(ResolveEsConfig(f), f.out, run::EsConfigToToml);
    if (!config.ok()) return config.status();
    co.config = *config;
  }
  co.server.init_from = f.init_from;
  co.referee = MakeUnitReferee();
  co.server.run_dir = f.out;
  co.server.resume = f.resume;
  co.server.fall_back = f.fall_back;
  return co;
}

}  // namespace strider::app
