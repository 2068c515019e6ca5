// TensorBoard event files: the TFRecord framing checked byte by byte against a
// CRC32C computed here independently, values and tags read back, corruption
// (truncation, any flipped byte, garbage) reported by record and never a
// crash (a real `strider train` run's event file against its metrics:
// tests/process/tensorboard_process_test.cc).
#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#if defined(__x86_64__)
#include <cpuid.h>
#endif
#include <nlohmann/json.hpp>

#include "run/tensorboard_reader.h"
#include "run/tensorboard_writer.h"
#include "run/tfrecord.h"
#include "tests/support/event_files.h"
#include "tests/support/process.h"
#include "tests/support/status_matchers.h"

namespace strider::run {
namespace {

using strider::testing::EventFiles;
using strider::testing::FreshDir;
using strider::testing::ReadFile;

// Bitwise CRC32C (reflected Castagnoli polynomial 0x82f63b78), sharing no
// code with the library under test.
uint32_t ReferenceCrc32c(std::string_view s) {
  uint32_t crc = 0xffffffffu;
  for (unsigned char c : s) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0x82f63b78u & (0u - (crc & 1u)));
  }
  return ~crc;
}

uint32_t ReferenceMasked(std::string_view s) {
  const uint32_t crc = ReferenceCrc32c(s);
  return static_cast<uint32_t>(((crc >> 15) | (crc << 17)) + 0xa282ead8u);
}

uint64_t Le(const std::string& b, size_t pos, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[pos + i]);
  return v;
}

void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

const std::vector<std::pair<std::string, float>> kScalars = {
    {"train/mean_return", -12.5f}, {"train/max_return", 3.25f}, {"zero", 0.0f}};

// A file of the file_version record and three scalar records (steps 0..2).
std::string WriteSample(const std::string& dir) {
  auto w = TensorBoardWriter::Open(dir);
  EXPECT_TRUE(w.ok()) << w.status().message();
  for (int64_t step = 0; step < 3; ++step) {
    auto v = kScalars;
    for (auto& [tag, value] : v) value += static_cast<float>(step);
    EXPECT_OK(w->AddScalars(step, 1000.0 + static_cast<double>(step), v));
  }
  EXPECT_OK(w->Flush());
  return w->path();
}

// Byte offsets of each record's start, walking the framing by hand.
std::vector<size_t> RecordStarts(const std::string& b) {
  std::vector<size_t> starts;
  for (size_t pos = 0; pos + 12 <= b.size();) {
    starts.push_back(pos);
    pos += 12 + Le(b, pos, 8) + 4;
  }
  return starts;
}

size_t RecordOf(const std::vector<size_t>& starts, size_t byte) {
  size_t r = 0;
  while (r + 1 < starts.size() && starts[r + 1] <= byte) ++r;
  return r;
}

TEST(Crc32c, KnownVectorAndReference) {
  EXPECT_EQ(ReferenceCrc32c("123456789"), 0xe3069283u);
  EXPECT_EQ(Crc32c("123456789"), 0xe3069283u);
  EXPECT_EQ(Crc32c(""), 0u);
  std::mt19937 rng(5);
  std::string big(100000, '\0');
  for (char& c : big) c = static_cast<char>(rng());
  for (size_t n : {1u, 7u, 64u, 1000u, 100000u}) {
    EXPECT_EQ(Crc32c(std::string_view(big).substr(0, n)),
              ReferenceCrc32c(std::string_view(big).substr(0, n)));
  }
  EXPECT_EQ(MaskedCrc32c("123456789"), ReferenceMasked("123456789"));
}

