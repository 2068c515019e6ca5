// What a server reports once per ES generation or A3C report period: one
// list of named values, written three ways by RunReporter: the metrics.jsonl
// row (every value, in the order added), the TensorBoard scalars (the values
// given a tag) and the console status line; and, with --metrics-listen, a
// fourth: the row's numbers as /metrics samples (metrics/report_collector.h).
//
//   RunReport r;
//   r.Add("generation", g);                              // the row only
//   r.Add("mean_return", mean, "train/mean_return");     // the row and TensorBoard
//   r.Add("eval_return", maybe_eval, "eval/return");     // null in the row, no scalar, if absent
//   r.Board("perf/bytes_in_per_second", in / seconds);   // TensorBoard only
//   reporter.Write(step, r, "of generation 5", line);
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/status.h"
#include "metrics/exporter.h"
#include "run/tensorboard_writer.h"

namespace strider::coordinator {

class RunReport {
 public:
  // `value` as the row's `key` (any JSON value: numbers, objects, null).
  RunReport& Add(const std::string& key, nlohmann::ordered_json value) {
    row_[key] = std::move(value);
    return *this;
  }
  // A number as the row's `key` and as the TensorBoard scalar `tag` (as float).
  template <typename Number>
  RunReport& Add(const std::string& key, Number value, std::string tag) {
    row_[key] = value;
    return Board(std::move(tag), static_cast<double>(value));
  }
  // An optional number: null in the row and no scalar when absent.
  RunReport& Add(const std::string& key, const std::optional<double>& value, std::string tag) {
    if (!value) return Add(key, nullptr);
    return Add(key, *value, std::move(tag));
  }
  // A TensorBoard scalar that is not in the row.
  RunReport& Board(std::string tag, double value) {
    scalars_.emplace_back(std::move(tag), static_cast<float>(value));
    return *this;
  }

  const nlohmann::ordered_json& row() const { return row_; }
  const std::vector<std::pair<std::string, float>>& scalars() const { return scalars_; }

 private:
  nlohmann::ordered_json row_ = nlohmann::ordered_json::object();
  std::vector<std::pair<std::string, float>> scalars_;
};

// Writes a server's reports into its run folder and on stdout.
class RunReporter {
 public:
  // A new TensorBoard event file in `run_dir` per session (also on --resume:
  // TensorBoard merges a folder's files). `quiet`: no console lines.
  // `metrics`: also serve each row's numbers on its /metrics (none: not).
  static StatusOr<RunReporter> Open(const std::string& run_dir, bool quiet,
                                    std::shared_ptr<metrics::Exporter> metrics = nullptr);

  // Writes `report` at `step` (the generation, or env steps): its row to
  // run_dir/metrics.jsonl, then to /metrics (so a scrape never shows a row
  // the file does not have yet); if the file's write worked and it has
  // scalars, a TensorBoard event with them (flushed); then `line` (with its
  // newline) on stdout unless quiet or empty. Returns the first write that failed, named with
  // `where`
  // ("metrics row of generation 5: ...", "TensorBoard event at 100 env
  // steps: ..."); the line is printed either way.
  Status Write(int64_t step, const RunReport& report, const std::string& where,
               const std::string& line);

 private:
  RunReporter(std::string run_dir, bool quiet, run::TensorBoardWriter tensorboard,
              std::shared_ptr<metrics::Exporter> metrics)
      : run_dir_(std::move(run_dir)),
        quiet_(quiet),
        tensorboard_(std::move(tensorboard)),
        metrics_(std::move(metrics)) {}

  std::string run_dir_;
  bool quiet_ = false;
  run::TensorBoardWriter tensorboard_;
  std::shared_ptr<metrics::Exporter> metrics_;
};

}  // namespace strider::coordinator
