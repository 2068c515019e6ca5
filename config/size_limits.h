// Every size limit on what strider sends and stores, in one place: the
// decoders of messages and files enforce them (proto/codec.h's WireLimits,
// run/run_files.h, run/config_file.h, run/tensorboard_reader.h,
// proto/curve_keys.h), and config validation checks a run against them before
// anything starts (CheckEsSizes, CheckA3cSizes), so that a network too large
// for a message or a checkpoint is refused up front, naming the limit, rather
// than failing mid-run.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/status.h"

namespace strider::config {

// --- Messages (each ZeroMQ frame, as received) ---
inline constexpr size_t kMaxHeaderBytes = 512;      // a message's header frame
inline constexpr size_t kMaxBodyBytes = 64u << 20;  // a message's body: parameters dominate
// --- Files ---
inline constexpr size_t kMaxCheckpointBytes = 256u << 20;  // a checkpoint file
inline constexpr size_t kMaxConfigBytes = 1u << 20;        // a TOML run configuration
inline constexpr size_t kMaxEventRecordBytes = 16u << 20;  // one TensorBoard event record
inline constexpr size_t kMaxEventFileBytes = 1u << 30;     // a TensorBoard event file
inline constexpr size_t kMaxKeyFileBytes = 4096;           // a CURVE key file
inline constexpr size_t kMaxAllowlistBytes = 1u << 20;     // a CURVE allowlist file
inline constexpr size_t kMaxAllowlistKeys = 10000;         // keys in an allowlist

struct EsConfig;
struct A3cConfig;

// The largest message and checkpoint file a run of `c` makes, in bytes (upper
// bounds: every field at its widest encoding).
struct RunSizes {
  int64_t params = 0;             // the network's parameter count
  uint64_t message_bytes = 0;     // its largest message (ES: a unit with its generation's data)
  uint64_t checkpoint_bytes = 0;  // a checkpoint file
};
RunSizes EsRunSizes(const EsConfig& c);
RunSizes A3cRunSizes(const A3cConfig& c);

// Refuses a config whose messages or checkpoints are over the limits above,
// naming the limit, the sizes and the fix. Called by the configs' validation
// (after their range checks).
Status CheckEsSizes(const EsConfig& c);
Status CheckA3cSizes(const A3cConfig& c);

}  // namespace strider::config
