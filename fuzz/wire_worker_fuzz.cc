// Fuzz target: a message as a worker receives it from its coordinator (header
// + body frames, fuzz_support.h), through the decoders and checks the worker
// applies (DecodeHeader, DecodeBody, FromWire for WELCOME's configuration,
// ValidateGenerationData and SnapshotFromWire for a WORK_UNIT's data), as
// Worker::HandleMessage does. Invariants: a refusal has a kind and a message;
// an accepted configuration is valid and survives a round trip through the
// wire form; accepted generation data makes a snapshot of the right sizes
// whose policy gives finite actions in [-1, 1] (so an episode's Step cannot
// fail on it).
#include <cmath>
#include <optional>
#include <vector>

#include "common/policy_runner.h"
#include "common/policy_spec.h"
#include "fuzz/fuzz_support.h"
#include "proto/codec.h"
#include "proto/convert.h"
#include "worker/unit_evaluator.h"

namespace strider::fuzz {
namespace {

void HandleWelcome(std::string_view body) {
  wire::Welcome w;
  if (Status rej = proto::DecodeBody(body, proto::WireLimits{}, &w); !rej.ok())
    return CheckRejection(rej);
  const auto config = proto::FromWire(w.config());
  if (!config.ok()) {
    STRIDER_FUZZ_CHECK(!config.status().message().empty());
    return;
  }
  STRIDER_FUZZ_CHECK(config::ValidateEsConfig(*config).ok());
  wire::EsConfigMsg again;
  proto::ToWire(*config, &again);
  const auto back = proto::FromWire(again);
  STRIDER_FUZZ_CHECK(back.ok() && proto::SameConfig(*back, *config));
}

void CheckPolicy(const worker::PolicySnapshot& snap, const config::EsConfig& config) {
  common::PolicyRunner runner(config);
  STRIDER_FUZZ_CHECK(static_cast<int>(snap.params.size()) == runner.num_params());
  // Observations as extreme as the walker's and beyond, normalised, clipped
  // and stacked as in an episode.
  std::vector<float> obs(common::kPolicyObsSize);
  bool first = true;
  for (float scale : {0.0f, 1.0f, -1.0f, 1e30f, -1e30f}) {
    for (int k = 0; k < common::kPolicyObsSize; ++k) obs[k] = scale * static_cast<float>(k % 3 - 1);
    const common::PolicyAction action =
        first ? runner.Reset(snap.params.data(), snap.normalizer, obs.data())
              : runner.Act(obs.data());
    first = false;
    for (float a : action) STRIDER_FUZZ_CHECK(std::isfinite(a) && a >= -1.0f && a <= 1.0f);
  }
}

void HandleUnit(std::string_view body) {
  wire::WorkUnit u;
  if (Status rej = proto::DecodeBody(body, proto::WireLimits{}, &u); !rej.ok())
    return CheckRejection(rej);
  if (!u.has_data()) return;
  const config::EsConfig config = WorkerConfig();
  if (Status err = worker::ValidateGenerationData(u.data(), config); !err.ok()) {
    STRIDER_FUZZ_CHECK(!err.message().empty());
    return;
  }
  const worker::PolicySnapshot snap = worker::SnapshotFromWire(u.data());
  STRIDER_FUZZ_CHECK(snap.generation == u.data().generation());
  STRIDER_FUZZ_CHECK(snap.normalizer.dim() == common::kPolicyObsSize);
  for (int k = 0; k < common::kPolicyObsSize; ++k) {
    STRIDER_FUZZ_CHECK(std::isfinite(snap.normalizer.mean()[k]));
    STRIDER_FUZZ_CHECK(std::isfinite(snap.normalizer.std()[k]) && snap.normalizer.std()[k] > 0);
  }
  CheckPolicy(snap, config);
}

}  // namespace

void OneInput(const uint8_t* data, size_t size) {
  const Frames frames = SplitFrames(data, size);
  const proto::WireLimits limits;
  wire::Header h;
  // A worker accepts any run id in the header and compares it itself.
  if (Status rej = proto::DecodeHeader(frames.header, limits, "", &h); !rej.ok()) {
    CheckRejection(rej);
    return;
  }
  STRIDER_FUZZ_CHECK(h.protocol_version() == proto::kProtocolVersion);
  STRIDER_FUZZ_CHECK(wire::Kind_IsValid(h.kind()) && h.kind() != wire::KIND_UNSPECIFIED);
  switch (h.kind()) {
    case wire::WELCOME:
      HandleWelcome(frames.body);
      break;
    case wire::WORK_UNIT:
      HandleUnit(frames.body);
      break;
    case wire::REJECT: {
      wire::Reject r;
      if (Status rej = proto::DecodeBody(frames.body, limits, &r); !rej.ok()) CheckRejection(rej);
      break;
    }
    default:  // HEARTBEAT and BYE carry nothing; the rest is counted as unexpected
      break;
  }
}

}  // namespace strider::fuzz
