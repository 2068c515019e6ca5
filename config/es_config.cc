#include "config/es_config.h"

#include "config/es_settings.h"
#include "config/policy_settings.h"

namespace strider::config {
namespace {

Status Bad(const std::string& what) { return Status::InvalidArgument("config: " + what); }

}  // namespace

Status CheckPolicyConsistency(const common::PolicySpec& p) {
  using common::Activation, common::MeanOutput, common::ObsTransform, common::PolicyKind;
  if (p.conv.size() != p.conv_kernels.size())
    return Bad("conv_kernels must give one kernel width per conv layer (conv has " +
               std::to_string(p.conv.size()) + ", conv_kernels " +
               std::to_string(p.conv_kernels.size()) + ")");
  if (!p.conv.empty() && p.policy != PolicyKind::kLstm)
    return Bad("conv needs policy = \"lstm\" (the convolutions feed the LSTM cell)");
  if (p.policy == PolicyKind::kMixture &&
      (p.activation != Activation::kTanh || p.mean_output != MeanOutput::kTanh ||
       p.obs_transform != ObsTransform::kNormalize))
    return Bad(
        "activation, mean_output and obs_transform are for policy = \"mlp\" or \"lstm\": a "
        "mixture's experts and gate are tanh networks on the normalised input; leave them at "
        "their defaults");
  return Status::Ok();
}

Status ValidatePolicySpec(const common::PolicySpec& p) {
  if (Status s = CheckSettings(p, PolicySettings()); !s.ok()) return s;
  return CheckPolicyConsistency(p);
}

Status ValidateCurriculumKeys(bool hardcore, double start, bool has_ramp, const char* ramp_key,
                              uint32_t obstacles, const std::string& prefix) {
  const std::string start_key = prefix + "curriculum_start", obstacles_key = prefix + "obstacles";
  if (start < 1 && !has_ramp)
    return Bad(start_key + " < 1 needs " + ramp_key + " > 0, the ramp's length");
  if (obstacles == 0 || (obstacles & ~env::kAllObstacles) != 0)
    return Bad(obstacles_key + " must list one or more of \"stump\", \"stairs\", \"pit\"");
  if (!hardcore && (start < 1 || obstacles != env::kAllObstacles))
    return Bad(start_key + " and " + obstacles_key +
               " apply to hardcore terrain only; set hardcore = true");
  return Status::Ok();
}

Status ValidateEsConfig(const EsConfig& c) {
  if (Status s = CheckSettings(c, EsSettings()); !s.ok()) return s;
  if (Status s = CheckPolicyConsistency(c); !s.ok()) return s;
  if (c.stall_penalty != 0 && c.stall_steps == 0)
    return Bad("stall_penalty needs stall_steps > 0 (the steps after which a walker has stalled)");
  if (Status s =
          ValidateCurriculumKeys(c.hardcore, c.curriculum_start, c.curriculum_generations > 0,
                                 "curriculum_generations", c.obstacles);
      !s.ok())
    return s;
  if (c.mix_share > 0) {
    if (Status s =
            ValidateCurriculumKeys(c.hardcore, c.mix_curriculum_start, c.curriculum_generations > 0,
                                   "curriculum_generations", c.mix_obstacles, "mix_");
        !s.ok())
      return s;
  } else if (c.mix_curriculum_start != 1.0 || c.mix_obstacles != env::kAllObstacles ||
             c.mix_fall_penalty.has_value()) {
    return Bad("mix_obstacles, mix_curriculum_start and mix_fall_penalty need mix_share > 0");
  }
  if (c.population % 2 != 0) return Bad("population must be even (antithetic pairs)");
  if (static_cast<int64_t>(c.population) / 2 * c.episodes_per_candidate > 1000000)
    return Bad("population / 2 * episodes_per_candidate must be at most 1000000 episode pairs");
  return CheckEsSizes(c);  // the network against the message and checkpoint limits
}

}  // namespace strider::config
