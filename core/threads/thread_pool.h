// ThreadPool: a TaskRunner (core/parallel.h) with its own worker threads, for the
// callers of World (icedem run, the service's workers); World itself never starts one.
//
// ThreadPool(n) runs tasks on n threads: the caller of run() and n - 1 workers started
// by the constructor and joined by the destructor. Tasks are handed out one at a time
// from a shared counter, so a slow thread takes fewer. A step calls run() a few times,
// thousands of times a second, so an idle worker first spins briefly (the next call
// usually comes within microseconds) and only then sleeps.
//
// Thread safety: run() from one thread at a time.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "core/parallel.h"

namespace icedem {

class ThreadPool final : public TaskRunner {
 public:
  // REQUIRES: threads >= 1 (1: no worker, run() is the serial loop).
  explicit ThreadPool(size_t threads);
  ~ThreadPool() override;
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  size_t concurrency() const override { return workers_.size() + 1; }
  void run(size_t tasks, TaskFunction f) override;

 private:
  void work();
  void worker_loop();
  template <class T>
  T wait_while_equal(const std::atomic<T>& value, T old);
  void notify();

  std::vector<std::thread> workers_;
  // The job of the current generation: written by run() before it bumps generation_
  // (release), read by the workers after they see the new generation (acquire).
  const TaskFunction* job_ = nullptr;
  size_t tasks_ = 0;
  std::atomic<size_t> next_task_{0};
  // Workers that have not yet finished with the current generation: run() returns only
  // when it is 0, so no worker can still be taking tasks of an old job.
  std::atomic<size_t> busy_workers_{0};
  std::atomic<uint32_t> generation_{0};
  std::atomic<bool> stop_{false};
  // Where a thread that has spun long enough sleeps (wait_while_equal).
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<int> sleepers_{0};
};

}  // namespace icedem
