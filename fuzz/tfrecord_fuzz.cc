// Fuzz target: a TensorBoard event file's bytes, through ParseEventRecords
// (what ReadEventFile applies). The first input byte picks a mode: odd, the
// records' CRCs are first recomputed over the rest (as far as their lengths
// reach), so that the fuzzer gets past the framing into the Events; even,
// the rest is read as it is. Invariants: a refusal names the record
// ("NAME: record N (at byte B)"); accepted events, framed again, read back
// as the same events.
#include <string>

#include "fuzz/fuzz_support.h"
#include "run/tensorboard_reader.h"
#include "run/tfrecord.h"

namespace strider::fuzz {
namespace {

// Rewrites each record's two CRCs so that they match, where the bytes reach.
std::string FixCrcs(std::string b) {
  size_t pos = 0;
  while (b.size() - pos >= run::kTfRecordHeaderBytes) {
    char* p = b.data() + pos;
    std::string crc;
    run::AppendFixed32(&crc, run::MaskedCrc32c(std::string_view(p, 8)));
    b.replace(pos + 8, 4, crc);
    const uint64_t n = run::DecodeFixed64(p);
    const size_t left = b.size() - pos - run::kTfRecordHeaderBytes;
    if (n > left || left - n < run::kTfRecordFooterBytes) break;
    crc.clear();
    run::AppendFixed32(&crc, run::MaskedCrc32c(std::string_view(p + run::kTfRecordHeaderBytes, n)));
    b.replace(pos + run::kTfRecordHeaderBytes + n, 4, crc);
    pos += run::kTfRecordHeaderBytes + n + run::kTfRecordFooterBytes;
  }
  return b;
}

}  // namespace

void OneInput(const uint8_t* data, size_t size) {
  if (size == 0) return;
  std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] & 1) bytes = FixCrcs(std::move(bytes));
  const auto events = run::ParseEventRecords(bytes, "fuzz.tfevents");
  if (!events.ok()) {
    STRIDER_FUZZ_CHECK(events.status().message().rfind("fuzz.tfevents: record ", 0) == 0);
    return;
  }
  std::string again;
  for (const tb::Event& e : *events) again += run::FrameTfRecord(e.SerializeAsString());
  const auto back = run::ParseEventRecords(again, "again");
  STRIDER_FUZZ_CHECK(back.ok() && back->size() == events->size());
  for (size_t k = 0; k < events->size(); ++k) {
    STRIDER_FUZZ_CHECK((*back)[k].SerializeAsString() == (*events)[k].SerializeAsString());
  }
}

}  // namespace strider::fuzz
