// The text `strider parity` prints: one line per case, and a summary of many
// cases.
#pragma once

#include <string>
#include <vector>

#include "parity/parity_report.h"

namespace strider::parity {

// One line (no newline) saying what was compared, e.g.
// "normal_zero.jsonl:1 normal/zero seed=0: exact ok (...); trajectory: 122
// steps from reset bit-identical, ...", or what failed, with the first
// messages.
std::string FormatCase(const CaseReport& report);

struct ParitySummary {
  int cases = 0;
  int rng_cases = 0, terrain_cases = 0, episode_cases = 0, input_cases = 0;
  int failed_cases = 0;
  int64_t exact_compared = 0;
  int64_t exact_mismatches = 0;
  int64_t input_errors = 0;
  int64_t formula_steps = 0;
  int64_t trajectory_steps = 0;     // steps our episodes ran from reset
  int identical_trajectories = 0;   // episodes with no trajectory mismatch
  std::vector<int> first_mismatch;  // the others' first differing step (0 = reset)
  bool ok() const { return failed_cases == 0; }
};

ParitySummary Summarize(const std::vector<CaseReport>& reports);
std::string FormatSummary(const ParitySummary& summary);

}  // namespace strider::parity
