// The parameters an ES run folder's checkpoint holds, as bytes: what the
// cluster tests compare to tell that two runs ended bit-identical.
#pragma once

#include <cstdint>
#include <string>

#include "run/run_files.h"

namespace strider::testing {

// The bytes of the parameters of the checkpoint in `dir` (and, if asked, the
// generation they belong to); "missing: " and why if it cannot be loaded.
inline std::string EsParams(const std::string& dir, uint64_t* generation = nullptr) {
  auto c = run::LoadCheckpoint(dir);
  if (!c.ok()) return "missing: " + c.status().message();
  if (generation != nullptr) *generation = c->generation();
  return std::string(reinterpret_cast<const char*>(c->params().data()),
                     sizeof(float) * static_cast<size_t>(c->params_size()));
}

}  // namespace strider::testing
