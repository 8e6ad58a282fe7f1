// ThreadPool: a TaskRunner (core/parallel.h) with its own worker threads, for the
// callers of World (icedem run, the service's workers); World itself never starts one.
//
// ThreadPool(n) runs tasks on n threads: the caller of run() and n - 1 workers started
// by the constructor and joined by the destructor. Tasks are claimed one at a time, so
// a slow or descheduled thread takes fewer, and run() waits only for tasks, never for
// a worker that has not woken up (on a loaded machine the caller may well run every
// task itself). A step calls run() thousands of times a second, so an idle worker
// first spins briefly, then yields, and only then sleeps.
//
// Each thread claims the tasks of its own block (thread k of n: tasks
// [k * tasks / n, (k + 1) * tasks / n), the caller being thread 0), in order, and then
// takes over the blocks of the threads that have not started theirs after a short wait
// (asleep, or descheduled on a loaded machine), never a task of a block its owner has
// started. So when the runs of a step split the same data the same way (the bodies in
// ranges, and the contacts by their first body), each thread keeps working on the same
// part of it from one run to the next, and the data stays in its core's cache instead
// of moving between the cores; balancing the work between the blocks is the caller's
// (World balances its ranges by their cost). Which thread runs a task is still a matter
// of timing: results must not depend on it.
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

  // The threads that take tasks now (set_active): at most size().
  size_t concurrency() const override { return active_.load(std::memory_order_relaxed); }
  void run(size_t tasks, TaskFunction f) override;
  // The threads this pool has, the caller of run() included.
  size_t size() const { return workers_.size() + 1; }
  size_t capacity() const override { return size(); }
  // From the next run() on, tasks go to `threads` of them (clamped to [1, size()]).
  void set_active(size_t threads);

 private:
  // Tasks of one run() at most; more are run in several.
  static constexpr size_t kMaxTasks = 256;
  // Takes and runs the tasks of run `generation` that are still open in its own block
  // (thread `self`), then those of the blocks whose owners have not started theirs.
  void claim_and_run(uint64_t generation, size_t self);
  // Claims task t of run `generation` and runs it, if it is still open.
  void try_run(uint64_t generation, size_t t, const TaskFunction& job);
  void worker_loop(size_t self);
  // Whether worker `self` may take tasks of the runs to come (self < active_).
  bool takes_tasks(size_t self) const { return self < active_.load(); }
  // Returns once ready() holds: spins briefly, then yields, then sleeps until notify().
  template <class Ready>
  void await(Ready ready);
  void notify();

  std::vector<std::thread> workers_;
  uint64_t generation_ = 0;  // of the last run() (its caller's thread only)
  // What a waiting worker reads in its spin loop, on a cache line of its own: a line
  // that a run writes while workers spin on it moves between the cores at every write,
  // and it cost the caller a third of its speed (measured, docs/performance.md).
  // published_ is the current run's generation (never reused: 64 bits).
  alignas(64) std::atomic<uint64_t> published_{0};
  std::atomic<bool> stop_{false};
  std::atomic<size_t> active_{1};  // set_active's; the constructor sets size()
  // Per generation parity, the run's job, task count and threads (written once a run).
  alignas(64) std::atomic<const TaskFunction*> jobs_[2] = {nullptr, nullptr};
  std::atomic<size_t> counts_[2] = {0, 0};
  std::atomic<size_t> actives_[2] = {0, 0};
  // Tasks of the current run that have returned (what the caller of run() waits on).
  alignas(64) std::atomic<size_t> done_{0};
  // Per task: the generation in which it is open, or that generation with kTaken set
  // once a thread has claimed it (claim_and_run).
  alignas(64) std::atomic<uint64_t> open_[kMaxTasks] = {};
  // Where a thread that has waited long enough sleeps, and how many do.
  alignas(64) std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<int> waiting_{0};
  // Where the workers set_active has left out sleep (under mutex_), woken only by
  // set_active and the destructor, so that run() never wakes them for nothing.
  std::condition_variable parked_;
};

}  // namespace icedem
