#include "coordinator/es_report.h"

#include <cstdio>

#include "config/curriculum.h"

namespace strider::coordinator {

RunReport EsGenerationReport(const config::EsConfig& config, const EsGenerationFigures& f) {
  const GenerationStats& s = f.stats;
  RunReport r;
  r.Add("generation", s.generation)
      .Add("mean_return", s.mean_return, "train/mean_return")
      .Add("max_return", s.max_return, "train/max_return")
      .Add("min_return", s.min_return, "train/min_return")
      .Add("eval_return", s.eval_return, "eval/return")
      .Add("eval_std", s.eval_std ? nlohmann::ordered_json(*s.eval_std) : nullptr)
      .Add("train_steps", s.train_steps)
      .Add("eval_steps", s.eval_steps)
      .Add("env_steps_total", f.env_steps_total, "run/env_steps_total")
      .Add("steps_per_second", f.steps_per_second, "perf/env_steps_per_second")
      .Add("episode_step_cap", s.episode_step_cap);
  if (config.hardcore) {
    // The terrain the workers ran this generation's training episodes on.
    r.Add("train_difficulty", config::EsTrainingTerrain(config, s.generation).difficulty);
    if (config.mix_share > 0) {  // the mix course's, for its share of the pairs
      r.Add("mix_difficulty", config::EsMixTerrain(config, s.generation).difficulty);
    }
  }
  r.Add("workers", f.workers, "run/workers")
      .Add("units_reassigned", f.units_reassigned)
      .Add("units_backed_up", f.units_backed_up)
      .Add("late_backup_results", f.late_backup_results)
      .Add("bytes_in", f.bytes_in)
      .Add("bytes_out", f.bytes_out)
      .Add("generation_seconds", f.generation_seconds, "perf/generation_seconds")
      .Add("coordinator_busy_seconds", f.coordinator_busy_seconds)
      .Add("coordinator_cpu_seconds", f.coordinator_cpu_seconds)
      .Add("elapsed_seconds", f.elapsed_seconds)
      .Add("rejected", f.rejected)
      .Add("auth", f.auth)
      .Add("peers", f.peers)
      .Add("verify", f.verify)
      .Board("perf/bytes_in_per_second", static_cast<double>(f.bytes_in) / f.generation_seconds)
      .Board("perf/bytes_out_per_second", static_cast<double>(f.bytes_out) / f.generation_seconds);
  return r;
}

std::string EsGenerationLine(const EsGenerationFigures& f) {
  const GenerationStats& s = f.stats;
  char eval[48] = "";
  if (s.eval_return) std::snprintf(eval, sizeof eval, " eval %8.2f", *s.eval_return);
  char line[256];
  std::snprintf(line, sizeof line,
                "gen %5llu | return mean %8.2f max %8.2f min %8.2f |%s | steps %11llu "
                "(%6.0f/s) | workers %2d | wire in %7.1f kB out %7.1f kB | %7.1f s",
                static_cast<unsigned long long>(s.generation), s.mean_return, s.max_return,
                s.min_return, s.eval_return ? eval : "              ",
                static_cast<unsigned long long>(f.env_steps_total), f.steps_per_second, f.workers,
                static_cast<double>(f.bytes_in) / 1e3, static_cast<double>(f.bytes_out) / 1e3,
                f.elapsed_seconds);
  return line;
}

}  // namespace strider::coordinator
