#include "parity/parity_format.h"

#include "base/str_format.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace strider::parity {
namespace {

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string FormatTrajectory(const TrajectoryMeasures& m) {
  std::string s;
  if (m.first_mismatch < 0) {
    s = StrFormat("trajectory: %d steps from reset bit-identical", m.our_steps);
  } else if (m.first_mismatch == 0) {
    s = StrFormat("trajectory: differs right after reset (obs drift %.1e)",
                  m.first_mismatch_obs_drift);
  } else {
    s = StrFormat("trajectory: first differs at step %d (obs drift %.1e)", m.first_mismatch,
                  m.first_mismatch_obs_drift);
  }
  return s + StrFormat(", len %d vs %d, ret %.17g vs %.17g", m.our_steps, m.ref_steps, m.our_return,
                       m.ref_return);
}

template <typename T>
double Median(std::vector<T> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? static_cast<double>(v[n / 2])
                    : 0.5 * (static_cast<double>(v[n / 2 - 1]) + static_cast<double>(v[n / 2]));
}

}  // namespace

std::string FormatCase(const CaseReport& r) {
  std::string s = BaseName(r.file) + ":" + std::to_string(r.line) + " " + r.label + ": ";
  if (!r.ok()) s += "FAIL: ";
  if (r.kind == "input") {
    s += "INPUT ERROR";
  } else if (r.exact_ok()) {
    s += "exact ok (";
    bool first = true;
    for (const CheckGroup& g : r.groups) {
      if (g.compared() == 0) continue;
      if (!first) s += ", ";
      first = false;
      if (g.name() == "formulas" && r.episode) {
        s += StrFormat("%d steps formulas", r.episode->formula_steps);
      } else {
        s += g.name();
      }
    }
    s += StrFormat("; %lld values)", static_cast<long long>(r.exact_compared()));
  } else {
    s += StrFormat("exact: %lld of %lld values differ (",
                   static_cast<long long>(r.exact_mismatches()),
                   static_cast<long long>(r.exact_compared()));
    bool first = true;
    for (const CheckGroup& g : r.groups) {
      if (g.ok()) continue;
      if (!first) s += ", ";
      first = false;
      s += StrFormat("%s %lld/%lld", g.name().c_str(), static_cast<long long>(g.mismatches()),
                     static_cast<long long>(g.compared()));
    }
    s += ")";
    for (const CheckGroup& g : r.groups) {
      if (!g.messages().empty()) {
        s += "; first: " + g.messages().front();
        break;
      }
    }
  }
  if (!r.input_errors.empty()) {
    const auto& m = r.input_errors.messages();
    s += (r.kind == "input" ? " " : "; INPUT ERROR ") + m.front();
    if (m.size() > 1) s += StrFormat(" (+%zu more)", m.size() - 1);
  }
  if (r.episode) s += "; " + FormatTrajectory(r.episode->trajectory);
  return s;
}

ParitySummary Summarize(const std::vector<CaseReport>& reports) {
  ParitySummary s;
  for (const CaseReport& r : reports) {
    ++s.cases;
    if (r.kind == "rng") ++s.rng_cases;
    if (r.kind == "terrain") ++s.terrain_cases;
    if (r.kind == "episode") ++s.episode_cases;
    if (r.kind == "input") ++s.input_cases;
    if (!r.ok()) ++s.failed_cases;
    s.exact_compared += r.exact_compared();
    s.exact_mismatches += r.exact_mismatches();
    s.input_errors += static_cast<int64_t>(r.input_errors.messages().size());
    if (!r.episode) continue;
    const EpisodeMeasures& e = *r.episode;
    const TrajectoryMeasures& m = e.trajectory;
    s.formula_steps += e.formula_steps;
    s.trajectory_steps += m.our_steps;
    if (m.first_mismatch < 0) {
      ++s.identical_trajectories;
    } else {
      s.first_mismatch.push_back(m.first_mismatch);
    }
  }
  return s;
}

std::string FormatSummary(const ParitySummary& s) {
  std::string out = StrFormat(
      "summary: %d cases (%d rng, %d terrain, %d episodes, %d unreadable lines), %d failed: "
      "%lld exact mismatches in %lld values, %lld input errors",
      s.cases, s.rng_cases, s.terrain_cases, s.episode_cases, s.input_cases, s.failed_cases,
      static_cast<long long>(s.exact_mismatches), static_cast<long long>(s.exact_compared),
      static_cast<long long>(s.input_errors));
  if (s.episode_cases == 0) return out;
  out += StrFormat("; trajectories from reset: %d of %d bit-identical (%lld steps)",
                   s.identical_trajectories, s.episode_cases,
                   static_cast<long long>(s.trajectory_steps));
  if (!s.first_mismatch.empty()) {
    out +=
        StrFormat(", the others first differ at step median %.0f, min %d", Median(s.first_mismatch),
                  *std::min_element(s.first_mismatch.begin(), s.first_mismatch.end()));
  }
  out += StrFormat("; formulas from the recorded state on %lld steps",
                   static_cast<long long>(s.formula_steps));
  return out;
}

}  // namespace strider::parity