#if defined(__x86_64__)
// ISA-L's vector CRC routines leave the upper halves of the vector registers
// in use; Crc32c clears them, or every later SSE instruction of the thread
// pays a transition penalty (the A3C server's RMSProp step ran 5x slower).
// XINUSE (xgetbv with ecx = 1) says which register states are in use: bit 2
// the upper halves of ymm0-15, bit 6 those of zmm0-15.
TEST(Crc32c, LeavesNoUpperVectorStateInUse) {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid_count(0xd, 1, &a, &b, &c, &d) || (a & (1u << 2)) == 0) {
    GTEST_SKIP() << "this CPU cannot report XINUSE (xgetbv with ecx = 1)";
  }
  auto in_use = [] {
    uint32_t lo = 0, hi = 0;
    asm volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(1));
    return lo & ((1u << 2) | (1u << 6));
  };
  const std::string big(1 << 20, 'x');
  for (size_t n : {size_t{9}, size_t{4096}, big.size()}) {
    (void)Crc32c(std::string_view(big).substr(0, n));
    EXPECT_EQ(in_use(), 0u) << "after a CRC of " << n << " bytes";
  }
}
#endif

TEST(TensorBoard, FramingIsTfRecord) {
  const std::string dir = FreshDir("tb-framing");
  const std::string path = WriteSample(dir);
  ASSERT_EQ(EventFiles(dir), std::vector<std::string>{path});
  const std::string name = std::filesystem::path(path).filename().string();
  // events.out.tfevents.<unix seconds>.<hostname>
  const std::string rest = name.substr(std::string("events.out.tfevents.").size());
  const size_t dot = rest.find('.');
  ASSERT_NE(dot, std::string::npos) << name;
  const long long secs = std::stoll(rest.substr(0, dot));
  EXPECT_NEAR(static_cast<double>(secs), static_cast<double>(std::time(nullptr)), 120.0);
  EXPECT_FALSE(rest.substr(dot + 1).empty());

  const std::string b = ReadFile(path);
  size_t pos = 0;
  int records = 0;
  while (pos < b.size()) {
    ASSERT_LE(pos + 12, b.size());
    const uint64_t length = Le(b, pos, 8);
    EXPECT_EQ(Le(b, pos + 8, 4), ReferenceMasked(b.substr(pos, 8))) << "record " << records;
    ASSERT_LE(pos + 12 + length + 4, b.size());
    const std::string data = b.substr(pos + 12, length);
    EXPECT_EQ(Le(b, pos + 12 + length, 4), ReferenceMasked(data)) << "record " << records;
    tb::Event e;
    ASSERT_TRUE(e.ParseFromString(data));
    if (records == 0) {
      EXPECT_EQ(e.file_version(), "brain.Event:2");
      EXPECT_GT(e.wall_time(), 1.6e9);
    }
    pos += 12 + length + 4;
    ++records;
  }
  EXPECT_EQ(pos, b.size());
  EXPECT_EQ(records, 4);
}

TEST(TensorBoard, ValuesAndTagsReadBack) {
  const std::string path = WriteSample(FreshDir("tb-values"));
  auto events = ReadEventFile(path);
  ASSERT_TRUE(events.ok()) << events.status().message();
  ASSERT_EQ(events->size(), 4u);
  EXPECT_EQ((*events)[0].what_case(), tb::Event::kFileVersion);
  EXPECT_EQ((*events)[0].file_version(), kEventFileVersion);
  for (int64_t step = 0; step < 3; ++step) {
    const tb::Event& e = (*events)[static_cast<size_t>(step) + 1];
    EXPECT_EQ(e.step(), step);
    EXPECT_EQ(e.wall_time(), 1000.0 + static_cast<double>(step));
    ASSERT_EQ(e.what_case(), tb::Event::kSummary);
    ASSERT_EQ(e.summary().value_size(), 3);
    for (int k = 0; k < 3; ++k) {
      const auto& v = e.summary().value(k);
      EXPECT_EQ(v.tag(), kScalars[k].first);
      // A zero is still written: simple_value is in a oneof, as in TensorFlow.
      EXPECT_EQ(v.value_case(), tb::Summary::Value::kSimpleValue);
      EXPECT_EQ(v.simple_value(), kScalars[k].second + static_cast<float>(step));
    }
  }
}

