// A run's config through its wire message and back (proto::ToWire, then
// proto::FromWire): what a worker is told, for the tests that check a key
// survives the trip.
#pragma once

#include "proto/convert.h"

namespace strider::testing {

// FromWire of ToWire(c); the message itself in *msg if asked.
template <typename Config, typename Msg = typename proto::WireOf<Config>::type>
auto ThroughTheWire(const Config& c, Msg* msg = nullptr) {
  Msg m;
  proto::ToWire(c, &m);
  if (msg != nullptr) *msg = m;
  return proto::FromWire(m);
}

}  // namespace strider::testing
