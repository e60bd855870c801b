// Tests of src/render/worker_pool.cpp: every task runs exactly once, on a worker the pool
// says it used; the threads are started once and kept across jobs; jobs from several
// threads at once are served one after another.
#include "render/worker_pool.h"

#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "harness/test.h"

namespace {

TEST(WorkerPool, EveryTaskRunsOnceOnAWorkerItCounts) {
  rt::WorkerPool pool;
  for (int threads : {1, 2, 3, 8}) {
    for (int tasks : {0, 1, 7, 1000}) {
      std::vector<std::atomic<int>> runs(static_cast<size_t>(tasks));
      std::atomic<int> bad_worker{0};
      const int used = pool.run(tasks, threads, [&](int task, int worker) {
        runs[static_cast<size_t>(task)].fetch_add(1);
        if (worker < 0 || worker >= threads) bad_worker.fetch_add(1);
      });
      int wrong = 0;
      for (const auto& r : runs) wrong += r.load() != 1;
      CHECK_EQ(wrong, 0);
      CHECK_EQ(bad_worker.load(), 0);
      CHECK(used >= 1 && used <= threads);
    }
  }
}

TEST(WorkerPool, ThreadsAreStartedOnceAndKept) {
  rt::WorkerPool pool;
  CHECK_EQ(pool.started(), 0);
  pool.run(100, 4, [](int, int) {});
  const int started = pool.started();
  CHECK(started <= 3);  // the caller is the fourth
  for (int job = 0; job < 50; ++job) pool.run(100, 4, [](int, int) {});
  CHECK_EQ(pool.started(), started);
  pool.run(10, 2, [](int, int) {});  // fewer threads: the spare ones sit this job out
  CHECK_EQ(pool.started(), started);
}

TEST(WorkerPool, ConcurrentCallersAreServedInTurn) {
  rt::WorkerPool pool;
  std::atomic<long> sum{0};
  std::vector<std::thread> callers;
  for (int c = 0; c < 4; ++c) {
    callers.emplace_back([&] {
      for (int job = 0; job < 20; ++job) {
        pool.run(50, 3, [&](int task, int) { sum.fetch_add(task); });
      }
    });
  }
  for (std::thread& t : callers) t.join();
  CHECK_EQ(sum.load(), 4L * 20 * (49 * 50 / 2));
}

}  // namespace

namespace {

// A task that throws: run() waits for the others, rethrows, and the pool works after it.
TEST(WorkerPool, AnExceptionReachesTheCallerAndThePoolGoesOn) {
  rt::WorkerPool pool;
  for (int thrower : {0, 37, 999}) {
    bool caught = false;
    try {
      pool.run(1000, 4, [&](int task, int) {
        if (task == thrower) throw std::runtime_error("task failed");
      });
    } catch (const std::runtime_error& e) {
      caught = std::string(e.what()) == "task failed";
    }
    CHECK(caught);
    std::atomic<int> ran{0};
    pool.run(500, 4, [&](int, int) { ran.fetch_add(1); });
    CHECK_EQ(ran.load(), 500);
  }
}

}  // namespace
