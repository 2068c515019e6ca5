// The keys both algorithms' runs have besides the policy's, by the same names
// and meanings: hardcore, eval_episodes, heartbeat_ms, curriculum_start and
// obstacles, declared once as rows for either table (config/es_settings.cc,
// config/a3c_settings.cc) with that table's wire field numbers.
#pragma once

#include "config/settings.h"

namespace strider::config {

template <typename C>
Setting<C> HardcoreSetting(int tag) {
  return {.key = "hardcore",
          .member = &C::hardcore,
          .wire_tag = tag,
          .help = "Train on BipedalWalkerHardcore-v3",
          .flag = true};
}

template <typename C>
Setting<C> EvalEpisodesSetting(int tag) {
  return {.key = "eval_episodes",
          .member = &C::eval_episodes,
          .wire_tag = tag,
          .range = Closed(1, 100000),
          .help = "Held-out episodes per evaluation",
          .flag = true,
          .on_resume = true};
}

template <typename C>
Setting<C> HeartbeatSetting(int tag) {
  return {.key = "heartbeat_ms",
          .member = &C::heartbeat_ms,
          .wire_tag = tag,
          .range = Closed(10, 60000),
          .help = "Heartbeat interval; a peer silent for 3 is dead",
          .on_resume = true};
}

// `help` says when the ramp starts: at generation 0 (ES) or step 0 (A3C).
template <typename C>
Setting<C> CurriculumStartSetting(int tag, const char* help) {
  return {.key = "curriculum_start",
          .member = &C::curriculum_start,
          .wire_tag = tag,
          .wire = WireForm::kPresence,
          .range = Closed(0, 1, " (1 = no curriculum)"),
          .help = help};
}

template <typename C>
Setting<C> ObstaclesSetting(int tag) {
  return {.key = "obstacles",
          .member = &C::obstacles,
          .wire_tag = tag,
          .wire = WireForm::kOmitDefault,
          .help = "Obstacle kinds of the training episodes: stump, stairs, pit"};
}

}  // namespace strider::config
