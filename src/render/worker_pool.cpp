// The worker pool (see worker_pool.h). A job is published under the mutex with a new
// generation number; each pool thread wakes, joins it if its number is below the job's
// worker count and the job is still open, and the last one to finish wakes the caller.
// The caller closes the job once every task has been taken and waits only for the threads
// that joined: a thread the scheduler wakes late (tens of microseconds on a busy machine,
// more than a small frame's whole encoding) finds the job closed and does not hold the
// caller up.
#include "render/worker_pool.h"

#include <chrono>
#include <exception>
#include <system_error>
#include <utility>

namespace rt {

WorkerPool& WorkerPool::shared() {
  static WorkerPool pool;
  return pool;
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

int WorkerPool::started() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(threads_.size());
}

void WorkerPool::work(int worker, std::uint64_t seen) {
  std::unique_lock lock(mutex_);
  bool wanted = false;  // whether the last job asked for this thread (joined or too late)
  for (;;) {
    // After a job that asked for it, watch for the next one a little while before
    // sleeping, yielding the processor in between: a frame is a few jobs in a row (render,
    // cells, bytes), and a thread woken from sleep starts tens of microseconds late, which
    // is all of a small job. A thread the jobs do not ask for sleeps at once.
    if (wanted) {
      lock.unlock();
      const auto watch_until = std::chrono::steady_clock::now() + kWatch;
      while (published_.load(std::memory_order_acquire) == seen &&
             std::chrono::steady_clock::now() < watch_until)
        std::this_thread::yield();
      lock.lock();
    }
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    wanted = worker < workers_;
    if (!wanted || !open_) continue;  // not needed, or too late for this job
    ++running_;
    const std::function<void(int, int)>& body = *body_;
    const int tasks = tasks_;
    lock.unlock();
    std::exception_ptr failure;
    try {
      for (int t = next_.fetch_add(1); t < tasks; t = next_.fetch_add(1)) body(t, worker);
    } catch (...) {
      failure = std::current_exception();
      next_.store(tasks);  // hand out no more tasks
    }
    lock.lock();
    if (failure && !failure_) failure_ = failure;
    if (--running_ == 0) done_.notify_one();
  }
}

int WorkerPool::run(int tasks, int threads, const std::function<void(int, int)>& body) {
  std::lock_guard serial(serial_);
  int workers = 1;
  {
    std::lock_guard lock(mutex_);
    while (static_cast<int>(threads_.size()) + 1 < threads) {
      const int worker = static_cast<int>(threads_.size()) + 1;
      try {
        threads_.emplace_back([this, worker, g = generation_] { work(worker, g); });
      } catch (const std::system_error&) {
        break;  // no more threads to be had: make do with those started
      }
    }
    workers = std::max(1, std::min(threads, static_cast<int>(threads_.size()) + 1));
    if (workers > 1) {
      body_ = &body;
      tasks_ = tasks;
      workers_ = workers;
      next_.store(0);
      running_ = 0;
      open_ = true;
      ++generation_;
      published_.store(generation_, std::memory_order_release);
    }
  }
  if (workers == 1) {
    for (int t = 0; t < tasks; ++t) body(t, 0);
    return 1;
  }
  wake_.notify_all();
  std::exception_ptr failure;
  try {
    for (int t = next_.fetch_add(1); t < tasks; t = next_.fetch_add(1)) body(t, 0);
  } catch (...) {
    failure = std::current_exception();
    next_.store(tasks);
  }
  // Every task has been taken. Whatever happened, the threads that joined are done with
  // `body` before run() returns; those yet to wake will not join.
  std::unique_lock lock(mutex_);
  open_ = false;
  done_.wait(lock, [&] { return running_ == 0; });
  body_ = nullptr;
  if (!failure) failure = std::exchange(failure_, nullptr);
  failure_ = nullptr;
  if (failure) std::rethrow_exception(failure);
  return workers;
}

}  // namespace rt