// `events` (the read of a damaged file: `what` at byte `at`) is an error
// naming record `record` and saying `error`.
template <typename Events>
void ExpectErrorNamingTheRecord(const Events& events, size_t record, const std::string& error,
                                const char* what, size_t at) {
  ASSERT_FALSE(events.ok()) << what << at;
  std::string want = "record ";
  want += std::to_string(record);
  EXPECT_NE(events.status().message().find(want), std::string::npos)
      << what << at << ": " << events.status().message();
  EXPECT_NE(events.status().message().find(error), std::string::npos) << events.status().message();
}

TEST(TensorBoard, EveryTruncationIsAnErrorNamingTheRecord) {
  const std::string dir = FreshDir("tb-truncated");
  const std::string full = ReadFile(WriteSample(dir));
  const std::vector<size_t> starts = RecordStarts(full);
  ASSERT_EQ(starts.size(), 4u);
  const std::string cut = dir + "/cut";
  for (size_t n = 1; n < full.size(); ++n) {
    WriteFile(cut, full.substr(0, n));
    auto events = ReadEventFile(cut);
    const bool at_boundary = std::find(starts.begin(), starts.end(), n) != starts.end();
    if (at_boundary) {  // a whole number of records
      ASSERT_TRUE(events.ok()) << n << ": " << events.status().message();
      continue;
    }
    ASSERT_NO_FATAL_FAILURE(
        ExpectErrorNamingTheRecord(events, RecordOf(starts, n), "truncated", "cut at ", n));
  }
}

TEST(TensorBoard, EveryFlippedByteIsAnErrorNamingTheRecord) {
  const std::string dir = FreshDir("tb-flipped");
  const std::string full = ReadFile(WriteSample(dir));
  const std::vector<size_t> starts = RecordStarts(full);
  const std::string bad = dir + "/bad";
  for (size_t i = 0; i < full.size(); ++i) {
    std::string b = full;
    b[i] = static_cast<char>(b[i] ^ 0x10);
    WriteFile(bad, b);
    auto events = ReadEventFile(bad);
    ASSERT_NO_FATAL_FAILURE(ExpectErrorNamingTheRecord(events, RecordOf(starts, i), "CRC mismatch",
                                                       "flipped byte ", i));
  }
}

TEST(TensorBoard, GarbageHugeLengthsAndMissingFiles) {
  const std::string dir = FreshDir("tb-garbage");
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    std::string g(rng() % 300, '\0');
    for (char& c : g) c = static_cast<char>(rng());
    WriteFile(dir + "/garbage", g);
    auto events = ReadEventFile(dir + "/garbage");
    if (!g.empty()) {
      EXPECT_FALSE(events.ok());
    }
  }
  // A length with a valid CRC but far over the limit is refused, not allocated.
  std::string huge;
  AppendFixed64(&huge, uint64_t{1} << 40);
  AppendFixed32(&huge, MaskedCrc32c(huge));
  huge += "xxxx";
  WriteFile(dir + "/huge", huge);
  auto events = ReadEventFile(dir + "/huge");
  ASSERT_FALSE(events.ok());
  EXPECT_NE(events.status().message().find("record 0"), std::string::npos);
  EXPECT_NE(events.status().message().find("limit"), std::string::npos);
  // Valid framing around data that is not an Event.
  WriteFile(dir + "/notevent", ReadFile(WriteSample(dir)) + FrameTfRecord("\xff\xff\xff"));
  events = ReadEventFile(dir + "/notevent");
  ASSERT_FALSE(events.ok());
  EXPECT_NE(events.status().message().find("record 4"), std::string::npos)
      << events.status().message();
  WriteFile(dir + "/empty", "");
  events = ReadEventFile(dir + "/empty");
  ASSERT_OK(events);
  EXPECT_TRUE(events->empty());
  EXPECT_FALSE(ReadEventFile(dir + "/missing").ok());
}

TEST(TensorBoard, EachOpenMakesItsOwnFile) {
  const std::string dir = FreshDir("tb-two");
  const std::string a = WriteSample(dir), b = WriteSample(dir);
  EXPECT_NE(a, b);
  EXPECT_EQ(EventFiles(dir).size(), 2u);
  EXPECT_OK(ReadEventFile(a));
  EXPECT_OK(ReadEventFile(b));
}

}  // namespace
}  // namespace strider::run
