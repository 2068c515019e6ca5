#include "coordinator/verified_units.h"

#include <cstring>

namespace strider::coordinator {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <typename Field>
bool SameDoubles(const Field& a, const Field& b) {
  if (a.size() != b.size()) return false;
  for (int k = 0; k < a.size(); ++k) {
    if (!SameBits(a.Get(k), b.Get(k))) return false;
  }
  return true;
}

}  // namespace

bool SameResult(const wire::UnitResult& a, const wire::UnitResult& b) {
  if (a.generation() != b.generation() || a.unit_id() != b.unit_id() ||
      a.outcomes_size() != b.outcomes_size()) {
    return false;
  }
  for (int k = 0; k < a.outcomes_size(); ++k) {
    if (!SameBits(a.outcomes(k).ret(), b.outcomes(k).ret()) ||
        a.outcomes(k).steps() != b.outcomes(k).steps()) {
      return false;
    }
  }
  return SameDoubles(a.obs_stats().sum(), b.obs_stats().sum()) &&
         SameDoubles(a.obs_stats().sumsq(), b.obs_stats().sumsq()) &&
         SameBits(a.obs_stats().count(), b.obs_stats().count());
}

VerifiedUnits::VerifiedUnits() : rng_(std::random_device{}()) {}

std::vector<uint64_t> VerifiedUnits::StartGeneration(size_t num_units, double share) {
  verified_.assign(num_units, false);
  first_.clear();
  settled_.clear();
  std::vector<uint64_t> ids;
  if (share <= 0) return ids;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (uint64_t id = 0; id < num_units; ++id) {
    if (share >= 1 || u(rng_) < share) {
      verified_[id] = true;
      ids.push_back(id);
    }
  }
  return ids;
}

VerifiedUnits::Vote VerifiedUnits::Add(uint64_t unit, const std::string& worker,
                                       const wire::UnitResult& result) {
  if (settled_.count(unit) > 0) return Vote::kSettled;
  auto it = first_.find(unit);
  if (it == first_.end()) {
    first_.emplace(unit, First{worker, result});
    return Vote::kFirst;
  }
  if (it->second.worker == worker) return Vote::kSameWorker;
  return SameResult(it->second.result, result) ? Vote::kAgree : Vote::kDisagree;
}

const wire::UnitResult* VerifiedUnits::first(uint64_t unit) const {
  auto it = first_.find(unit);
  return it == first_.end() ? nullptr : &it->second.result;
}

const std::string* VerifiedUnits::first_worker(uint64_t unit) const {
  auto it = first_.find(unit);
  return it == first_.end() ? nullptr : &it->second.worker;
}

void VerifiedUnits::Forget(const std::string& worker) {
  for (auto it = first_.begin(); it != first_.end();) {
    it = it->second.worker == worker && settled_.count(it->first) == 0 ? first_.erase(it)
                                                                       : std::next(it);
  }
}

std::vector<uint64_t> VerifiedUnits::Waiting() const {
  std::vector<uint64_t> out;
  for (const auto& [unit, f] : first_) {
    if (settled_.count(unit) == 0) out.push_back(unit);
  }
  return out;
}

}  // namespace strider::coordinator
