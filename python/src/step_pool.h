// The vector environment's threads: num_threads - 1 helpers that spin
// briefly, then sleep on a condition variable, between steps, and the calling
// thread, which works too.
// Run(n, fn) calls fn(i) once for every i in [0, n) and returns when all are
// done. One Run at a time. Thread t owns the t-th contiguous share of the
// indices and takes them first, so that an environment is stepped by the same
// core step after step and its world stays in that core's cache; a thread that
// has finished its share then takes what is left of the others' (the tail of
// a step, where one share has a reset and another none).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace strider::python {

class StepPool {
 public:
  explicit StepPool(int num_threads);  // >= 1; 1 runs everything on the caller
  ~StepPool();
  StepPool(const StepPool&) = delete;
  StepPool& operator=(const StepPool&) = delete;

  int num_threads() const { return static_cast<int>(helpers_.size()) + 1; }
  // `fn` must not throw.
  void Run(int n, const std::function<void(int)>& fn);

 private:
  void HelperLoop(int thread);
  void Work(int thread);

  std::vector<std::thread> helpers_;
  std::mutex mu_;
  std::condition_variable start_;
  std::condition_variable done_;
  // Changed under mu_ (so that a sleeping helper cannot miss a step), read
  // without it while spinning.
  std::atomic<uint64_t> generation_{0};
  std::atomic<bool> stop_{false};
  std::atomic<int> pending_{0};  // helpers still working on this step
  const std::function<void(int)>* fn_ = nullptr;
  // Share t is [begin_[t], end_[t]); next_[t] is its next untaken index
  // (taken by fetch_add, by its owner or by a thread that has finished).
  struct alignas(64) Cursor {
    std::atomic<int> next{0};
  };
  std::vector<int> begin_;
  std::vector<int> end_;
  std::vector<Cursor> next_;
};

}  // namespace strider::python
