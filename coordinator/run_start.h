// Where a --resume continues from, for the ES and A3C run records
// (es_run_record.h, a3c_run_record.h): the checkpoint chosen in the run
// folder (the newest good one, with fall_back), then loaded, and what the
// command asks of its configuration held against it (ApplyResumeRequest).
// The rest of a run's start is the peer-serving loop's (peer_server.h).
#pragma once

#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <spdlog/spdlog.h>

#include "base/status.h"
#include "config/settings.h"
#include "run/atomic_file.h"
#include "run/run_files.h"
#include "run/settings_toml.h"

namespace strider::coordinator {

// The path of the checkpoint a --resume continues from (run::FindResumePoint
// with `prefix` and `check`); the fall-back warning, if any, is logged.
StatusOr<std::string> ResumePath(const std::string& run_dir, const std::string& prefix,
                                 const std::function<Status(const run::CheckpointBytes&)>& check,
                                 bool fall_back);

// The checkpoint a --resume continues from: ResumePath with `parse`
// (run::ParseCheckpoint, run::ParseA3cCheckpoint) checking each candidate,
// then `load` reading the one chosen, whose path is put in `*path`. The error
// starts "cannot resume: ".
template <typename Parse, typename Load>
auto LoadResumePoint(const std::string& run_dir, const std::string& prefix, bool fall_back,
                     Parse parse, Load load, std::string* path) -> decltype(load(*path)) {
  auto from = ResumePath(
      run_dir, prefix,
      [&](const run::CheckpointBytes& f) { return parse(f.bytes, f.path).status(); }, fall_back);
  if (!from.ok()) return from.status().Context("cannot resume");
  *path = *from;
  auto loaded = load(*path);
  if (!loaded.ok()) return loaded.status().Context("cannot resume");
  return loaded;
}

// A resumed run's new length: `*length` (its `key`, "generations" or
// "total_steps", as the checkpoint saved it) becomes `wanted`. A change must
// be past the `done` part of the run, or it is a kInvalidArgument error that
// says so; it is logged.
template <typename T>
Status Lengthen(const char* key, uint64_t done, T wanted, T* length) {
  static_assert(std::is_integral_v<T>);
  if (wanted == *length) return Status::Ok();
  if (wanted <= 0 || static_cast<uint64_t>(wanted) <= done) {
    return Status::InvalidArgument("cannot resume: " + std::string(key) + " " +
                                   std::to_string(wanted) + " is not more than the " +
                                   std::to_string(done) + " the run has done; give a larger one");
  }
  spdlog::info("the run's {} changed from {} to {}", key, *length, wanted);
  *length = wanted;
  return Status::Ok();
}

// What a --resume command asks of the run's configuration: the config its
// --config file and setting flags give (resolved as a new run's would be)
// and the keys they name. The same command with --resume added (a requeued
// Slurm job, a new pod) asks for what the run has.
template <typename C>
struct ResumeRequest {
  C config;
  std::set<std::string> keys;
};

// Holds `asked` against `*saved`, the checkpoint's config of `table`, and
// changes `*saved` where it may, logging each change: every key it names
// must have the saved value, but for the run's length (`length_key`, the
// member `length`), which may grow past `done` (Lengthen), and the keys
// marked on_resume (what the run measures and when); a changed config is
// saved again as RUN_DIR/config.toml (`to_toml`). Any other key that
// differs is a kInvalidArgument error that lists each with both values and
// what to do, and nothing is changed.
template <typename C, typename T>
Status ApplyResumeRequest(const ResumeRequest<C>& asked, const config::Settings<C>& table,
                          const char* length_key, T C::*length, uint64_t done,
                          const std::string& run_dir, std::string (*to_toml)(const C&), C* saved) {
  std::string differ, may_change;
  struct Change {
    const config::Setting<C>* setting;
    std::string from, to;
  };
  std::vector<Change> changes;
  for (const config::Setting<C>& s : table) {
    if (s.on_resume) may_change.append(", ").append(s.key);
  }
  for (const std::string& key : asked.keys) {
    const config::Setting<C>* s = config::FindSetting(table, key);
    if (s == nullptr || key == length_key) continue;
    const std::string want = run::toml_keys::SettingToToml(*s, asked.config);
    const std::string have = run::toml_keys::SettingToToml(*s, *saved);
    if (want == have) continue;
    if (s->on_resume) {
      changes.push_back({s, have, want});
      continue;
    }
    differ.append(differ.empty() ? "" : ", ").append(key + " = " + want);
    differ.append(" (the run's: " + have + ")");
  }
  if (!differ.empty()) {
    return Status::InvalidArgument(
        "cannot resume: the command asks for " + differ +
        "; a resumed run keeps the configuration its checkpoint saved, but for its length (" +
        length_key + ") and what it measures and when (" + may_change.substr(2) +
        "): drop those, or start a new run from this one's policy with --init-from " + run_dir +
        "/checkpoints/latest.pb");
  }
  const std::string before = to_toml(*saved);
  if (asked.keys.count(length_key) > 0) {
    if (Status s = Lengthen(length_key, done, asked.config.*length, &(saved->*length)); !s.ok())
      return s;
  }
  for (const Change& c : changes) {
    std::visit([&](auto m) { saved->*m = asked.config.*m; }, c.setting->member);
    spdlog::info("the run's {} changed from {} to {}", c.setting->key, c.from, c.to);
  }
  const std::string after = to_toml(*saved);
  if (after == before) return Status::Ok();
  return run::WriteFileAtomically(run_dir + "/config.toml", after).Context("cannot resume");
}

}  // namespace strider::coordinator
