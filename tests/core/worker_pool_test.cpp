// The bounded worker pool: every index once, never more than N at a time, exceptions stay inside.
#include "ctxmap/core/worker_pool.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace ctxmap::core {
namespace {

TEST(WorkerPool, RunsEveryIndexExactlyOnce) {
  std::vector<std::atomic<int>> runs(257);
  run_bounded(runs.size(), 5, [&](std::size_t k) { ++runs[k]; });
  for (std::size_t k = 0; k < runs.size(); ++k) EXPECT_EQ(runs[k].load(), 1) << k;
}

TEST(WorkerPool, NeverMoreJobsAtOnceThanThreads) {
  std::mutex m;
  int running = 0, most = 0;
  run_bounded(64, 3, [&](std::size_t) {
    {
      std::lock_guard lock(m);
      most = std::max(most, ++running);
    }
    std::this_thread::yield();
    std::lock_guard lock(m);
    --running;
  });
  EXPECT_LE(most, 3);
  EXPECT_GE(most, 1);
}

// Three jobs wait for each other: they can only all finish when three threads really run at once.
TEST(WorkerPool, ThreadsRunConcurrently) {
  std::mutex m;
  std::condition_variable cv;
  int arrived = 0;
  run_bounded(3, 3, [&](std::size_t) {
    std::unique_lock lock(m);
    ++arrived;
    cv.notify_all();
    cv.wait(lock, [&] { return arrived == 3; });
  });
  EXPECT_EQ(arrived, 3);
}

TEST(WorkerPool, ExceptionsGoToTheHandlerAndTheRestRuns) {
  std::mutex m;
  std::vector<std::size_t> failed;
  std::atomic<int> done{0};
  run_bounded(
      20, 4,
      [&](std::size_t k) {
        if (k % 5 == 0) throw std::runtime_error("job " + std::to_string(k));
        if (k == 7) throw 42;  // not even a std::exception
        ++done;
      },
      [&](std::size_t k, std::exception_ptr e) {
        std::lock_guard lock(m);
        failed.push_back(k);
        if (k == 5) throw std::logic_error("the handler fails too");  // dropped
        try {
          std::rethrow_exception(e);
        } catch (const std::runtime_error& r) {
          EXPECT_EQ(std::string(r.what()), "job " + std::to_string(k));
        } catch (int) {
          EXPECT_EQ(k, 7u);
        }
      });
  std::sort(failed.begin(), failed.end());
  EXPECT_EQ(failed, (std::vector<std::size_t>{0, 5, 7, 10, 15}));
  EXPECT_EQ(done.load(), 15);
}

TEST(WorkerPool, NoJobsAndOddThreadCounts) {
  int runs = 0;
  run_bounded(0, 4, [&](std::size_t) { ++runs; });
  EXPECT_EQ(runs, 0);
  run_bounded(3, 0, [&](std::size_t) { ++runs; });  // at least one thread
  EXPECT_EQ(runs, 3);
  std::atomic<int> many{0};
  run_bounded(2, 100, [&](std::size_t) { ++many; });
  EXPECT_EQ(many.load(), 2);
}

}  // namespace
}  // namespace ctxmap::core
