// Paths of the reference's golden files, for tests.
#pragma once

#include <fstream>
#include <string>
#include <vector>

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

}  // namespace strider::testing
