#include "python/src/generator_state.h"

#include <pybind11/pybind11.h>

namespace strider::python {
namespace {

env::uint128 Join(uint64_t hi, uint64_t lo) { return (static_cast<env::uint128>(hi) << 64) | lo; }
uint64_t High(env::uint128 v) { return static_cast<uint64_t>(v >> 64); }
uint64_t Low(env::uint128 v) { return static_cast<uint64_t>(v); }

}  // namespace

StateTuple ToTuple(const env::Pcg64State& s) {
  return {High(s.state), Low(s.state), High(s.inc), Low(s.inc), s.has_uint32, s.uinteger};
}

env::Pcg64State FromTuple(const StateTuple& t) {
  const auto& [state_hi, state_lo, inc_hi, inc_lo, has_uint32, uinteger] = t;
  if ((inc_lo & 1u) == 0) {
    throw pybind11::value_error(
        "np_random's PCG64 state has an even 'inc': not a state numpy's PCG64 can have");
  }
  return {.state = Join(state_hi, state_lo),
          .inc = Join(inc_hi, inc_lo),
          .has_uint32 = has_uint32,
          .uinteger = uinteger};
}

}  // namespace strider::python
