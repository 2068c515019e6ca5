#include "app/es_flags.h"

#include <utility>

#include "app/run_config.h"
#include "app/unit_referee.h"
#include "config/es_settings.h"
#include "run/config_file.h"

namespace strider::app {

void AddEsFlags(CLI::App* cmd, EsFlags* f) {
  cmd->add_option("--config", f->config_file, "TOML run configuration (keys: config/es_config.h)")
      ->check(CLI::ExistingFile);
  AddSettingFlags(cmd, config::EsSettings(), &f->settings);
  cmd->add_option("--out", f->out, "Run folder: config.toml, checkpoints/, metrics.jsonl");
  cmd->add_option("--init-from", f->init_from,
                  "Warm start: begin from this checkpoint's policy and observation statistics, "
                  "an ES or an A3C one's (the same network, or an MLP into an LSTM with the "
                  "same history and hidden layers), with a fresh optimizer")
      ->check(CLI::ExistingPath);
  cmd->add_flag("--resume", f->resume,
                "Continue the run in --out from its latest checkpoint, bit-identically "
                "(its saved configuration: flags must agree with it, but for its length, "
                "--generations or --total-steps, which may grow, and what it measures and when: "
                "evaluations, checkpoints, heartbeats)");
  cmd->add_flag("--fall-back", f->fall_back,
                "With --resume: if the latest checkpoint is damaged, resume from the newest good "
                "one (with a warning) instead of refusing");
}

StatusOr<coordinator::CoordinatorOptions> CoordinatorOptionsFromFlags(
    const EsFlags& f, coordinator::ServerOptions server) {
  coordinator::CoordinatorOptions co;
  co.server = std::move(server);
  if (Status s = RunConfigFromFlags(f, f.out, &co.config, &co.resume_request); !s.ok()) {
    return s;
  }
  co.server.init_from = f.init_from;
  co.referee = MakeUnitReferee();
  co.server.run_dir = f.out;
  co.server.resume = f.resume;
  co.server.fall_back = f.fall_back;
  return co;
}

}  // namespace strider::app
