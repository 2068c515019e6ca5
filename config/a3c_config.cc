#include "config/a3c_config.h"

#include "config/a3c_settings.h"

namespace strider::config {

Status ValidateA3cConfig(const A3cConfig& c) {
  if (Status s = CheckSettings(c, A3cSettings()); !s.ok()) return s;
  if (Status s = CheckPolicyConsistency(c); !s.ok()) return s;
  if (Status s = ValidateCurriculumKeys(c.hardcore, c.curriculum_start, c.curriculum_steps > 0,
                                        "curriculum_steps", c.obstacles);
      !s.ok())
    return s;
  if (c.value_warmup_steps > c.total_steps)
    return Status::InvalidArgument(
        "config: value_warmup_steps must be at most total_steps (0 = no warm-up)");
  return CheckA3cSizes(c);  // the network against the message and checkpoint limits
}

}  // namespace strider::config
