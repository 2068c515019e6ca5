// The policy network's keys (common::PolicySpec), declared once for both
// algorithms' tables: their types, ranges and help. Each table takes them with
// its own wire field numbers and forms (PolicySetting), since the ES and A3C
// messages gained them at different times.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>

#include "common/policy_spec.h"
#include "config/settings.h"

namespace strider::config {

inline bool IsMixture(const common::PolicySpec& p) {
  return p.policy == common::PolicyKind::kMixture;
}
inline bool HasLstm(const common::PolicySpec& p) {
  return p.policy == common::PolicyKind::kLstm || p.policy == common::PolicyKind::kMixture;
}

// The ten keys, in no table's order (a table puts them where its files have them).
inline const Settings<common::PolicySpec>& PolicySettings() {
  using P = common::PolicySpec;
  static const Settings<P> table = {
      {.key = "history",
       .member = &P::history,
       .range = Closed(1, 64),
       .help = "Observations stacked as the policy's input (1 = none)",
       .flag = true},
      {.key = "policy",
       .member = &P::policy,
       .help = "Policy network: mlp, lstm (an LSTM cell, then an MLP head) or mixture (two LSTM "
               "experts and a gate)",
       .flag = true},
      {.key = "hidden",
       .member = &P::hidden,
       .range = Closed(1, 4096),
       .min_entries = 1,
       .help = "The MLP's hidden layer sizes (an LSTM policy's head's)"},
      {.key = "lstm_size",
       .member = &P::lstm_size,
       .range = Closed(1, 1024),
       .help = "LSTM cell size (policy lstm or mixture)",
       .flag = true},
      {.key = "gate_hidden",
       .member = &P::gate_hidden,
       .range = Closed(1, 1024),
       .applies = IsMixture,
       .help = "A mixture's gate: its hidden units"},
      {.key = "conv",
       .member = &P::conv,
       .range = Closed(1, 1024),
       .toml_unless_default = true,
       .help = "1-D convolutions before the LSTM cell: each layer's channels (empty = none)"},
      {.key = "conv_kernels",
       .member = &P::conv_kernels,
       .range = Closed(1, 24, " (a frame's features)"),
       .toml_unless_default = true,
       .help = "Each convolution's kernel width (as many as conv)"},
      {.key = "activation",
       .member = &P::activation,
       .toml_unless_default = true,
       .help = "The hidden layers' unit: tanh or leaky_relu"},
      {.key = "mean_output",
       .member = &P::mean_output,
       .toml_unless_default = true,
       .help = "The action mean's squashing: tanh or softsign"},
      {.key = "obs_transform",
       .member = &P::obs_transform,
       .toml_unless_default = true,
       .help = "The input stage: normalize (running statistics) or clip_scale"},
  };
  return table;
}

// The policy key `key` as a setting of config C (a PolicySpec plus its
// run's settings), carried in wire field `tag` in the form `form`.
template <typename C>
Setting<C> PolicySetting(std::string_view key, int tag, WireForm form = WireForm::kPlain,
                         std::function<bool(const C&)> needed = {}) {
  const Setting<common::PolicySpec>* p = FindSetting(PolicySettings(), key);
  if (p == nullptr) throw std::logic_error("no policy key " + std::string(key));
  Setting<C> s{.key = p->key,
               .member = std::visit([](auto m) -> SettingMember<C> { return m; }, p->member),
               .wire_tag = tag,
               .wire = form,
               .range = p->range,
               .min_entries = p->min_entries,
               .max_entries = p->max_entries,
               .needed = std::move(needed),
               .toml_unless_default = p->toml_unless_default,
               .help = p->help,
               .flag = p->flag};
  if (p->applies) s.applies = [f = p->applies](const C& c) { return f(c); };
  return s;
}

}  // namespace strider::config
