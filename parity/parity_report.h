// What one parity case measured: groups of exact comparisons (each counted,
// with the first mismatches kept), input errors, and for episodes the
// tolerance and replay measurements. Formatting is in parity_format.h.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "parity/golden_json.h"

namespace strider::parity {

// A named group of comparisons that must hold exactly ("terrain", "rng",
// "steps formulas", ...). Each Expect* reads the golden value through a Field;
// if that read fails, the Field has recorded an input error and the comparison
// is not counted.
class CheckGroup {
 public:
  explicit CheckGroup(std::string name) : name_(std::move(name)) {}

  // Bitwise float equality (so -0.0 != 0.0 and the golden's f32 rounding counts).
  void ExpectF32(float ours, const Field& golden);
  // Exact double equality.
  void ExpectF64(double ours, const Field& golden);
  void ExpectInt(int64_t ours, const Field& golden);
  void ExpectBool(bool ours, const Field& golden);
  void ExpectStr(const std::string& ours, const Field& golden);
  // A comparison made by the caller; `message` says what differed.
  void Expect(bool equal, const std::string& message);

  const std::string& name() const { return name_; }
  int64_t compared() const { return compared_; }
  int64_t mismatches() const { return mismatches_; }
  // The first kMaxMessages mismatch messages.
  const std::vector<std::string>& messages() const { return messages_; }
  bool ok() const { return mismatches_ == 0; }

  static constexpr size_t kMaxMessages = 5;

 private:
  void Record(bool equal, const std::string& message_if_not);
  std::string name_;
  int64_t compared_ = 0;
  int64_t mismatches_ = 0;
  std::vector<std::string> messages_;
};

// Replay of an episode on our environment with the recorded actions (open
// loop), compared with the recording. Drifts are max |ours - golden| over the
// 24 observation entries (or the 5x6 body states); -1 when not measured.
struct ReplayMeasures {
  double reset_state_drift = -1;  // state_after_reset vs our state after Reset
  double reset_obs_drift = -1;    // reset observation
  double step1_drift = -1;
  double steps1_10_drift = -1;         // max over steps 1..min(10, common length)
  double steps1_10_hull_x_drift = -1;  // |hull x| over the same steps
  int first_over_1e3 = 0;              // first step whose obs drift exceeds 1e-3; 0 = never
  int first_over_1e1 = 0;              // the same for 1e-1
  int common_steps = 0;                // steps both episodes have
  int our_steps = 0;
  int ref_steps = 0;
  double our_return = 0;
  double ref_return = 0;
  bool our_terminated = false;
  bool ref_terminated = false;
  // Steps past the recording were driven by the policy itself (zero and random
  // are open loop; heuristic continues on our observations).
  bool continued_past_recording = false;
};

struct EpisodeMeasures {
  std::string variant;  // "normal" / "hardcore"
  std::string policy;   // "zero" / "random" / "heuristic"
  int64_t seed = 0;
  int formula_steps = 0;  // step lines whose obs/reward/termination were recomputed
  // Box2D mass data vs the golden (2.3) values: the max relative error of mass
  // and inertia_about_origin, and the max absolute error (metres) of the
  // localCenter coordinates, which are near 0. -1 when not measured.
  double mass_rel_error = -1;
  double center_abs_error = -1;
  static constexpr double kMassTolerance = 1e-6;  // both, required
  ReplayMeasures replay;
};

struct CaseReport {
  std::string file;
  int line = 0;       // first line of the case
  int last_line = 0;  // last line of the case
  std::string kind;   // "rng", "terrain", "episode" or "input" (an unusable line)
  std::string label;  // "seed=3", "hardcore seed=3", "normal/zero seed=3"
  InputErrors input_errors;
  std::deque<CheckGroup> groups;  // a deque: Group() keeps references valid
  std::optional<EpisodeMeasures> episode;
  // Failures of tolerance checks that are required (mass data).
  std::vector<std::string> tolerance_failures;

  CheckGroup& Group(const std::string& name);
  bool exact_ok() const;
  bool ok() const { return exact_ok() && input_errors.empty() && tolerance_failures.empty(); }
  int64_t exact_compared() const;
  int64_t exact_mismatches() const;
};

}  // namespace strider::parity
