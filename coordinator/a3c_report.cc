#include "coordinator/a3c_report.h"

#include <algorithm>
#include <cstdio>

#include "common/policy_spec.h"

namespace strider::coordinator {
namespace {

double StalenessMean(const std::vector<uint64_t>& hist) {
  double sum = 0, n = 0;
  for (size_t s = 0; s < hist.size(); ++s) {
    sum += static_cast<double>(s) * static_cast<double>(hist[s]);
    n += static_cast<double>(hist[s]);
  }
  return n > 0 ? sum / n : 0.0;
}

// The mean log-std of the policy's actions.
double LogStd(const A3cRunRecord& run) {
  double log_std = 0;
  for (int k = 0; k < common::kPolicyActionSize; ++k) {
    log_std += run.ps.params()[static_cast<size_t>(run.model.policy_params() + k)];
  }
  return log_std / common::kPolicyActionSize;
}

}  // namespace

void RecentReturns::Add(const wire::A3cPush& push) {
  for (const auto& e : push.episodes()) {
    returns_.push_back(e.ret());
    if (returns_.size() > kWindow) returns_.pop_front();
  }
}

double RecentReturns::mean() const {
  if (returns_.empty()) return 0;
  double s = 0;
  for (double r : returns_) s += r;
  return s / static_cast<double>(returns_.size());
}

RunReport A3cProgressReport(const A3cProgressFigures& f) {
  const ParamServer& ps = f.run.ps;
  const double np = std::max<double>(1.0, static_cast<double>(f.interval.pushes));
  RunReport r;
  r.Add("row", "progress")
      .Add("env_steps_total", f.run.counters.env_steps)
      .Add("elapsed_seconds", f.elapsed_seconds)
      .Add("version", ps.version())
      .Add("mean_return", f.train_return, "train/mean_return")
      .Add("eval_return", nullptr)
      .Add("episodes", f.run.counters.episodes)
      .Add("steps_per_second", static_cast<double>(f.interval.steps) / f.seconds,
           "perf/env_steps_per_second")
      .Add("pushes_per_second", static_cast<double>(f.interval.pushes) / f.seconds,
           "perf/pushes_per_second")
      .Add("pushes_applied", ps.count(PushOutcome::kApplied))
      .Add("pushes_stale", ps.count(PushOutcome::kDroppedStale))
      .Add("pushes_duplicate", ps.count(PushOutcome::kDuplicate))
      .Add("pushes_invalid", ps.count(PushOutcome::kInvalid))
      .Add("staleness_histogram", ps.staleness_histogram())
      .Add("staleness_mean", StalenessMean(ps.staleness_histogram()), "perf/staleness_mean")
      .Add("lr_scale", f.run.LrScale())
      .Add("policy_loss", f.interval.policy_loss / np, "train/policy_loss")
      .Add("value_loss", f.interval.value_loss / np, "train/value_loss")
      .Add("entropy", f.interval.entropy / np)
      .Add("log_std", LogStd(f.run), "train/log_std")
      .Add("workers", f.workers, "run/workers")
      .Add("bytes_in", f.bytes_in)
      .Add("bytes_out", f.bytes_out)
      .Add("bytes_in_per_second", static_cast<double>(f.bytes_in) / f.seconds)
      .Add("bytes_out_per_second", static_cast<double>(f.bytes_out) / f.seconds)
      .Add("rejected", f.rejected)
      .Add("auth", f.auth);
  return r;
}

std::string A3cProgressLine(const A3cProgressFigures& f) {
  const uint64_t steps = f.run.counters.env_steps, total = f.run.config.total_steps;
  const double sps = static_cast<double>(f.interval.steps) / f.seconds;
  const double pps = static_cast<double>(f.interval.pushes) / f.seconds;
  char eval[32] = "       -";
  if (f.last_eval) std::snprintf(eval, sizeof eval, "%8.2f", *f.last_eval);
  const double left = static_cast<double>(total - std::min(steps, total));
  char line[320];
  std::snprintf(
      line, sizeof line,
      "steps %11llu / %llu (%5.1f%%) %6.0f/s | pushes %5.0f/s stale %llu dup %llu | "
      "return %8.2f | eval %s | workers %2zu | wire %6.1f/%6.1f MB/s | %7.1f s, ETA %5.0f s",
      static_cast<unsigned long long>(steps), static_cast<unsigned long long>(total),
      100.0 * static_cast<double>(steps) / static_cast<double>(total), sps, pps,
      static_cast<unsigned long long>(f.run.ps.count(PushOutcome::kDroppedStale)),
      static_cast<unsigned long long>(f.run.ps.count(PushOutcome::kDuplicate)), f.train_return,
      eval, f.workers, static_cast<double>(f.bytes_in) / f.seconds / 1e6,
      static_cast<double>(f.bytes_out) / f.seconds / 1e6, f.elapsed_seconds,
      sps > 0 ? left / sps : 0.0);
  return line;
}

RunReport A3cEvalReport(const A3cEvalSnapshot& s, const A3cEvalResult& r) {
  RunReport report;
  report.Add("row", "eval")
      .Add("env_steps_total", s.env_steps)
      .Add("elapsed_seconds", s.elapsed)
      .Add("version", s.version)
      .Add("mean_return", s.train_return)
      .Add("eval_return", r.mean, "eval/return")
      .Add("eval_std", r.std)
      .Add("eval_steps", r.steps);
  return report;
}

std::string A3cEvalLine(const A3cEvalSnapshot& s, const A3cEvalResult& r, int episodes,
                        double best) {
  char line[160];
  std::snprintf(line, sizeof line, "eval at %llu steps: %.2f +- %.2f over %d episodes (best %.2f)",
                static_cast<unsigned long long>(s.env_steps), r.mean, r.std, episodes,
                std::max(best, r.mean));
  return line;
}

}  // namespace strider::coordinator
