#include "core/threads/thread_pool.h"

#include <cassert>
#include <mutex>

namespace icedem {

namespace {

// About 20-50 microseconds of spinning (a pause is some tens of cycles): longer than
// the serial stretch between two run() calls of one step, far shorter than a
// scheduler's time slice, so an idle pool costs little CPU.
constexpr int kSpinIterations = 4000;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

}  // namespace

// Spins until `value` differs from `old`, then sleeps until it does; returns the new
// value. Sleeping uses a mutex and a condition variable (portable, and the waits are
// rare: a busy run() call comes back within the spin). No wake-up is
// lost: a sleeper counts itself in sleepers_ before it looks at the value, and
// notify() changes the value before it looks at sleepers_ (both sequentially
// consistent), so one of the two sees the other.
template <class T>
T ThreadPool::wait_while_equal(const std::atomic<T>& value, T old) {
  for (int k = 0; k < kSpinIterations; ++k) {
    const T now = value.load(std::memory_order_acquire);
    if (now != old) return now;
    cpu_relax();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  sleepers_.fetch_add(1);
  T now = value.load();
  while (now == old) {
    wake_.wait(lock);
    now = value.load();
  }
  sleepers_.fetch_sub(1);
  return now;
}

// Called after a value others may wait on has changed.
void ThreadPool::notify() {
  if (sleepers_.load() == 0) return;
  { std::lock_guard<std::mutex> lock(mutex_); }
  wake_.notify_all();
}

ThreadPool::ThreadPool(size_t threads) {
  assert(threads >= 1);
  workers_.reserve(threads - 1);
  for (size_t k = 1; k < threads; ++k) workers_.emplace_back([this] { worker_loop(); });
}

ThreadPool::~ThreadPool() {
  stop_.store(true, std::memory_order_relaxed);
  generation_.fetch_add(1);
  notify();
  for (std::thread& w : workers_) w.join();
}

void ThreadPool::work() {
  const TaskFunction& f = *job_;
  for (;;) {
    const size_t t = next_task_.fetch_add(1, std::memory_order_relaxed);
    if (t >= tasks_) return;
    f(t);
  }
}

void ThreadPool::worker_loop() {
  // The generation the pool was built with, not a fresh load: run() may already have
  // started the first job before this thread got here.
  uint32_t seen = 0;
  for (;;) {
    seen = wait_while_equal(generation_, seen);
    if (stop_.load(std::memory_order_relaxed)) return;
    work();
    // Release: the tasks' writes happen before run() sees the count reach 0.
    if (busy_workers_.fetch_sub(1) == 1) notify();
  }
}

void ThreadPool::run(size_t tasks, TaskFunction f) {
  if (workers_.empty() || tasks <= 1) {
    for (size_t t = 0; t < tasks; ++t) f(t);
    return;
  }
  job_ = &f;
  tasks_ = tasks;
  next_task_.store(0, std::memory_order_relaxed);
  busy_workers_.store(workers_.size(), std::memory_order_relaxed);
  generation_.fetch_add(1);
  notify();
  work();
  for (size_t busy = busy_workers_.load(std::memory_order_acquire); busy != 0;
       busy = busy_workers_.load(std::memory_order_acquire)) {
    wait_while_equal(busy_workers_, busy);
  }
  job_ = nullptr;
}

}  // namespace icedem
