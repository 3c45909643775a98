#include "mpc_server/thread_pool.h"

#include <stdexcept>
#include <string>

namespace hbmpc::mpc_server {

ThreadPool::ThreadPool(int num_threads) : num_threads_(num_threads) {
  if (num_threads < 1) {
    throw std::invalid_argument("ThreadPool needs at least one thread (got " +
                                std::to_string(num_threads) + ")");
  }
  workers_.reserve(num_threads - 1);
  for (int thread = 1; thread < num_threads; ++thread) {
    workers_.emplace_back([this, thread] { WorkerLoop(thread); });
  }
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  batch_ready_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void ThreadPool::Run(int n, TaskFunction function, void* task) {
  if (n <= 0) return;
  if (workers_.empty() || n == 1) {
    // Inline: exceptions propagate directly, as they would from a plain loop.
    for (int i = 0; i < n; ++i) function(task, i, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    batch_size_ = n;
    function_ = function;
    task_ = task;
    next_index_.store(0, std::memory_order_relaxed);
    first_error_ = nullptr;
    workers_busy_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  batch_ready_.notify_all();
  Drain(0);
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    batch_done_.wait(lock, [this] { return workers_busy_ == 0; });
    error = first_error_;
    first_error_ = nullptr;
  }
  if (error) std::rethrow_exception(error);
}

void ThreadPool::WorkerLoop(int thread) {
  unsigned long seen = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      batch_ready_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
    }
    Drain(thread);
    bool last;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last = --workers_busy_ == 0;
    }
    if (last) batch_done_.notify_one();
  }
}

void ThreadPool::Drain(int thread) {
  // The batch fields were published under mutex_, which this thread has acquired since (the
  // worker in WorkerLoop, the caller in Run), so plain reads are safe.
  while (true) {
    const int i = next_index_.fetch_add(1, std::memory_order_relaxed);
    if (i >= batch_size_) return;
    try {
      function_(task_, i, thread);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!first_error_) first_error_ = std::current_exception();
    }
  }
}

}  // namespace hbmpc::mpc_server
