// The one thread pool (thread_pool.hpp): every index once, whatever the number of jobs;
// jobs = 1 on the calling thread in order; the first exception back on the caller with no
// index started after it.
#include "hopslope/thread_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace hopslope {
namespace {

TEST(ThreadPool, EveryIndexOnceForAnyJobs) {
  for (int jobs : {0, 1, 2, 3, 8, 100}) {
    for (std::size_t count : {0u, 1u, 2u, 7u, 1000u}) {
      std::vector<std::atomic<int>> hits(count);
      parallel_for(count, jobs, [&](std::size_t i) { hits[i].fetch_add(1); });
      for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(hits[i].load(), 1) << "jobs " << jobs << ", index " << i;
    }
  }
}

TEST(ThreadPool, OneJobRunsInOrderOnTheCallingThread) {
  std::vector<std::size_t> order;
  std::set<std::thread::id> threads;
  parallel_for(50, 1, [&](std::size_t i) {
    order.push_back(i);
    threads.insert(std::this_thread::get_id());
  });
  ASSERT_EQ(order.size(), 50u);
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], i);
  EXPECT_EQ(threads, std::set<std::thread::id>{std::this_thread::get_id()});
}

TEST(ThreadPool, SeveralJobsUseSeveralThreads) {
  // Each task waits until two threads have entered: with two jobs the pool must run two
  // tasks at once (a pool that ran everything on one thread would never get past the wait).
  std::atomic<int> entered{0};
  std::mutex mu;
  std::set<std::thread::id> threads;
  parallel_for(2, 2, [&](std::size_t) {
    entered.fetch_add(1);
    while (entered.load() < 2) std::this_thread::yield();
    const std::lock_guard<std::mutex> lock(mu);
    threads.insert(std::this_thread::get_id());
  });
  EXPECT_EQ(threads.size(), 2u);
}

TEST(ThreadPool, TheFirstExceptionComesBackAndStopsTheHandingOut) {
  for (int jobs : {1, 2, 4}) {
    std::atomic<std::size_t> started{0};
    EXPECT_THROW(parallel_for(10000, jobs,
                              [&](std::size_t i) {
                                started.fetch_add(1);
                                if (i == 3) throw std::runtime_error("task 3");
                                std::this_thread::sleep_for(std::chrono::microseconds(20));
                              }),
                 std::runtime_error);
    // One job: 0, 1, 2 and the one that threw. More: the tasks the other jobs had taken
    // before the throw finish, and nothing near the 10 000 is started.
    if (jobs == 1) EXPECT_EQ(started.load(), 4u);
    else EXPECT_LT(started.load(), 1000u) << "jobs " << jobs;
  }
}

}  // namespace
}  // namespace hopslope
