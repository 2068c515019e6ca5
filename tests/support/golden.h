// Paths of the reference's golden files and their lines, for tests.
#pragma once

#include <fstream>
#include <string>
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
