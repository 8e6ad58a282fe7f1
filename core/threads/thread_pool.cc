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
// How long a thread done with its own block waits for another thread to start its own
// before it takes it over: some microseconds (a pause is 10 to 140 cycles, by the
// processor), against well under one for a spinning thread to claim its first task.
constexpr int kStealPatience = 256;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Set in open_[t] once task t of the generation it holds has been claimed (generations
// count runs and stay far below 2^63).
constexpr uint64_t kTaken = uint64_t{1} << 63;

}  // namespace

ThreadPool::ThreadPool(size_t threads) : active_(threads) {
  assert(threads >= 1);
  workers_.reserve(threads - 1);
  for (size_t k = 1; k < threads; ++k) workers_.emplace_back([this, k] { worker_loop(k); });
}

ThreadPool::~ThreadPool() {
  stop_.store(true);
  notify();
  parked_.notify_all();  // (notify() took the mutex after the store: none can miss it)
  for (std::thread& w : workers_) w.join();
}

void ThreadPool::set_active(size_t threads) {
  active_.store(std::clamp<size_t>(threads, 1, size()));
  { std::lock_guard<std::mutex> lock(mutex_); }
  parked_.notify_all();
}

// A task of run g is claimed by one compare-and-swap of its slot from g (open in g) to
// g | kTaken, which also proves that g is still the current run: run() writes g into
// the slots of g's tasks before it publishes g, and a run is over only when each of its
// tasks has been claimed (and has returned). So a thread late from an old run, or one
// that read a later run's job or count, can never take a task it did not read the job
// of: its expected value is no longer (or never was) in the slot, and generations are
// never reused. The job of g lives in jobs_[g % 2], rewritten only by g + 2, which
// cannot start while a task of g is open.
void ThreadPool::try_run(uint64_t generation, size_t t, const TaskFunction& job) {
  uint64_t expected = generation;
  if (open_[t].load(std::memory_order_relaxed) != expected ||
      !open_[t].compare_exchange_strong(expected, generation | kTaken, std::memory_order_acq_rel,
                                        std::memory_order_relaxed)) {
    return;
  }
  job(t);
  // The task's writes happen before run() sees the count (sequentially consistent,
  // as the sleep protocol below needs).
  done_.fetch_add(1);
  if (waiting_.load() != 0) notify();
}

void ThreadPool::claim_and_run(uint64_t generation, size_t self) {
  const size_t count = counts_[generation & 1].load(std::memory_order_acquire);
  const TaskFunction* job = jobs_[generation & 1].load(std::memory_order_acquire);
  // The threads of this run (a worker left out by set_active takes none of its tasks).
  const size_t threads = actives_[generation & 1].load(std::memory_order_acquire);
  if (self >= threads) return;
  const auto block_begin = [&](size_t k) { return k * count / threads; };
  // Own block first.
  for (size_t t = block_begin(self); t < block_begin(self + 1); ++t) try_run(generation, t, *job);
  // Then, on round, the blocks of the threads that have not started theirs: a block
  // whose first task is still open after a short wait belongs to a thread that is
  // asleep or descheduled, and is taken over. A block whose owner has started is left
  // to it, although a task of it may still be open: taking it would move the data that
  // the owner's other runs of the step work on to this core, and back (measured in a
  // dense pack on two cores: taking such tasks made each thread's share of the body pass
  // slower than the whole pass on one thread; docs/performance.md, "Threads inside a
  // step").
  for (size_t k = 1; k < threads; ++k) {
    const size_t other = (self + k) % threads;
    const size_t first = block_begin(other), end = block_begin(other + 1);
    if (first == end) continue;
    for (int spin = 0; spin < kStealPatience && open_[first].load() == generation; ++spin) {
      cpu_relax();
    }
    if (open_[first].load() != generation) continue;
    for (size_t t = first; t < end; ++t) try_run(generation, t, *job);
  }
}

void ThreadPool::notify() {
  { std::lock_guard<std::mutex> lock(mutex_); }
  wake_.notify_all();
}

// No wake-up is lost: a sleeper counts itself in waiting_ before it looks at the
// condition, and whoever changes it (run() publishing a generation, a task counting
// itself done, the destructor) does so before it looks at waiting_ (both sequentially
// consistent), so one of the two sees the other.
template <class Ready>
void ThreadPool::await(Ready ready) {
  for (int k = 0; k < kSpinIterations + kYieldIterations; ++k) {
    if (ready()) return;
    if (k < kSpinIterations) {
      cpu_relax();
    } else {
      std::this_thread::yield();
    }
  }
  std::unique_lock<std::mutex> lock(mutex_);
  waiting_.fetch_add(1);
  while (!ready()) wake_.wait(lock);
  waiting_.fetch_sub(1);
}

void ThreadPool::worker_loop(size_t self) {
  uint64_t seen = 0;
  for (;;) {
    if (!takes_tasks(self)) {
      // Left out: asleep until set_active takes this worker in again (a run published
      // meanwhile is looked at below, and claim_and_run leaves it if it is not ours).
      std::unique_lock<std::mutex> lock(mutex_);
      parked_.wait(lock, [&] { return takes_tasks(self) || stop_.load(); });
      if (stop_.load()) return;
      continue;
    }
    const uint64_t now = published_.load(std::memory_order_acquire);
    if (now != seen) {
      claim_and_run(now, self);
      seen = now;
      continue;
    }
    // Nothing to take: wait for a new run or the stop.
    await([&] { return published_.load() != seen || stop_.load() || !takes_tasks(self); });
    if (stop_.load()) return;
  }
}

void ThreadPool::run(size_t tasks, TaskFunction f) {
  const size_t active = concurrency();
  if (active <= 1 || tasks <= 1) {
    for (size_t t = 0; t < tasks; ++t) f(t);
    return;
  }
  for (size_t first = 0; first < tasks; first += kMaxTasks) {
    const size_t count = std::min(kMaxTasks, tasks - first);
    auto shifted = [&](size_t t) { f(first + t); };
    const TaskFunction part = shifted;
    const uint64_t g = ++generation_;
    jobs_[g & 1].store(&part, std::memory_order_relaxed);
    counts_[g & 1].store(count, std::memory_order_relaxed);
    actives_[g & 1].store(active, std::memory_order_relaxed);
    for (size_t t = 0; t < count; ++t) open_[t].store(g, std::memory_order_relaxed);
    done_.store(0, std::memory_order_relaxed);
    published_.store(g);
    if (waiting_.load() != 0) notify();
    claim_and_run(g, 0);
    // The others' last tasks.
    await([&] { return done_.load() == count; });
  }
}

}  // namespace icedem
