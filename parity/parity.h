// `strider parity`: checks the environment against files in the reference's
// golden format (golden/README.md). Each line's `type` decides what it is:
//   rng                 one case: numpy RNG test vectors (parity_rng.h);
//   terrain             one case: terrain and its RNG trace (parity_terrain.h);
//   reset, step..., end one case per episode (parity_episode.h).
// Any file in that format works, not only the shipped ones. A malformed line
// is a failed case of kind "input" whose error names file, line and key.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "parity/parity_report.h"

namespace strider::parity {

// Called with each case as soon as it is checked (for printing as we go).
using CaseCallback = std::function<void(const CaseReport&)>;

// Checks the cases of `path` in file order, at most `max_cases` of them (0 =
// all), reading the file as a stream: memory holds one episode's lines, not
// the file. A file that cannot be read gives one failed "input" case.
std::vector<CaseReport> CheckGoldenFile(const std::string& path, int max_cases = 0,
                                        const CaseCallback& on_case = {});

}  // namespace strider::parity
