#include "coordinator/es_run_record.h"

#include <spdlog/spdlog.h>

#include "config/es_settings.h"
#include "coordinator/run_start.h"
#include "proto/convert.h"
#include "run/a3c_checkpoint.h"
#include "run/config_file.h"
#include "run/run_files.h"
#include "run/settings_toml.h"

namespace strider::coordinator {

wire::EsCheckpoint MakeEsCheckpoint(const EsState& state, const EsRunRecord& record,
                                    const ServerSocket& socket) {
  wire::EsCheckpoint c;
  c.set_format_version(run::kCheckpointFormat);
  c.set_run_id(socket.run_id());
  state.SaveTo(&c);
  c.set_env_steps(record.totals.env_steps);
  c.set_episodes(record.totals.episodes);
  c.set_elapsed_seconds(record.elapsed());
  c.set_best_eval_return(record.best_eval);
  c.set_wire_bytes_in(socket.bytes_in());
  c.set_wire_bytes_out(socket.bytes_out());
  return c;
}

wire::EsCheckpoint MakeEsBestCheckpoint(const EsState& state, const EsRunRecord& record,
                                        const ServerSocket& socket, uint64_t generation) {
  wire::EsCheckpoint c = MakeEsCheckpoint(state, record, socket);
  c.set_generation(generation);
  c.mutable_params()->Assign(record.evaluated_params.begin(), record.evaluated_params.end());
  proto::ToWire(record.evaluated_obs_totals, c.mutable_obs_totals());
  return c;
}

Status ResumeEsRun(const std::string& run_dir, bool fall_back, EsState* state, EsRunRecord* record,
                   ServerSocket* socket,
                   const std::optional<ResumeRequest<config::EsConfig>>& asked) {
  std::string from;
  auto ckpt = LoadResumePoint(
      run_dir, "gen-", fall_back, run::ParseCheckpoint,
      [](const std::string& path) { return run::LoadCheckpoint(path); }, &from);
  if (!ckpt.ok()) return ckpt.status();
  auto config = proto::FromWire(ckpt->config());
  if (!config.ok()) {
    return Status::Error(config.status().code(),
                         "cannot resume: the checkpoint's " + config.status().message());
  }
  if (asked) {
    if (Status s = ApplyResumeRequest(*asked, config::EsSettings(), "generations",
                                      &config::EsConfig::generations, ckpt->generation(), run_dir,
                                      run::ConfigToToml<config::EsConfig>, &*config);
        !s.ok()) {
      return s;
    }
  }
  *state = EsState(*config);
  if (Status err = state->RestoreFrom(*ckpt); !err.ok()) return err.Context("cannot resume");
  socket->set_run_id(ckpt->run_id());
  record->totals.env_steps = ckpt->env_steps();
  record->totals.episodes = ckpt->episodes();
  record->elapsed_before = ckpt->elapsed_seconds();
  record->best_eval = ckpt->best_eval_return();
  socket->RestoreTraffic(ckpt->wire_bytes_in(), ckpt->wire_bytes_out());
  if (Status s = run::TruncateMetrics(run_dir, state->generation()); !s.ok()) {
    return s.Context("cannot resume");
  }
  spdlog::info("resumed run {} at generation {} from {}", socket->run_id(), state->generation(),
               from);
  spdlog::info("config: {}",
               run::toml_keys::DescribeSettings(state->config(), config::EsSettings()));
  return Status::Ok();
}

Status StartEsRun(const std::string& init_from, EsState* state, ServerSocket* socket) {
  if (Status s = ValidateEsConfig(state->config()); !s.ok()) return s;
  socket->set_run_id(run::NewRunId());
  spdlog::info("config: {}",
               run::toml_keys::DescribeSettings(state->config(), config::EsSettings()));
  if (init_from.empty()) return Status::Ok();
  bool checksummed = true;
  auto init = run::LoadWarmStartCheckpoint(init_from, &checksummed);  // ES's, or A3C's policy
  if (!init.ok()) return init.status().Context("cannot warm-start");
  if (!checksummed) {
    spdlog::warn("{} has no checksum (written by an older strider): it cannot be checked",
                 init_from);
  }
  if (Status err = state->WarmStartFrom(*init); !err.ok()) {
    return err.Context("cannot warm-start from " + init_from);
  }
  spdlog::info("warm start from {}", init_from);
  return Status::Ok();
}

}  // namespace strider::coordinator
