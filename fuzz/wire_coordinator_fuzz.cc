// Fuzz target: a message as the coordinator receives it (header + body
// frames, fuzz_support.h), through the decoders and checks the coordinator
// applies (DecodeHeader, DecodeBody, the scheduler's unit bookkeeping,
// EsState::CheckResult), as Coordinator::Handle and HandleResult do.
// Invariants: a refusal has a kind and a message; an accepted header has this
// run's version, a known kind and this run's id (or is HELLO); an accepted
// result has the outcomes its unit needs, all finite and in range, and, stored
// with the rest of the generation, gives an update whose next generation's
// data every worker accepts (ValidateGenerationData).
#include <cmath>
#include <optional>
#include <vector>

#include "coordinator/es_state.h"
#include "coordinator/unit_scheduler.h"
#include "fuzz/fuzz_support.h"
#include "proto/codec.h"
#include "proto/convert.h"
#include "worker/unit_evaluator.h"

namespace strider::fuzz {
namespace {

using coordinator::EsState;
using coordinator::UnitKindTag;
using coordinator::UnitSpec;

// A generation with every unit's result already in (plausible synthetic
// ones): the fuzzed result replaces its unit's before the update.
struct Fixture {
  config::EsConfig config = CoordinatorConfig();
  EsState filled{config};
  std::vector<UnitSpec> units = filled.MakeUnits();

  Fixture() {
    for (const UnitSpec& u : units) {
      const auto checked = filled.CheckResult(u, Synthetic(u));
      STRIDER_FUZZ_CHECK(checked.ok());
      filled.StoreResult(u, *checked);
    }
  }
  static wire::UnitResult Synthetic(const UnitSpec& u) {
    wire::UnitResult r;
    r.set_unit_id(u.id);
    const int n = static_cast<int>(u.items.size()) * (u.kind == UnitKindTag::kTrain ? 2 : 1);
    for (int k = 0; k < n; ++k) {
      auto* o = r.add_outcomes();
      o->set_ret(static_cast<double>(u.id * 10 + static_cast<uint64_t>(k)) - 20.0);
      o->set_steps(50 + static_cast<uint32_t>(k));
    }
    if (u.kind == UnitKindTag::kTrain) {
      common::ObsStats s(common::kPolicyObsSize);
      for (int k = 0; k < common::kPolicyObsSize; ++k) {
        s.sum[k] = 0.5 * k;
        s.sumsq[k] = 2.0 + k;
      }
      s.count = 10;
      proto::ToWire(s, r.mutable_obs_stats());
    }
    return r;
  }
};

const Fixture& F() {
  static const Fixture f;
  return f;
}

void CheckAcceptedResult(const UnitSpec& unit, const wire::UnitResult& r,
                         const config::EsConfig& config) {
  const int per_item = unit.kind == UnitKindTag::kTrain ? 2 : 1;
  STRIDER_FUZZ_CHECK(r.outcomes_size() == per_item * static_cast<int>(unit.items.size()));
  uint64_t steps = 0;
  for (const auto& o : r.outcomes()) {
    STRIDER_FUZZ_CHECK(std::isfinite(o.ret()));
    STRIDER_FUZZ_CHECK(o.steps() >= 1 && o.steps() <= 1600);  // the normal walker's limit
    steps += o.steps();
  }
  if (unit.kind == UnitKindTag::kTrain) {
    const auto stats = proto::FromWire(r.obs_stats(), common::kPolicyObsSize);
    STRIDER_FUZZ_CHECK(stats.ok());
    STRIDER_FUZZ_CHECK(stats->count <= static_cast<double>(steps));
  }
  // Stored with the rest of the generation, the update must give a next
  // generation that the workers take.
  EsState state = F().filled;
  const auto checked = state.CheckResult(unit, r);
  STRIDER_FUZZ_CHECK(checked.ok());
  state.StoreResult(unit, *checked);
  (void)state.Update();
  wire::GenerationData next;
  state.FillGenerationData(&next);
  const auto err = worker::ValidateGenerationData(next, config);
  if (!err.ok()) std::fprintf(stderr, "next generation refused: %s\n", err.message().c_str());
  STRIDER_FUZZ_CHECK(err.ok());
}

void HandleResult(std::string_view body) {
  const proto::WireLimits limits;
  wire::UnitResult r;
  if (Status rej = proto::DecodeBody(body, limits, &r); !rej.ok()) return CheckRejection(rej);
  const Fixture& f = F();
  coordinator::UnitScheduler scheduler;
  scheduler.StartGeneration(0, f.units);
  if (r.generation() != scheduler.generation()) return;  // stale
  if (r.unit_id() >= scheduler.num_units()) return;      // invalid
  const UnitSpec& unit = scheduler.unit(r.unit_id());
  if (Status err = f.filled.CheckResult(unit, r).status(); !err.ok()) {
    STRIDER_FUZZ_CHECK(!err.message().empty());
    return;
  }
  STRIDER_FUZZ_CHECK(scheduler.Complete(r.generation(), r.unit_id()) ==
                     coordinator::Completion::kAccepted);
  STRIDER_FUZZ_CHECK(scheduler.Complete(r.generation(), r.unit_id()) ==
                     coordinator::Completion::kDuplicate);
  CheckAcceptedResult(unit, r, f.config);
}

}  // namespace

void OneInput(const uint8_t* data, size_t size) {
  const Frames frames = SplitFrames(data, size);
  const proto::WireLimits limits;
  wire::Header h;
  if (Status rej = proto::DecodeHeader(frames.header, limits, kRunId, &h); !rej.ok()) {
    CheckRejection(rej);
    return;
  }
  STRIDER_FUZZ_CHECK(h.protocol_version() == proto::kProtocolVersion);
  STRIDER_FUZZ_CHECK(wire::Kind_IsValid(h.kind()) && h.kind() != wire::KIND_UNSPECIFIED);
  STRIDER_FUZZ_CHECK(h.kind() == wire::HELLO || h.run_id() == kRunId);
  switch (h.kind()) {
    case wire::HELLO: {
      wire::Hello hello;
      if (Status rej = proto::DecodeBody(frames.body, limits, &hello); !rej.ok())
        CheckRejection(rej);
      break;
    }
    case wire::UNIT_RESULT:
      HandleResult(frames.body);
      break;
    default:  // HEARTBEAT, WORK_REQUEST and BYE carry nothing; the rest is refused
      break;
  }
}

}  // namespace strider::fuzz
