#include "python/src/step_pool.h"

namespace strider::python {

StepPool::StepPool(int num_threads) {
  for (int t = 1; t < num_threads; ++t) helpers_.emplace_back([this] { HelperLoop(); });
}

StepPool::~StepPool() {
  {
    std::lock_guard<std::mutex> l(mu_);
    stop_ = true;
  }
  start_.notify_all();
  for (auto& t : helpers_) t.join();
}

void StepPool::Work() {
  for (int i; (i = next_.fetch_add(1, std::memory_order_relaxed)) < n_;) (*fn_)(i);
}

void StepPool::HelperLoop() {
  uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> l(mu_);
      start_.wait(l, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    Work();
    std::lock_guard<std::mutex> l(mu_);
    if (--pending_ == 0) done_.notify_one();
  }
}

void StepPool::Run(int n, const std::function<void(int)>& fn) {
  if (helpers_.empty() || n <= 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  {
    std::lock_guard<std::mutex> l(mu_);
    fn_ = &fn;
    n_ = n;
    next_.store(0, std::memory_order_relaxed);
    pending_ = static_cast<int>(helpers_.size());
    ++generation_;
  }
  start_.notify_all();
  Work();
  std::unique_lock<std::mutex> l(mu_);
  done_.wait(l, [&] { return pending_ == 0; });
}

}  // namespace strider::python
