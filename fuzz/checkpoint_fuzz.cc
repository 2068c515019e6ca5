// Fuzz target: a checkpoint's bytes, through what `--resume` and
// `--init-from` apply (ParseCheckpoint, FromWire for its configuration,
// EsState::RestoreFrom and WarmStartFrom). Invariants: a refusal is a Status
// with a message; a restored state saves back exactly what it restored, and
// the generation it serves, and the next one after an update, are data
// every worker accepts (ValidateGenerationData), so a hostile checkpoint
// cannot make a run whose workers refuse every unit.
#include <cmath>
#include <cstring>

#include "common/policy_network.h"
#include "common/policy_spec.h"
#include "coordinator/es_state.h"
#include "fuzz/fuzz_support.h"
#include "proto/convert.h"
#include "run/run_files.h"
#include "worker/unit_evaluator.h"

namespace strider::fuzz {
namespace {

using coordinator::EsState;
using coordinator::UnitKindTag;
using coordinator::UnitSpec;

void CheckServes(const EsState& state) {
  wire::GenerationData data;
  state.FillGenerationData(&data);
  const auto err = worker::ValidateGenerationData(data, state.config());
  if (!err.ok()) std::fprintf(stderr, "generation data refused: %s\n", err.message().c_str());
  STRIDER_FUZZ_CHECK(err.ok());
}

// The smallest valid result of a unit: episodes of one step, no observations.
wire::UnitResult Minimal(const UnitSpec& u) {
  wire::UnitResult r;
  r.set_generation(0);
  r.set_unit_id(u.id);
  const size_t n = u.items.size() * (u.kind == UnitKindTag::kTrain ? 2 : 1);
  for (size_t k = 0; k < n; ++k) {
    auto* o = r.add_outcomes();
    o->set_ret(static_cast<double>(k % 7) - 3.0);
    o->set_steps(1);
  }
  if (u.kind == UnitKindTag::kTrain) {
    proto::ToWire(common::ObsStats(common::kPolicyObsSize), r.mutable_obs_stats());
  }
  return r;
}

// One generation with minimal results; the next generation must be servable.
void CheckUpdate(EsState state) {
  const std::vector<UnitSpec> units = state.MakeUnits();
  if (units.size() > 4096) return;  // too slow to be worth it per input
  for (const UnitSpec& u : units) {
    wire::UnitResult r = Minimal(u);
    r.set_generation(state.generation());
    const auto checked = state.CheckResult(u, r);
    STRIDER_FUZZ_CHECK(checked.ok());
    state.StoreResult(u, *checked);
  }
  (void)state.Update();
  CheckServes(state);
}

void CheckRestored(const EsState& state, const wire::EsCheckpoint& ckpt) {
  wire::EsCheckpoint saved;
  state.SaveTo(&saved);
  STRIDER_FUZZ_CHECK(saved.generation() == ckpt.generation());
  STRIDER_FUZZ_CHECK(saved.params_size() == ckpt.params_size());
  for (int k = 0; k < ckpt.params_size(); ++k) {
    const float a = saved.params(k), b = ckpt.params(k);
    STRIDER_FUZZ_CHECK(std::memcmp(&a, &b, sizeof a) == 0);
  }
  STRIDER_FUZZ_CHECK(saved.adam_t() == ckpt.adam_t());
  STRIDER_FUZZ_CHECK(saved.obs_totals().SerializeAsString() ==
                     ckpt.obs_totals().SerializeAsString());
  STRIDER_FUZZ_CHECK(saved.episode_step_cap() == ckpt.episode_step_cap());
  CheckServes(state);
}

}  // namespace

void OneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto ckpt = run::ParseCheckpoint(bytes, "fuzz.pb");
  if (!ckpt.ok()) {
    STRIDER_FUZZ_CHECK(!ckpt.status().message().empty());
    return;
  }
  STRIDER_FUZZ_CHECK(ckpt->format_version() == run::kCheckpointFormat);
  const auto config = proto::FromWire(ckpt->config());
  if (!config.ok()) return;
  // Valid but huge networks and populations are legitimate; they only cost
  // memory and time here, not coverage.
  const int n = common::PolicyNumParams(*config);
  if (n > 100000 || config->population > 20000) return;
  const bool update = static_cast<int64_t>(n) * config->population <= 4000000;

  coordinator::EsState restored(*config);
  if (Status err = restored.RestoreFrom(*ckpt); !err.ok()) {
    STRIDER_FUZZ_CHECK(!err.message().empty());
  } else {
    CheckRestored(restored, *ckpt);
    if (update && !restored.finished()) CheckUpdate(restored);
  }
  coordinator::EsState warm(*config);
  if (Status err = warm.WarmStartFrom(*ckpt); !err.ok()) {
    STRIDER_FUZZ_CHECK(!err.message().empty());
  } else {
    STRIDER_FUZZ_CHECK(warm.generation() == 0);
    CheckServes(warm);
    if (update && !warm.finished()) CheckUpdate(warm);
  }
}

}  // namespace strider::fuzz
