// What one parity case measured: groups of exact comparisons (each counted,
// with the first mismatches kept), input errors, and for episodes where the
// trajectory first differed. Formatting is in parity_format.h.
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

// The trajectory from reset(seed) with the recorded actions
// (parity_trajectory.h); every value of it is an exact check of the
// "trajectory" group, these are what the report says about it.
struct TrajectoryMeasures {
  int ref_steps = 0;        // recorded step lines
  int our_steps = 0;        // steps our episode ran (it stops at its own end)
  int first_mismatch = -1;  // -1: none; 0: the state after reset; t: step t
  // max |ours - recorded| over the observation at the first mismatch (0 if
  // only a flag or the state differed there).
  double first_mismatch_obs_drift = 0;
  double our_return = 0;  // rewards summed in step order from 0.0
  double ref_return = 0;
};

struct EpisodeMeasures {
  std::string variant;  // "normal" / "hardcore"
  std::string policy;   // "zero" / "random" / "heuristic"
  int64_t seed = 0;
  int formula_steps = 0;  // step lines whose obs/reward/termination were recomputed
  TrajectoryMeasures trajectory;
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

  CheckGroup& Group(const std::string& name);
  bool exact_ok() const;
  bool ok() const { return exact_ok() && input_errors.empty(); }
  int64_t exact_compared() const;
  int64_t exact_mismatches() const;
};

}  // namespace strider::parity
