// Paths of the reference's golden files and their lines, for tests.
#pragma once

#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace strider::testing {

inline std::string GoldenPath(const std::string& name) {
  return std::string(STRIDER_SHARED_DIR) + "/reference/golden/" + name;
}
inline std::string ReferencePath(const std::string& name) {
  return std::string(STRIDER_SHARED_DIR) + "/reference/" + name;
}

// Every line of a JSON Lines file, parsed; empty if the file is missing.
inline std::vector<nlohmann::json> ReadJsonLines(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  }
  return out;
}

// A fixture over the cases of golden file `name` (cases_, one JSON object a
// line), each test failing at its start if fewer than `min_cases` are read:
// the file is not beside the clone. A suite's fixture names its file,
//
//   class RngGolden : public testing::GoldenCasesTest {
//    protected:
//     RngGolden() : GoldenCasesTest("rng.jsonl", 10) {}
//   };
class GoldenCasesTest : public ::testing::Test {
 protected:
  GoldenCasesTest(std::string name, size_t min_cases)
      : name_(std::move(name)), min_cases_(min_cases) {}
  void SetUp() override {
    cases_ = ReadJsonLines(GoldenPath(name_));
    ASSERT_GE(cases_.size(), min_cases_) << "golden/" << name_ << " not found beside the clone";
  }
  std::vector<nlohmann::json> cases_;

 private:
  std::string name_;
  size_t min_cases_;
};

// The first `n` lines of golden file `name`.
inline std::vector<std::string> GoldenLines(const std::string& name, size_t n) {
  std::ifstream in(GoldenPath(name));
  std::vector<std::string> out;
  std::string line;
  while (out.size() < n && std::getline(in, line)) out.push_back(line);
  return out;
}

// `lines` written to a file `name` in the test's temporary folder; its path.
inline std::string WriteTempLines(const std::string& name, const std::vector<std::string>& lines) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream out(path, std::ios::trunc);
  for (const std::string& l : lines) out << l << "\n";
  return path;
}

}  // namespace strider::testing
