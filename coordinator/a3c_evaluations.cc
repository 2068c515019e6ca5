#include "coordinator/a3c_evaluations.h"

#include <chrono>

namespace strider::coordinator {

void A3cEvaluations::Take(A3cEvalSnapshot snap, uint64_t every_steps) {
  while (next_steps_ <= snap.env_steps) next_steps_ += every_steps;
  last_taken_ = snap.env_steps;
  queued_.push_back(std::move(snap));
}

void A3cEvaluations::StartNext(const config::A3cConfig& config, int policy_params) {
  if (future_.valid() || queued_.empty()) return;
  running_ = std::move(queued_.front());
  queued_.pop_front();
  std::vector<float> policy(running_.params.begin(), running_.params.begin() + policy_params);
  future_ = std::async(std::launch::async, evaluate_, config, std::move(policy), running_.obs_mean,
                       running_.obs_std);
}

void A3cEvaluations::Collect(bool wait, const OnResult& on_result) {
  if (!future_.valid()) return;
  if (!wait && future_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  const A3cEvalResult r = future_.get();
  last_mean_ = r.mean;
  on_result(running_, r);
}

void A3cEvaluations::Finish(const config::A3cConfig& config, int policy_params,
                            const std::function<bool()>& stop_writing, const OnResult& on_result) {
  for (;;) {
    if (stop_writing()) {  // nothing more is written: only the running one is waited for
      if (future_.valid()) future_.wait();
      return;
    }
    Collect(true, on_result);
    if (queued_.empty()) return;
    StartNext(config, policy_params);
  }
}

}  // namespace strider::coordinator
