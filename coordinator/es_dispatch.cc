#include "coordinator/es_dispatch.h"

#include <utility>
#include <vector>

#include <spdlog/spdlog.h>

namespace strider::coordinator {

void EsDispatch::Serve(int64_t now_ms) {
  if (!wake_ && now_ms - served_ms_ < 50) return;
  wake_ = false;
  served_ms_ = now_ms;
  if (!p_.scheduler.HasWork()) return;  // nothing for anyone: the tail of a generation
  const bool any_trusted = p_.workers.AnyTrusted();
  bool any_room = false;  // among the workers that asked
  for (const bool trusted : {true, false}) {
    const Standing standing = trusted       ? Standing::kTrusted
                              : any_trusted ? Standing::kProbation
                                            : Standing::kProbationAlone;
    std::vector<std::pair<const std::string*, EsWorker*>> waiting;
    for (auto it = asking_.begin(); it != asking_.end();) {
      EsWorker* w = p_.workers.Find(*it);
      if (w == nullptr || w->wants == 0) {  // gone, registered again, or served
        it = asking_.erase(it);
        continue;
      }
      any_room = any_room || w->standing.room() > 0;
      if (w->standing.room() > 0 && w->standing.trusted() == trusted) {
        waiting.emplace_back(&*it, w);
      }
      ++it;
    }
    while (!waiting.empty()) {
      if (!p_.scheduler.HasWork()) return;
      size_t kept = 0;
      for (auto& [identity, w] : waiting) {
        if (w->wants == 0 || p_.scheduler.Held(*identity) >= w->standing.room()) continue;
        const UnitSpec* unit =
            p_.scheduler.Assign(*identity, now_ms, p_.options.config.lease_ms, standing);
        if (unit == nullptr) continue;
        SendUnit(*identity, *w, *unit);
        waiting[kept++] = {identity, w};
      }
      waiting.resize(kept);
    }
  }
  // Work waits and workers ask for it, but not one connected worker has room:
  // nothing can ever finish the generation. Rather than stall the run for
  // good, each (unbanned) worker gets room for one unit again. A hoarder
  // loses it again with its next miss; while any worker has room this never
  // happens, so a hoarder beside honest workers stays cut off.
  if (!any_room && !asking_.empty() && p_.workers.WithRoom() == 0) {
    int given = 0;
    for (auto& [identity, w] : p_.workers) {
      if (w.standing.banned()) continue;
      w.standing.Alive();
      ++given;
    }
    if (given > 0) {
      ++second_chances_;
      Wake();
      spdlog::warn(
          "no connected worker has room for work (each missed: a lease ran out, or it held units "
          "through a generation) and work waits: {} worker(s) get room for one unit again ({} "
          "time(s) so far); if this repeats, the workers lose their units (check their logs)",
          given, second_chances_);
    }
  }
}

void EsDispatch::SendUnit(const std::string& identity, EsWorker& w, const UnitSpec& unit) {
  const auto generation = static_cast<int64_t>(p_.scheduler.generation());
  wire::WorkUnit msg;
  msg.set_generation(p_.scheduler.generation());
  msg.set_unit_id(unit.id);
  msg.set_kind(unit.kind == UnitKindTag::kTrain ? wire::TRAIN : wire::EVAL);
  msg.mutable_items()->Assign(unit.items.begin(), unit.items.end());
  zmq::message_t* data = nullptr;
  if (w.generation_sent != generation) {
    if (data_frame_generation_ != generation) {
      // A WorkUnit with only its data field set encodes as that field alone:
      // appended to another WorkUnit's bytes, it sets that one's data.
      wire::WorkUnit only_data;
      p_.state.FillGenerationData(only_data.mutable_data());
      const std::string bytes = only_data.SerializeAsString();
      data_frame_.rebuild(bytes.data(), bytes.size());
      data_frame_generation_ = generation;
    }
    data = &data_frame_;
    w.generation_sent = generation;
  }
  --w.wants;
  p_.send(identity, msg, data);
}

void EsDispatch::Miss(const std::string& identity, const char* why) {
  bool cut = false;
  EsWorker* p = p_.workers.Miss(identity, &cut);
  if (p == nullptr) return;  // gone meanwhile: counted on the record it would come back to
  const EsWorker& w = *p;
  // The first few, then every 100th: a thousand hoarders must not flood the log.
  if (++logged_misses_ <= 5 || logged_misses_ % 100 == 0) {
    spdlog::warn("worker {}{}{} {}: {} ({} miss(es) so far)", w.name, w.key.empty() ? "" : " key ",
                 w.key, why,
                 cut ? "no more work for it" : "room cut to " + std::to_string(w.standing.room()),
                 p_.workers.departed().misses());
  }
}

void EsDispatch::ExpireLeases(int64_t now_ms) {
  std::vector<std::string> expired;
  if (const int n = p_.scheduler.ExpireLeases(now_ms, &expired); n > 0) {
    Wake();
    spdlog::warn("{} unit(s) past their lease of {} ms: reassigned", n, p_.options.config.lease_ms);
  }
  for (const std::string& identity : expired) Miss(identity, "let a lease run out");
}

void EsDispatch::JudgeSlackers() {
  for (const std::string& identity : p_.scheduler.Slackers()) {
    Miss(identity, "took units and returned nothing while the others did the generation");
  }
}

}  // namespace strider::coordinator
