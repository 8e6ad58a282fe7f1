#include "core/threads/thread_pool.h"

#include <algorithm>
#include <cassert>
#include <mutex>

namespace icedem {

namespace {

// An idle worker first spins (the next run() of a step usually comes within tens of
// microseconds), then yields its core to whoever is runnable (on a loaded machine the
// thread that will call run() next), then sleeps.
constexpr int kSpinIterations = 500;
constexpr int kYieldIterations = 200;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

constexpr uint64_t kIndexBits = 20, kTaskBits = 20;
constexpr uint64_t kFieldMask = (uint64_t{1} << kIndexBits) - 1;
static_assert(kIndexBits == kTaskBits);

uint64_t generation_of(uint64_t c) {
  return c >> (kIndexBits + kTaskBits);
}
uint64_t tasks_of(uint64_t c) {
  return (c >> kIndexBits) & kFieldMask;
}
uint64_t index_of(uint64_t c) {
  return c & kFieldMask;
}
bool has_work(uint64_t c) {
  return index_of(c) < tasks_of(c);
}

}  // namespace

ThreadPool::ThreadPool(size_t threads) {
  assert(threads >= 1);
  workers_.reserve(threads - 1);
  for (size_t k = 1; k < threads; ++k) workers_.emplace_back([this] { worker_loop(); });
}

ThreadPool::~ThreadPool() {
  stop_.store(true);
  notify();
  for (std::thread& w : workers_) w.join();
}

// The cursor holds the generation, the task count and the next task of the current
// run in one word, so that a task is claimed by one compare-and-swap that also proves
// the run is still the one the claimer read the job of: a worker late from an old run
// can never take a task of a new one. The job pointer of generation g lives in
// jobs_[g % 2], written before the cursor publishes g and rewritten only by g + 2,
// which cannot start before every task of g has been claimed.
bool ThreadPool::claim_and_run() {
  uint64_t c = cursor_.load(std::memory_order_acquire);
  for (;;) {
    if (!has_work(c)) return false;
    const TaskFunction* job = jobs_[generation_of(c) & 1].load(std::memory_order_acquire);
    if (cursor_.compare_exchange_weak(c, c + 1, std::memory_order_acq_rel,
                                      std::memory_order_acquire)) {
      (*job)(static_cast<size_t>(index_of(c)));
      // The task's writes happen before run() sees the count (sequentially consistent,
      // as the sleep protocol below needs).
      done_.fetch_add(1);
      if (waiting_.load() != 0) notify();
      return true;
    }
  }
}

void ThreadPool::notify() {
  { std::lock_guard<std::mutex> lock(mutex_); }
  wake_.notify_all();
}

void ThreadPool::worker_loop() {
  for (;;) {
    if (claim_and_run()) continue;
    // Nothing to take: wait for a new run (the cursor changes) or the stop.
    const uint64_t seen = cursor_.load(std::memory_order_acquire);
    bool changed = false;
    for (int k = 0; k < kSpinIterations + kYieldIterations && !changed; ++k) {
      if (k < kSpinIterations) {
        cpu_relax();
      } else {
        std::this_thread::yield();
      }
      changed = cursor_.load(std::memory_order_acquire) != seen || stop_.load();
    }
    if (!changed) {
      // No wake-up is lost: a sleeper counts itself in waiting_ before it looks at the
      // cursor, and run() moves the cursor before it looks at waiting_ (both
      // sequentially consistent), so one of the two sees the other.
      std::unique_lock<std::mutex> lock(mutex_);
      waiting_.fetch_add(1);
      while (cursor_.load() == seen && !stop_.load()) wake_.wait(lock);
      waiting_.fetch_sub(1);
    }
    if (stop_.load()) return;
  }
}

void ThreadPool::run(size_t tasks, TaskFunction f) {
  if (workers_.empty() || tasks <= 1) {
    for (size_t t = 0; t < tasks; ++t) f(t);
    return;
  }
  // More tasks than the cursor's field holds: in several runs.
  constexpr size_t kMaxTasks = kFieldMask;
  for (size_t first = 0; first < tasks; first += kMaxTasks) {
    const size_t count = std::min(kMaxTasks, tasks - first);
    auto shifted = [&](size_t t) { f(first + t); };
    const TaskFunction part = shifted;
    ++generation_;
    jobs_[generation_ & 1].store(&part, std::memory_order_release);
    done_.store(0, std::memory_order_relaxed);
    cursor_.store(((generation_ & kFieldMask) << (kIndexBits + kTaskBits)) |
                  (uint64_t{count} << kIndexBits));
    if (waiting_.load() != 0) notify();
    while (claim_and_run()) {
    }
    // The others' last tasks: spin, then sleep until the last one says it is done.
    for (int k = 0; k < kSpinIterations && done_.load(std::memory_order_acquire) != count; ++k) {
      cpu_relax();
    }
    if (done_.load(std::memory_order_acquire) != count) {
      std::unique_lock<std::mutex> lock(mutex_);
      waiting_.fetch_add(1);
      while (done_.load() != count) wake_.wait(lock);
      waiting_.fetch_sub(1);
    }
  }
}

}  // namespace icedem
