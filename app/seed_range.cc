#include "app/seed_range.h"

#include <charconv>

namespace strider::app {
namespace {

bool ParseU64(const std::string& s, uint64_t& out) {
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && p == end && !s.empty();
}

}  // namespace

StatusOr<SeedRange> ParseSeedRange(const std::string& text) {
  const auto bad = [&text](const std::string& why) {
    return Status::InvalidArgument("bad seed range '" + text + "': " + why +
                                   "; write A:B for seeds A..B-1, or one seed A");
  };
  const size_t colon = text.find(':');
  SeedRange r;
  if (colon == std::string::npos) {
    if (!ParseU64(text, r.begin)) return bad("not a non-negative integer");
    r.end = r.begin + 1;
    return r;
  }
  if (!ParseU64(text.substr(0, colon), r.begin) || !ParseU64(text.substr(colon + 1), r.end)) {
    return bad("A and B must be non-negative integers");
  }
  if (r.end <= r.begin) return bad("B must be greater than A");
  return r;
}

std::vector<common::SeedSet> SeedSetsOf(const SeedRange& range) {
  // The sets are consecutive intervals in kSeedSets' order: the range holds
  // seeds of every set from its first seed's to its last seed's.
  const auto first = static_cast<int>(common::SeedSetOf(range.begin));
  const auto last = static_cast<int>(common::SeedSetOf(range.end - 1));
  std::vector<common::SeedSet> out;
  for (int k = first; k <= last; ++k) out.push_back(common::kSeedSets[k]);
  return out;
}

}  // namespace strider::app
