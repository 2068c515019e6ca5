// Parity of the numpy RNG port (env/rng.h) against `type:"rng"` lines:
// SeedSequence pool, generate_state words, PCG64 seeded state, the first eight
// raw 64-bit outputs and a mixed Generator call sequence, all exact.
#pragma once

#include "env/rng.h"
#include "parity/golden_json.h"
#include "parity/parity_report.h"

namespace strider::parity {

// Checks one rng line into `report` (group "rng").
void CheckRngCase(const Field& root, CaseReport& report);

// Compares a PCG64 state with a golden {state_hex, inc_hex, has_uint32,
// uinteger} object.
void ExpectPcgState(CheckGroup& group, const env::Pcg64State& ours, const Field& golden);

// Replays a golden Generator call [method, low, high, value, ...] on `rng` and
// compares the result. Refuses (as an input error) calls outside the
// Generator's contract instead of making them.
void ExpectGeneratorCall(CheckGroup& group, env::Generator& rng, const Field& call);

}  // namespace strider::parity
