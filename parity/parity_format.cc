#include "parity/parity_format.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace strider::parity {
namespace {

std::string Printf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string Printf(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string FirstStep(int t) { return t == 0 ? std::string("never") : "t=" + std::to_string(t); }

std::string FormatReplay(const ReplayMeasures& m) {
  std::string s =
      Printf("replay: reset state %.1e obs %.1e, step1 %.1e, steps1-10 %.1e (hull x %.1e)",
             m.reset_state_drift, m.reset_obs_drift, m.step1_drift, m.steps1_10_drift,
             m.steps1_10_hull_x_drift);
  s += ", >1e-3 " + FirstStep(m.first_over_1e3) + ", >1e-1 " + FirstStep(m.first_over_1e1);
  s += Printf(", len %d vs %d%s, ret %.2f vs %.2f", m.our_steps, m.ref_steps,
              m.continued_past_recording ? " (policy past recording)" : "", m.our_return,
              m.ref_return);
  return s;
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
        s += Printf("%d steps formulas", r.episode->formula_steps);
      } else {
        s += g.name();
      }
    }
    s += Printf("; %lld values)", static_cast<long long>(r.exact_compared()));
  } else {
    s += Printf("exact: %lld of %lld values differ (", static_cast<long long>(r.exact_mismatches()),
                static_cast<long long>(r.exact_compared()));
    bool first = true;
    for (const CheckGroup& g : r.groups) {
      if (g.ok()) continue;
      if (!first) s += ", ";
      first = false;
      s += Printf("%s %lld/%lld", g.name().c_str(), static_cast<long long>(g.mismatches()),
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
    if (m.size() > 1) s += Printf(" (+%zu more)", m.size() - 1);
  }
  if (r.episode) {
    const EpisodeMeasures& e = *r.episode;
    if (e.mass_rel_error >= 0) {
      s += Printf("; mass/inertia rel err %.1e, centre abs err %.1e", e.mass_rel_error,
                  e.center_abs_error);
    }
    if (!r.tolerance_failures.empty()) s += " TOLERANCE FAIL " + r.tolerance_failures.front();
    s += "; " + FormatReplay(e.replay);
  }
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
    s.tolerance_failures += static_cast<int64_t>(r.tolerance_failures.size());
    if (!r.episode) continue;
    const EpisodeMeasures& e = *r.episode;
    s.formula_steps += e.formula_steps;
    s.max_mass_rel_error = std::max(s.max_mass_rel_error, e.mass_rel_error);
    s.max_center_abs_error = std::max(s.max_center_abs_error, e.center_abs_error);
    const ReplayMeasures& m = e.replay;
    if (m.step1_drift >= 0) s.step1_drift.push_back(m.step1_drift);
    if (m.steps1_10_drift >= 0) s.steps1_10_drift.push_back(m.steps1_10_drift);
    s.reset_state_drift.push_back(m.reset_state_drift);
    s.first_over_1e3.push_back(m.first_over_1e3);
    s.length_diff.push_back(m.our_steps - m.ref_steps);
    s.return_diff.push_back(m.our_return - m.ref_return);
  }
  return s;
}

std::string FormatSummary(const ParitySummary& s) {
  std::string out = Printf(
      "summary: %d cases (%d rng, %d terrain, %d episodes, %d unreadable lines), %d failed: "
      "%lld exact mismatches in %lld values, %lld input errors, %lld tolerance failures",
      s.cases, s.rng_cases, s.terrain_cases, s.episode_cases, s.input_cases, s.failed_cases,
      static_cast<long long>(s.exact_mismatches), static_cast<long long>(s.exact_compared),
      static_cast<long long>(s.input_errors), static_cast<long long>(s.tolerance_failures));
  if (s.episode_cases == 0) return out;
  out +=
      Printf("; formulas on %lld steps; mass/inertia rel err max %.1e, centre abs err max %.1e",
             static_cast<long long>(s.formula_steps), s.max_mass_rel_error, s.max_center_abs_error);
  auto max_of = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  };
  std::vector<int> first;  // episodes that drifted past 1e-3
  for (int t : s.first_over_1e3) {
    if (t > 0) first.push_back(t);
  }
  std::vector<double> abs_len, abs_ret;
  for (int d : s.length_diff) abs_len.push_back(std::abs(d));
  for (double d : s.return_diff) abs_ret.push_back(std::abs(d));
  out += Printf(
      "; replay drift: reset state max %.1e, step1 median %.1e max %.1e, steps1-10 median %.1e "
      "max %.1e, >1e-3 in %zu/%zu episodes (first at t median %.0f, min %d)",
      max_of(s.reset_state_drift), Median(s.step1_drift), max_of(s.step1_drift),
      Median(s.steps1_10_drift), max_of(s.steps1_10_drift), first.size(), s.first_over_1e3.size(),
      Median(first), first.empty() ? 0 : *std::min_element(first.begin(), first.end()));
  out += Printf("; |len diff| median %.0f max %.0f, |ret diff| median %.2f max %.2f",
                Median(abs_len), max_of(abs_len), Median(abs_ret), max_of(abs_ret));
  return out;
}

}  // namespace strider::parity
