// The text `strider parity` prints: one line per case, and a summary of many
// cases with aggregate drift statistics.
#pragma once

#include <string>
#include <vector>

#include "parity/parity_report.h"

namespace strider::parity {

// One line (no newline) saying what was compared and measured, e.g.
// "normal_zero.jsonl:1 normal/zero seed=0: exact ok (...); mass err 3e-08;
// replay: ...", or what failed, with the first messages.
std::string FormatCase(const CaseReport& report);

struct ParitySummary {
  int cases = 0;
  int rng_cases = 0, terrain_cases = 0, episode_cases = 0, input_cases = 0;
  int failed_cases = 0;
  int64_t exact_compared = 0;
  int64_t exact_mismatches = 0;
  int64_t input_errors = 0;
  int64_t tolerance_failures = 0;
  int64_t formula_steps = 0;
  double max_mass_rel_error = 0;
  double max_center_abs_error = 0;
  // Over episodes with a replay (sorted ascending, for medians).
  std::vector<double> step1_drift;
  std::vector<double> steps1_10_drift;
  std::vector<double> reset_state_drift;
  std::vector<int> first_over_1e3;  // 0 = never
  std::vector<int> length_diff;     // ours - recorded
  std::vector<double> return_diff;  // ours - recorded
  bool ok() const { return failed_cases == 0; }
};

ParitySummary Summarize(const std::vector<CaseReport>& reports);
std::string FormatSummary(const ParitySummary& summary);

}  // namespace strider::parity
