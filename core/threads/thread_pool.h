// ThreadPool: a TaskRunner (core/parallel.h) with its own worker threads, for the
// callers of World (icedem run, the service's workers); World itself never starts one.
//
// ThreadPool(n) runs tasks on n threads: the caller of run() and n - 1 workers started
// by the constructor and joined by the destructor. Tasks are claimed one at a time
// from a shared cursor, so a slow or descheduled thread takes fewer, and run() waits
// only for tasks, never for a worker that has not woken up (on a loaded machine the
// caller may well run every task itself). A step calls run() thousands of times a
// second, so an idle worker first spins briefly, then yields, and only then sleeps.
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
  // Takes and runs one task of the current run; false when none is left.
  bool claim_and_run();
  void worker_loop();
  void notify();

  std::vector<std::thread> workers_;
  uint64_t generation_ = 0;  // of the last run() (its caller's thread only)
  // The current run: generation (top bits), task count, next task (claim_and_run).
  std::atomic<uint64_t> cursor_{0};
  std::atomic<const TaskFunction*> jobs_[2] = {nullptr, nullptr};
  std::atomic<size_t> done_{0};  // tasks of the current run that have returned
  std::atomic<bool> stop_{false};
  // Where a thread that has waited long enough sleeps, and how many do.
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<int> waiting_{0};
};

}  // namespace icedem
