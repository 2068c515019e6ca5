// The libFuzzer entry point of every fuzz target (and what the replay driver
// calls): protobuf's logging off, once, then the target's OneInput.
#include <google/protobuf/stubs/logging.h>

#include "fuzz/fuzz_support.h"

namespace {

// Protobuf logs every string field that is not UTF-8; a fuzzer makes many.
bool QuietProtobuf() {
  google::protobuf::SetLogHandler(nullptr);
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool quiet = QuietProtobuf();
  (void)quiet;
  strider::fuzz::OneInput(data, size);
  return 0;
}
