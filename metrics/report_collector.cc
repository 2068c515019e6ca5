#include "metrics/report_collector.h"

#include <map>

namespace strider::metrics {
namespace {

// What the common keys mean (docs/prometheus.md lists them all); others get
// a generic help line.
const std::map<std::string, std::string, std::less<>>& Help() {
  static const std::map<std::string, std::string, std::less<>> help = {
      {"generation", "ES: the generation last reported"},
      {"mean_return", "Mean training return (ES: of the generation; A3C: recent episodes)"},
      {"max_return", "ES: best training return of the generation"},
      {"min_return", "ES: worst training return of the generation"},
      {"eval_return", "Mean return of the last held-out evaluation"},
      {"env_steps_total", "Environment steps of the run so far (training and evaluation)"},
      {"steps_per_second", "Environment steps per second over the last report's span"},
      {"workers", "Workers (A3C: learners) alive at the report"},
      {"units_reassigned", "ES: work units of the generation given to another worker"},
      {"units_backed_up", "ES: work units of the generation also given to a backup worker"},
      {"generation_seconds", "ES: wall time of the generation"},
      {"coordinator_busy_seconds", "ES: coordinator busy time (wall) in the generation"},
      {"coordinator_cpu_seconds", "ES: the coordinator loop thread's CPU time in the generation"},
      {"elapsed_seconds", "Wall time since the run (or its resume) started"},
      {"staleness_mean", "A3C: mean staleness of the pushes so far"},
  };
  return help;
}

}  // namespace

std::string ReportCollector::MetricName(const std::string& key) {
  std::string name = "strider_" + key;
  for (char& c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!ok) c = '_';
  }
  return name;
}

void ReportCollector::Report(const nlohmann::ordered_json& row) {
  // An A3C evaluation's row: its other figures are of the snapshot it
  // evaluated, older than the progress rows' (env steps must not go back).
  const auto kind = row.find("row");
  const bool eval_row = kind != row.end() && *kind == "eval";
  std::lock_guard<std::mutex> lock(mu_);
  for (const auto& [key, value] : row.items()) {
    if (eval_row && key.rfind("eval_", 0) != 0) continue;
    double v = 0;
    if (value.is_boolean()) {
      v = value.get<bool>() ? 1.0 : 0.0;
    } else if (value.is_number()) {
      v = value.get<double>();
    } else {
      continue;  // null keeps the last value; strings, arrays, objects are not samples
    }
    auto it = values_.begin();
    while (it != values_.end() && it->first != key) ++it;
    if (it == values_.end()) {
      values_.emplace_back(key, v);
    } else {
      it->second = v;
    }
  }
}

std::vector<prometheus::MetricFamily> ReportCollector::Collect() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<prometheus::MetricFamily> out;
  out.reserve(values_.size());
  for (const auto& [key, value] : values_) {
    const bool counter = key.size() > 6 && key.compare(key.size() - 6, 6, "_total") == 0;
    const auto help = Help().find(key);
    prometheus::MetricFamily f{
        MetricName(key),
        help != Help().end() ? help->second : "The run report's " + key + " (metrics.jsonl)",
        counter ? prometheus::MetricType::Counter : prometheus::MetricType::Gauge,
        {}};
    prometheus::ClientMetric m;
    (counter ? m.counter.value : m.gauge.value) = value;
    f.metric.push_back(std::move(m));
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace strider::metrics
