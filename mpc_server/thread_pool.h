#pragma once
// One pool of worker threads for a planner's parallel parts (derivatives over knots, rollouts over
// candidates). Created once; running a batch allocates nothing.

#include <cstddef>
#include <functional>

namespace hbmpc::planners {

class ThreadPool {
 public:
  // num_threads ≥ 1 includes the calling thread (1: everything runs inline, no workers).
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const;

  // Calls task(i, thread) for i in [0, n) and returns when all are done. thread ∈ [0, num_threads)
  // identifies the executing thread, so callers can index per-thread scratch (mjData, buffers).
  // Results must not depend on which thread ran which i.
  void ParallelFor(int n, const std::function<void(int i, int thread)>& task);
};

}  // namespace hbmpc::planners
