// The vector environment's threads: num_threads - 1 helpers that spin
// briefly, then sleep on a condition variable, between steps, and the calling
// thread, which works too.
// Run(n, fn) calls fn(i) once for every i in [0, n), each index taken by the
// next free thread, and returns when all are done. One Run at a time.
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
  void HelperLoop();
  void Work();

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
  int n_ = 0;
  std::atomic<int> next_{0};
};

}  // namespace strider::python
