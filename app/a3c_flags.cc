#include "app/a3c_flags.h"

#include <utility>

#include "app/a3c_evaluator.h"
#include "app/run_config.h"
#include "run/a3c_config_file.h"

namespace strider::app {

void AddA3cFlags(CLI::App* cmd, A3cFlags* f) {
  const std::string g = "A3C (with --algo a3c)";
  cmd->add_option("--total-steps", f->total_steps, "A3C: env steps of training")->group(g);
  cmd->add_option("--envs-per-learner", f->envs_per_learner,
                  "A3C: environments each learner steps side by side")
      ->group(g);
  cmd->add_option("--n-steps", f->n_steps, "A3C: steps per environment per push")->group(g);
  cmd->add_option("--learning-rate", f->learning_rate, "A3C: RMSProp step size at the start")
      ->group(g);
  cmd->add_option("--eval-every-steps", f->eval_every_steps,
                  "A3C: evaluate every this many env steps (0 = never)")
      ->group(g);
  cmd->add_option("--max-staleness", f->max_staleness,
                  "A3C: drop pushes computed on parameters this many versions old")
      ->group(g);
}

StatusOr<config::A3cConfig> ResolveA3cConfig(const EsFlags& es, const A3cFlags& f) {
  return ResolveRunConfig(es, run::LoadA3cConfigFile, config::ValidateA3cConfig,
                          [&es, &f](config::A3cConfig& c) {
                            if (es.history) c.history = *es.history;
                            // checked by CLI11
                            if (es.policy) c.policy = *common::ParsePolicyKind(*es.policy);
                            if (es.lstm_size) c.lstm_size = *es.lstm_size;
                            if (f.total_steps) c.total_steps = *f.total_steps;
                            if (f.eval_every_steps) c.eval_every_steps = *f.eval_every_steps;
                            if (f.envs_per_learner) c.envs_per_learner = *f.envs_per_learner;
                            if (f.n_steps) c.n_steps = *f.n_steps;
                            if (f.max_staleness) c.max_staleness = *f.max_staleness;
                            if (f.learning_rate) c.learning_rate = *f.learning_rate;
                          });
}

StatusOr<coordinator::A3cServerOptions> A3cServerOptionsFromFlags(
    const CLI::App& cmd, const EsFlags& es, const A3cFlags& f, coordinator::ServerOptions server) {
  for (const char* flag :
       {"--generations", "--population", "--eval-every", "--sigma", "--step-size"}) {
    if (cmd.count(flag) > 0) {
      return Status::InvalidArgument(
          std::string(flag) +
          " is an ES flag; A3C runs take --total-steps, --envs-per-learner, "
          "--n-steps, --learning-rate, --eval-every-steps, --max-staleness, "
          "--history, --policy, --lstm-size (or a --config file with the keys of "
          "config/a3c_config.h)");
    }
  }
  coordinator::A3cServerOptions o;
  o.server = std::move(server);
  o.server.run_dir = cmd.count("--out") > 0 ? es.out : "runs/a3c";
  o.server.resume = es.resume;
  o.server.init_from = es.init_from;
  o.server.fall_back = es.fall_back;
  o.evaluate = MakeA3cEvaluator();
  if (!es.resume) {
    auto config = SaveNewRunConfig(ResolveA3cConfig(es, f), o.server.run_dir, run::A3cConfigToToml);
    if (!config.ok()) return config.status();
    o.config = *config;
  }
  return o;
}

}  // namespace strider::app
