// The PCG64 state of the terrain generator as Python sees it: numpy's
// `PCG64.state` dict holds the 128-bit `state` and `inc` and the 32-bit
// cache, which cross the binding as a tuple of 64-bit halves. The single
// env's np_random and its C++ Generator are kept one and the same through it.
#pragma once

#include <cstdint>
#include <tuple>

#include "env/rng.h"

namespace strider::python {

// (state_hi, state_lo, inc_hi, inc_lo, has_uint32, uinteger).
using StateTuple = std::tuple<uint64_t, uint64_t, uint64_t, uint64_t, bool, uint32_t>;

StateTuple ToTuple(const env::Pcg64State& s);
// Throws ValueError when `inc` is even (numpy's PCG64 increments are odd).
env::Pcg64State FromTuple(const StateTuple& t);

}  // namespace strider::python
