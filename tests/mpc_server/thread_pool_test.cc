#include "mpc_server/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "tests/support/allocation_counter.h"

namespace hbmpc::mpc_server {
namespace {

TEST(ThreadPoolTest, RejectsZeroThreads) { EXPECT_THROW(ThreadPool(0), std::invalid_argument); }

TEST(ThreadPoolTest, EveryIndexRunsExactlyOnceOverManyBatches) {
  ThreadPool pool(3);
  std::vector<long> sums(64, 0);
  std::vector<int> hits(64, 0);
  for (int batch = 0; batch < 2000; ++batch) {
    const int n = batch % 65;  // includes empty and single-index batches
    pool.ParallelFor(n, [&](int i, int) {
      sums[i] += batch;
      ++hits[i];
    });
  }
  // Index i ran in every batch with n > i, i.e. batch % 65 > i.
  for (int i = 0; i < 64; ++i) {
    long expected_sum = 0;
    int expected_hits = 0;
    for (int batch = 0; batch < 2000; ++batch) {
      if (batch % 65 > i) {
        expected_sum += batch;
        ++expected_hits;
      }
    }
    EXPECT_EQ(hits[i], expected_hits) << "index " << i;
    EXPECT_EQ(sums[i], expected_sum) << "index " << i;
  }
}

TEST(ThreadPoolTest, ThreadIdsAreInRange) {
  for (int threads : {1, 2, 4}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.num_threads(), threads);
    std::vector<int> thread_of(500, -1);
    for (int batch = 0; batch < 20; ++batch) {
      pool.ParallelFor(500, [&](int i, int thread) { thread_of[i] = thread; });
      for (int i = 0; i < 500; ++i) {
        ASSERT_GE(thread_of[i], 0);
        ASSERT_LT(thread_of[i], threads);
      }
    }
  }
}

TEST(ThreadPoolTest, OneThreadRunsInlineInOrder) {
  ThreadPool pool(1);
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<int> order;
  order.reserve(10);
  pool.ParallelFor(10, [&](int i, int thread) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    EXPECT_EQ(thread, 0);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
}

TEST(ThreadPoolTest, TwoThreadsRunConcurrently) {
  // Index 0 waits for index 1 to start: with only one executing thread this could not finish.
  ThreadPool pool(2);
  std::atomic<bool> second_started{false};
  std::atomic<bool> first_saw_second{false};
  std::vector<int> thread_of(2, -1);
  pool.ParallelFor(2, [&](int i, int thread) {
    thread_of[i] = thread;
    if (i == 1) {
      second_started = true;
      return;
    }
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!second_started && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::yield();
    }
    first_saw_second = second_started.load();
  });
  EXPECT_TRUE(first_saw_second);
  EXPECT_NE(thread_of[0], thread_of[1]);
}

TEST(ThreadPoolTest, BatchesDoNotAllocate) {
  ThreadPool pool(4);
  std::vector<double> out(100, 0.0);
  pool.ParallelFor(100, [&](int i, int) { out[i] = i; });  // warm up
  long allocations = 0;
  {
    testing::CountAllocations count;
    for (int batch = 0; batch < 200; ++batch) {
      pool.ParallelFor(100, [&](int i, int thread) { out[i] += i * 0.5 + thread * 0.0; });
    }
    allocations = count.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_DOUBLE_EQ(out[7], 7 + 200 * 3.5);
}

TEST(ThreadPoolTest, RethrowsTheTaskExceptionAfterTheBatch) {
  for (int threads : {1, 3}) {
    ThreadPool pool(threads);
    std::vector<std::atomic<int>> ran(50);
    EXPECT_THROW(pool.ParallelFor(50,
                                  [&](int i, int) {
                                    if (i == 7) throw std::runtime_error("task 7");
                                    ++ran[i];
                                  }),
                 std::runtime_error);
    if (threads > 1) {
      // The pool finishes the batch before rethrowing, so nothing is still running afterwards.
      for (int i = 0; i < 50; ++i) EXPECT_EQ(ran[i].load(), i == 7 ? 0 : 1) << i;
    }
    // The pool stays usable.
    int total = 0;
    std::atomic<int> counted{0};
    pool.ParallelFor(10, [&](int i, int) { counted += i; });
    total = counted;
    EXPECT_EQ(total, 45);
  }
}

}  // namespace
}  // namespace hbmpc::mpc_server
