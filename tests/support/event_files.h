// The TensorBoard event files of a folder (events.out.tfevents.*), sorted:
// what the writer's tests (tests/run/tensorboard_test.cc) and a real run's
// (tests/process/tensorboard_process_test.cc) look for.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace strider::testing {

inline std::vector<std::string> EventFiles(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().filename().string().rfind("events.out.tfevents.", 0) == 0) {
      out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace strider::testing
