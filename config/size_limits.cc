#include "config/size_limits.h"

#include <cstdio>
#include <string>

#include "base/str_format.h"
#include "common/policy_network.h"
#include "common/policy_spec.h"
#include "config/a3c_shape.h"

namespace strider::config {
namespace {

// A packed repeated field of `n` values of `width` bytes: tag, length, data.
uint64_t Packed(int64_t n, uint64_t width) { return 1 + 10 + static_cast<uint64_t>(n) * width; }
// Everything else of a message: scalars and short strings, generously.
constexpr uint64_t kScalars = 1024;
constexpr uint64_t kEnvelope = 24;  // a checkpoint file's header (checkpoint_file.h)

std::string Mb(uint64_t bytes) {
  return StrFormat("%.1f MB", static_cast<double>(bytes) / (1u << 20));
}

// The refusal for `sizes` over a limit; OK if within both.
Status Check(const RunSizes& sizes, const std::string& network, const char* message_kind,
             uint64_t params_per_checkpoint_byte_divisor, const std::string& fix) {
  std::string over;
  if (sizes.message_bytes > kMaxBodyBytes) {
    over += std::string(message_kind) + " would be a " + Mb(sizes.message_bytes) +
            " message, over the " + Mb(kMaxBodyBytes) + " limit on a message";
  }
  if (sizes.checkpoint_bytes > kMaxCheckpointBytes) {
    if (!over.empty()) over += ", and ";
    over += "a checkpoint would be a " + Mb(sizes.checkpoint_bytes) + " file, over the " +
            Mb(kMaxCheckpointBytes) + " limit on a checkpoint";
  }
  if (over.empty()) return Status::Ok();
  const uint64_t fits =
      std::min((kMaxBodyBytes - kScalars) / 4,
               (kMaxCheckpointBytes - kScalars) / params_per_checkpoint_byte_divisor);
  return Status::InvalidArgument("config: " + network + " has " + std::to_string(sizes.params) +
                                 " parameters: " + over + " (config/size_limits.h); " + fix +
                                 " (at most about " + std::to_string(fits) + " parameters fit)");
}

}  // namespace

RunSizes EsRunSizes(const EsConfig& c) {
  RunSizes s;
  s.params = PolicyNumParams(c);  // MLP or LSTM
  // WorkUnit: items (pairs or 2 eval episodes), and GenerationData: the
  // parameters, the normaliser's mean and std.
  const int items = std::max(c.pairs_per_unit, 2);
  s.message_bytes =
      Packed(s.params, 4) + 2 * Packed(common::kPolicyObsSize, 4) + Packed(items, 5) + kScalars;
  // EsCheckpoint: parameters, Adam's two moments, the observation sums.
  s.checkpoint_bytes = kEnvelope + Packed(s.params, 4) + 2 * Packed(s.params, 8) +
                       2 * Packed(common::kPolicyObsSize, 8) + Packed(8, 5) + kScalars;
  return s;
}

RunSizes A3cRunSizes(const A3cConfig& c) {
  RunSizes s;
  s.params = common::ActorCritic(A3cShape(c)).num_params();
  // A3cParams (the parameters, the normaliser) and A3cPush (a gradient of
  // the same size, the rollout's observation sums): the larger.
  s.message_bytes = Packed(s.params, 4) + 2 * Packed(common::kPolicyObsSize, 8) + kScalars;
  // A3cCheckpoint: parameters, RMSProp's mean square, observation sums, the
  // staleness histogram.
  s.checkpoint_bytes = kEnvelope + Packed(s.params, 4) + Packed(s.params, 8) +
                       2 * Packed(common::kPolicyObsSize, 8) + Packed(c.max_staleness + 2, 10) +
                       Packed(8, 5) + kScalars;
  return s;
}

Status CheckEsSizes(const EsConfig& c) {
  return Check(EsRunSizes(c), "the policy network (" + DescribePolicy(c) + ")",
               "each generation's parameters", 20,
               "use fewer or smaller hidden layers, a shorter history, a smaller lstm_size or "
               "fewer conv channels");
}

Status CheckA3cSizes(const A3cConfig& c) {
  return Check(A3cRunSizes(c),
               "the actor-critic (" + DescribePolicy(PolicyConfigOf(c)) + ", and its value net)",
               "the parameters sent to each learner", 12,
               "use fewer or smaller hidden layers, a shorter history, a smaller lstm_size or "
               "fewer conv channels");
}

}  // namespace strider::config
