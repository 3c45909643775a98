#pragma once
// One pool of worker threads for a planner's parallel parts (derivatives over knots, rollouts over
// candidates). Created once; running a batch allocates nothing: the task is passed by reference
// through a plain function pointer, never copied into a std::function.

#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace hbmpc::mpc_server {

class ThreadPool {
 public:
  // num_threads ≥ 1 includes the calling thread (1: everything runs inline, no workers).
  // Throws std::invalid_argument for num_threads < 1.
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return num_threads_; }

  // Calls task(i, thread) for i in [0, n) and returns when all are done. thread ∈ [0, num_threads)
  // identifies the executing thread, so callers can index per-thread scratch (mjData, buffers); the
  // calling thread is thread 0 and takes part. Indices are handed out dynamically, so results must
  // not depend on which thread ran which i. The first exception a task throws is rethrown here
  // once the batch has finished (the remaining indices still run). Not re-entrant: a task must
  // not call ParallelFor on the same pool, and only one thread may drive the pool at a time.
  template <typename Task>
  void ParallelFor(int n, Task&& task) {
    using Stored = std::remove_reference_t<Task>;
    Run(n, &Trampoline<Stored>, const_cast<void*>(static_cast<const void*>(&task)));
  }

 private:
  using TaskFunction = void (*)(void* task, int i, int thread);

  template <typename Stored>
  static void Trampoline(void* task, int i, int thread) {
    (*static_cast<Stored*>(task))(i, thread);
  }

  void Run(int n, TaskFunction function, void* task);
  void WorkerLoop(int thread);
  // Takes indices of the current batch until none is left.
  void Drain(int thread);

  const int num_threads_;
  std::vector<std::thread> workers_;

  std::mutex mutex_;
  std::condition_variable batch_ready_;
  std::condition_variable batch_done_;
  // Guarded by mutex_:
  unsigned long generation_ = 0;  // bumped per batch; workers wait for a change
  int workers_busy_ = 0;
  bool stopping_ = false;
  std::exception_ptr first_error_;
  // The current batch; written under mutex_ before generation_ is bumped.
  int batch_size_ = 0;
  TaskFunction function_ = nullptr;
  void* task_ = nullptr;
  std::atomic<int> next_index_{0};
};

}  // namespace hbmpc::mpc_server
