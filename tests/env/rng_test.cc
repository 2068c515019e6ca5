// numpy SeedSequence -> PCG64 -> Generator, bit-exact against golden/rng.jsonl.
#include "env/rng.h"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/golden.h"

namespace strider::env {
namespace {

std::string Hex128(uint128 v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(v >> 64),
                static_cast<unsigned long long>(v));
  return buf;
}
std::string Hex64(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

class RngGolden : public testing::GoldenCasesTest {
 protected:
  RngGolden() : GoldenCasesTest("rng.jsonl", 10) {}
};

TEST_F(RngGolden, SeedSequencePoolAndStateMatchNumpy) {
  for (const auto& c : cases_) {
    const uint64_t seed = c["seed"].get<uint64_t>();
    SeedSequence seq(seed);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(seq.pool()[k], c["seed_sequence_pool"][k]) << seed;
    const auto words = seq.GenerateState64x4();
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(Hex64(words[k]), c["generate_state_u64x4"][k].get<std::string>()) << seed;
    }
  }
}

TEST_F(RngGolden, Pcg64InitialStateAndFirstDrawsMatchNumpy) {
  for (const auto& c : cases_) {
    const uint64_t seed = c["seed"].get<uint64_t>();
    Pcg64 bits{SeedSequence(seed)};
    EXPECT_EQ(Hex128(bits.state().state), c["pcg64_initial"]["state_hex"].get<std::string>());
    EXPECT_EQ(Hex128(bits.state().inc), c["pcg64_initial"]["inc_hex"].get<std::string>());
    for (const auto& want : c["next64_first8"]) EXPECT_EQ(Hex64(bits.Next64()), want) << seed;
  }
}

TEST_F(RngGolden, GeneratorCallSequenceMatchesNumpy) {
  for (const auto& c : cases_) {
    Generator g(c["seed"].get<uint64_t>());
    for (const auto& call : c["call_sequence"]) {
      const std::string method = call[0];
      if (method == "uniform") {
        EXPECT_EQ(g.Uniform(call[1].get<double>(), call[2].get<double>()), call[3].get<double>());
      } else if (method == "integers") {
        EXPECT_EQ(g.Integers(call[1].get<int64_t>(), call[2].get<int64_t>()),
                  call[3].get<int64_t>());
      } else {
        ASSERT_EQ(method, "random");
        EXPECT_EQ(g.Random(), call[3].get<double>());
      }
    }
  }
}

TEST(Generator, IntegersOfRangeOneDrawNothing) {
  Generator a(7), b(7);
  EXPECT_EQ(a.Integers(4, 5), 4);
  EXPECT_EQ(a.state(), b.state());
}

TEST(Generator, Next32CachesTheHighHalfAcrossDoubleDraws) {
  Generator g(3);
  Pcg64 ref{SeedSequence(3)};
  const uint64_t first = ref.Next64();
  EXPECT_EQ(g.bits().Next32(), static_cast<uint32_t>(first));
  g.Random();  // a 64-bit draw leaves the cached half alone
  EXPECT_EQ(g.bits().Next32(), static_cast<uint32_t>(first >> 32));
}

}  // namespace
}  // namespace strider::env
