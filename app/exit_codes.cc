#include "app/exit_codes.h"

#include <cstdio>
#include <string>

namespace strider::app {

int ExitCodeOf(const Status& s) {
  switch (s.code()) {
    case StatusCode::kOk:
      return kExitFinished;
    case StatusCode::kInvalidArgument:
    case StatusCode::kNotFound:
      return kExitBadInput;
    case StatusCode::kIoError:
      return kExitIoFailed;
    default:  // kCorruptData, kUnavailable and a refused wire message (kRefused)
      return kExitFailed;
  }
}

int Fail(std::string_view command, const Status& s) {
  std::fprintf(stderr, "strider %s: %s\n", std::string(command).c_str(), s.message().c_str());
  return ExitCodeOf(s);
}

}  // namespace strider::app
