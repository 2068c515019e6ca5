#include "coordinator/es_verifier.h"

#include <chrono>

#include <spdlog/spdlog.h>

#include "common/clock.h"

namespace strider::coordinator {

void EsVerifier::StartGeneration() {
  const auto verified = verify_.StartGeneration(p_.scheduler.num_units(), p_.options.config.verify);
  for (uint64_t id : verified) p_.scheduler.RequireTwoResults(id);
  verified_this_generation_ = verified.size();
  taken_from_.clear();
  counted_.clear();
}

void EsVerifier::Store(const UnitSpec& unit, const CheckedResult& r, const std::string& taker) {
  if (!taker.empty()) taken_from_[unit.id] = taker;
  p_.state.StoreResult(unit, r);
  p_.totals.env_steps += r.total_steps;
  p_.totals.episodes += r.episodes();
  counted_[unit.id] = {r.total_steps, r.episodes()};
}

void EsVerifier::Handle(const std::string& identity, EsWorker& w, const UnitSpec& unit,
                        const wire::UnitResult& r, const CheckedResult& checked) {
  const uint64_t id = unit.id;
  switch (verify_.Add(id, identity, r)) {
    case VerifiedUnits::Vote::kSameWorker:
      return p_.socket.Reject(proto::Reject::kDuplicate, identity,
                              "unit " + std::to_string(id) + " again from " + w.name);
    case VerifiedUnits::Vote::kSettled:  // under a third computation: this one is not needed
      p_.scheduler.Returned(id, identity);
      ++p_.totals.late_backup_results;
      w.standing.Alive();
      return;
    case VerifiedUnits::Vote::kFirst:
      p_.scheduler.Returned(id, identity);
      w.standing.Alive();
      return;
    case VerifiedUnits::Vote::kAgree: {
      p_.scheduler.Returned(id, identity);
      verify_.Settle(id);
      if (EsWorker* first = p_.workers.Find(*verify_.first_worker(id))) first->standing.Accepted();
      w.standing.Accepted();
      p_.scheduler.Complete(r.generation(), id);
      return Store(unit, checked);
    }
    case VerifiedUnits::Vote::kDisagree: {
      ++mismatches_;
      p_.scheduler.Returned(id, identity);
      p_.scheduler.Hold(id);
      verify_.Settle(id);
      spdlog::warn("unit {} of generation {}: the results of {} and {} differ; computing it here",
                   id, r.generation(), p_.workers.NameOf(*verify_.first_worker(id)), w.name);
      Queue(RefereeJob{id, {{*verify_.first_worker(id), *verify_.first(id)}, {identity, r}}});
      return;
    }
  }
}

bool EsVerifier::Tick() {
  const bool settled = RefereeUnanswered();
  return Poll() || settled;
}

bool EsVerifier::Queue(RefereeJob job) {
  ++refereed_;
  referee_queue_.push_back(std::move(job));
  return Poll();
}

// One computation at a time, in a thread of its own, while the loop goes on.
bool EsVerifier::Poll() {
  bool settled = false;
  if (refereeing_ && referee_future_.valid() &&
      referee_future_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    const wire::UnitResult truth = referee_future_.get();
    const RefereeJob job = std::move(*refereeing_);
    refereeing_.reset();
    Settle(job, truth);
    settled = true;
  }
  if (refereeing_ || referee_queue_.empty()) return settled;
  refereeing_ = std::move(referee_queue_.front());
  referee_queue_.pop_front();
  const UnitSpec& unit = p_.scheduler.unit(refereeing_->unit);
  wire::WorkUnit work;
  work.set_generation(p_.scheduler.generation());
  work.set_unit_id(unit.id);
  work.set_kind(unit.kind == UnitKindTag::kTrain ? wire::TRAIN : wire::EVAL);
  work.mutable_items()->Assign(unit.items.begin(), unit.items.end());
  p_.state.FillGenerationData(work.mutable_data());
  referee_future_ =
      std::async(std::launch::async, p_.options.referee, p_.options.config, std::move(work));
  return settled;
}

// The coordinator's own result is the truth: each vote that differs is a lie.
void EsVerifier::Settle(const RefereeJob& job, const wire::UnitResult& truth) {
  for (const auto& [identity, result] : job.votes) {
    if (!SameResult(result, truth)) {
      Liar(identity, job.unit);
      continue;
    }
    if (EsWorker* w = p_.workers.Find(identity)) w->standing.Accepted();
  }
  const UnitSpec& unit = p_.scheduler.unit(job.unit);
  auto checked = p_.state.CheckResult(unit, truth);
  if (!checked.ok()) {  // the coordinator's own evaluator: a bug, not a peer's doing
    spdlog::error(
        "unit {} as computed here fails its checks ({}): the generation cannot finish; stop the "
        "run and report this as a bug",
        job.unit, checked.status().message());
  } else if (p_.scheduler.Complete(p_.scheduler.generation(), job.unit) == Completion::kAccepted) {
    Store(unit, *checked);
  }
}

// A worker returned a false result: its results of this generation are
// dropped (their units are done again), it gets no more work, and its CURVE
// key, if any, is refused from now on.
void EsVerifier::Liar(const std::string& identity, uint64_t unit) {
  std::string name = "(gone)", key;
  if (const EsWorker* w = p_.workers.Find(identity)) {
    name = w->name;
    key = w->key;
  }
  if (!p_.workers.Ban(identity)) return;  // caught already
  ++liars_;
  if (!key.empty()) banned_keys_.insert(key);
  p_.scheduler.Disown(identity);
  verify_.Forget(identity);
  int dropped = 0;
  for (auto t = taken_from_.begin(); t != taken_from_.end();) {
    if (t->second != identity) {
      ++t;
      continue;
    }
    const auto& [steps, episodes] = counted_[t->first];
    p_.totals.env_steps -= steps;
    p_.totals.episodes -= episodes;
    p_.scheduler.Reopen(t->first);
    t = taken_from_.erase(t);
    ++dropped;
  }
  spdlog::error(
      "worker {}{}{} returned a false result for unit {} of generation {}: its {} other "
      "result(s) of this generation are dropped and done again, and it gets no more work",
      name, key.empty() ? "" : " key ", key, unit, p_.scheduler.generation(), dropped);
}

// A first result whose unit no other peer could verify (none with room has
// been connected for a heartbeat): the coordinator gives the second.
bool EsVerifier::RefereeUnanswered() {
  const std::vector<uint64_t> waiting = verify_.Waiting();
  const int with_room = p_.workers.WithRoom();
  const int64_t now = common::NowMs();
  if (with_room > 1) {
    alone_since_ms_ = -1;
    return false;
  }
  if (alone_since_ms_ < 0) alone_since_ms_ = now;
  if (now - alone_since_ms_ < p_.options.config.heartbeat_ms) return false;
  bool settled = false;
  for (uint64_t id : waiting) {
    const std::string first = *verify_.first_worker(id);
    const EsWorker* w = p_.workers.Find(first);
    if (with_room == 1 && (w == nullptr || w->standing.room() == 0)) continue;
    p_.scheduler.Hold(id);
    verify_.Settle(id);
    if (Queue(RefereeJob{id, {{first, *verify_.first(id)}}})) settled = true;
  }
  return settled;
}

nlohmann::ordered_json EsVerifier::Json() const {
  return {{"share", p_.options.config.verify},
          {"units", verified_this_generation_},
          {"mismatches", mismatches_},
          {"liars", liars_},
          {"computed_here", refereed_}};
}

}  // namespace strider::coordinator
