// WorkerPool: threads started once and kept, so a frame does not pay for starting threads
// (the viewer renders up to sixty frames a second).
//
// run(tasks, threads, body) calls body(task, worker) once for every task in [0, tasks), on
// up to `threads` threads: the calling thread is worker 0, the pool's threads are workers
// 1, 2, ...; tasks are handed out in order from a shared counter. It returns how many
// workers the tasks were offered to; a pool thread that wakes only after every task has
// been taken sits the job out, and run() does not wait for it. If the system refuses to start a
// thread (std::thread throws std::system_error), the pool carries on with the threads it has, down
// to the caller alone: the work is the same, only slower. Calls of run() from several threads at
// once are served one after another. If body throws, no more tasks are handed out, run() waits for
// the tasks already running and rethrows the first exception.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace rt {

class WorkerPool {
 public:
  WorkerPool() = default;
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  // Stops and joins the pool's threads.
  ~WorkerPool();

  // The pool the renderer uses, started on first use.
  static WorkerPool& shared();

  int run(int tasks, int threads, const std::function<void(int task, int worker)>& body);

  // Threads the pool has started so far (not counting callers).
  int started() const;

 private:
  void work(int worker, std::uint64_t generation);

  mutable std::mutex mutex_;
  std::condition_variable wake_;  // a new job, or stop
  std::condition_variable done_;  // the last worker of a job finished
  std::vector<std::thread> threads_;
  // The current job, written under mutex_ before generation_ moves on.
  const std::function<void(int, int)>* body_ = nullptr;
  int tasks_ = 0;
  int workers_ = 0;  // workers of this job, the caller included
  std::atomic<int> next_{0};
  int running_ = 0;    // pool threads that joined this job and are still working on it
  bool open_ = false;  // whether pool threads may still join the current job
  std::uint64_t generation_ = 0;
  std::atomic<std::uint64_t> published_{0};  // generation_, for threads watching unlocked
  // How long a pool thread watches for a new job before it sleeps.
  static constexpr std::chrono::microseconds kWatch{200};
  std::exception_ptr failure_;  // the first exception a pool thread caught in this job
  bool stop_ = false;
  std::mutex serial_;  // one run() at a time
};

}  // namespace rt
