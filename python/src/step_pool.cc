#include "python/src/step_pool.h"

#include <chrono>

namespace strider::python {
namespace {

// Steps come back to back (a vector step is about a millisecond) and a
// condition variable's wake-up costs a large part of one on a virtual
// machine, so both sides spin this long before they sleep.
constexpr auto kSpin = std::chrono::microseconds(200);

// Spins until done() or kSpin has passed; whether done() held.
template <typename Done>
bool SpinUntil(Done done) {
  const auto end = std::chrono::steady_clock::now() + kSpin;
  for (int k = 0;; ++k) {
    if (done()) return true;
    if ((k & 63) == 63 && std::chrono::steady_clock::now() >= end) return false;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
}

}  // namespace

StepPool::StepPool(int num_threads)
    : begin_(num_threads), end_(num_threads), next_(static_cast<size_t>(num_threads)) {
  for (int t = 1; t < num_threads; ++t) helpers_.emplace_back([this, t] { HelperLoop(t); });
}

StepPool::~StepPool() {
  {
    std::lock_guard<std::mutex> l(mu_);
    stop_.store(true);
  }
  start_.notify_all();
  for (auto& t : helpers_) t.join();
}

void StepPool::Work(int thread) {
  const int threads = num_threads();
  for (int k = 0; k < threads; ++k) {  // its own share first, then the others' in turn
    const int t = (thread + k) % threads;
    for (int i; (i = next_[t].next.fetch_add(1, std::memory_order_relaxed)) < end_[t];) {
      (*fn_)(i);
    }
  }
}

void StepPool::HelperLoop(int thread) {
  uint64_t seen = 0;
  for (;;) {
    auto started = [&] {
      return stop_.load(std::memory_order_acquire) ||
             generation_.load(std::memory_order_acquire) != seen;
    };
    if (!SpinUntil(started)) {
      std::unique_lock<std::mutex> l(mu_);
      start_.wait(l, started);
    }
    if (stop_.load()) return;
    seen = generation_.load(std::memory_order_acquire);
    Work(thread);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      // The caller may be asleep on done_: notify under mu_, so that it cannot
      // miss it between its check and its sleep.
      std::lock_guard<std::mutex> l(mu_);
      done_.notify_one();
    }
  }
}

void StepPool::Run(int n, const std::function<void(int)>& fn) {
  if (helpers_.empty() || n <= 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  fn_ = &fn;
  const int threads = num_threads();
  for (int t = 0; t < threads; ++t) {
    begin_[t] = static_cast<int>(static_cast<int64_t>(n) * t / threads);
    end_[t] = static_cast<int>(static_cast<int64_t>(n) * (t + 1) / threads);
    next_[t].next.store(begin_[t], std::memory_order_relaxed);
  }
  pending_.store(static_cast<int>(helpers_.size()), std::memory_order_relaxed);
  {
    std::lock_guard<std::mutex> l(mu_);
    generation_.fetch_add(1, std::memory_order_release);
  }
  start_.notify_all();
  Work(0);
  auto done = [&] { return pending_.load(std::memory_order_acquire) == 0; };
  if (!SpinUntil(done)) {
    std::unique_lock<std::mutex> l(mu_);
    done_.wait(l, done);
  }
}

}  // namespace strider::python
