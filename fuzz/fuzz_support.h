// What the fuzz targets, their entry point, their replay driver and the seed
// generator share: the function each target defines, the fixtures the
// targets decode against, the one-input layout of a two-frame message, and
// the checks that turn a broken invariant into a crash (which libFuzzer
// reports with the input that caused it).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

#include "config/es_config.h"
#include "proto/codec.h"

// Aborts when an invariant of an accepted or refused input does not hold.
#define STRIDER_FUZZ_CHECK(cond)                                                        \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      std::fprintf(stderr, "%s:%d: invariant broken: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                     \
    }                                                                                   \
  } while (false)

namespace strider::fuzz {

// The target: one input, all of it (empty too). Each fuzz/*_fuzz.cc defines
// it; fuzz_entry.cc is the libFuzzer entry point that calls it.
void OneInput(const uint8_t* data, size_t size);

// A wire decoder's refusal: a known kind, and a message.
inline void CheckRejection(const Status& rej) {
  STRIDER_FUZZ_CHECK(!rej.ok());
  STRIDER_FUZZ_CHECK(proto::IsRejection(rej));  // a wire kind
  STRIDER_FUZZ_CHECK(!rej.message().empty());
}

// The run id the coordinator target belongs to.
inline constexpr char kRunId[] = "fuzz-run";

// The run the coordinator target takes results for: a network of 120
// parameters and 4 pairs, so that every input can be carried through a whole
// update. Generation 0 evaluates, so both unit kinds are there.
inline config::EsConfig CoordinatorConfig() {
  config::EsConfig c;
  c.hidden = {4};
  c.population = 8;
  c.pairs_per_unit = 2;
  c.eval_every = 1;
  c.eval_episodes = 3;
  c.generations = 4;
  c.seed = 7;
  return c;
}

// The run whose generation data the worker target checks: the defaults.
inline config::EsConfig WorkerConfig() { return config::EsConfig{}; }

// A message of two frames as one input: the header's length (2 bytes,
// little-endian), the header, then the body (the rest). A short input gives
// an empty or cut header, which the decoders must refuse like any other.
struct Frames {
  std::string_view header;
  std::string_view body;
};

inline Frames SplitFrames(const uint8_t* data, size_t size) {
  const char* p = reinterpret_cast<const char*>(data);
  if (size < 2) return Frames{std::string_view(p, size), {}};
  size_t n = static_cast<size_t>(data[0]) | static_cast<size_t>(data[1]) << 8;
  if (n > size - 2) n = size - 2;
  return Frames{std::string_view(p + 2, n), std::string_view(p + 2 + n, size - 2 - n)};
}

inline std::string JoinFrames(const std::string& header, const std::string& body) {
  std::string out;
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>((header.size() >> 8) & 0xff);
  return out + header + body;
}

}  // namespace strider::fuzz
