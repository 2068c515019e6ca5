// The run report's scalars as Prometheus samples: the one place a server's
// per-generation (ES) or per-report (A3C) figures reach /metrics is
// coordinator::RunReporter, which hands each row it writes to metrics.jsonl
// here. Every number (and bool, as 0/1) of the row becomes
// strider_<key>: a counter when the key ends in _total, else a gauge; strings,
// arrays and objects are left out, and a null keeps the value last reported
// (an ES row between evaluations has eval_return null). Rows merge: an A3C
// "eval" row adds only its eval_* figures to the "progress" rows' (its other
// figures are of the older snapshot it evaluated).
//
// A scrape sees one whole row, never half of one (a mutex around both).
#pragma once

#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <prometheus/collectable.h>
#include <prometheus/metric_family.h>
#include <nlohmann/json.hpp>

namespace strider::metrics {

class ReportCollector : public prometheus::Collectable {
 public:
  void Report(const nlohmann::ordered_json& row);
  std::vector<prometheus::MetricFamily> Collect() const override;

  // "strider_" + key, with anything but [A-Za-z0-9_] as '_'.
  static std::string MetricName(const std::string& key);

 private:
  mutable std::mutex mu_;
  std::vector<std::pair<std::string, double>> values_;  // in the order first reported
};

}  // namespace strider::metrics
