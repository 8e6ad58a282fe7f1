#include "core/threads/thread_pool.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "core/parallel.h"

namespace icedem {
namespace {

// Every task index runs exactly once, for task counts below, at and above the thread
// count, and the pool can be used again and again (each run a new generation).
TEST(ThreadPool, RunsEveryTaskExactlyOnce) {
  for (size_t threads : {1u, 2u, 4u}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.concurrency(), threads);
    for (size_t tasks : {0u, 1u, 2u, 3u, 7u, 1000u}) {
      std::vector<std::atomic<int>> runs(tasks);
      pool.run(tasks, [&](size_t t) { runs[t].fetch_add(1, std::memory_order_relaxed); });
      for (size_t t = 0; t < tasks; ++t) EXPECT_EQ(runs[t].load(), 1) << threads << " " << t;
    }
  }
}

// Many short runs back to back, as a step makes them: every run's writes are complete
// and visible when run() returns (sum by hand: 0 + 1 + ... + 63 = 2016 a run).
TEST(ThreadPool, ManyShortRunsEachSeeAllTheirTasksDone) {
  ThreadPool pool(3);
  std::vector<long> slots(64);
  long total = 0;
  for (int round = 0; round < 1000; ++round) {
    pool.run(slots.size(), [&](size_t t) { slots[t] = static_cast<long>(t); });
    for (long v : slots) total += v;
    std::fill(slots.begin(), slots.end(), -1000);
  }
  EXPECT_EQ(total, 1000L * 2016L);
}

// Two tasks that each wait for the other to have started can only both finish when
// they run at the same time: a pool of two threads does run them together. (Bounded
// wait, so that a pool that ran them one after the other fails instead of hanging.)
TEST(ThreadPool, TwoThreadsRunTasksAtTheSameTime) {
  ThreadPool pool(2);
  std::atomic<int> started{0};
  std::atomic<int> met{0};
  pool.run(2, [&](size_t) {
    started.fetch_add(1);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (started.load() < 2 && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::yield();
    }
    if (started.load() == 2) met.fetch_add(1);
  });
  EXPECT_EQ(met.load(), 2);
}

// Each thread takes its own block of a run's tasks first (thread k of n: tasks
// [k * tasks / n, (k + 1) * tasks / n), the caller being thread 0), so that runs that
// split the same data alike keep each part on one core. With as many tasks as threads,
// each waiting until all have started, no thread can take a second task before every
// thread has taken its first, and each one's first try is its own task: so task 0 runs
// on the caller and tasks 1..3 on three different workers, every run alike. (A pool
// that handed tasks out in claim order would give the caller whichever it reached.)
TEST(ThreadPool, EachThreadTakesItsOwnBlockFirst) {
  constexpr size_t kThreads = 4;
  ThreadPool pool(kThreads);
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<std::thread::id> first_runner;
  for (int round = 0; round < 20; ++round) {
    std::vector<std::thread::id> runner(kThreads);
    std::atomic<size_t> started{0};
    pool.run(kThreads, [&](size_t t) {
      runner[t] = std::this_thread::get_id();
      started.fetch_add(1);
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
      while (started.load() < kThreads && std::chrono::steady_clock::now() < give_up) {
        std::this_thread::yield();
      }
    });
    ASSERT_EQ(started.load(), kThreads);
    EXPECT_EQ(runner[0], caller) << "round " << round;
    for (size_t a = 0; a < kThreads; ++a) {
      for (size_t b = a + 1; b < kThreads; ++b) EXPECT_NE(runner[a], runner[b]) << a << " " << b;
    }
    // The same worker runs the same task in every round.
    if (round == 0) first_runner = runner;
    EXPECT_EQ(runner, first_runner) << "round " << round;
  }
}

// A thread done with its own block does not take a task of a block whose owner has
// started it: here the worker's block is tasks 2 and 3, task 2 holds the worker for
// 50 ms once the caller's task 0 has seen it start, and task 3 must still be the
// worker's (a pool that took the next open task would give it to the idle caller).
TEST(ThreadPool, LeavesABlockToTheThreadThatStartedIt) {
  ThreadPool pool(2);
  const std::thread::id caller = std::this_thread::get_id();
  for (int round = 0; round < 5; ++round) {
    std::vector<std::thread::id> runner(4);
    std::atomic<bool> worker_started{false};
    pool.run(4, [&](size_t t) {
      runner[t] = std::this_thread::get_id();
      if (t == 0) {
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (!worker_started.load() && std::chrono::steady_clock::now() < give_up) {
          std::this_thread::yield();
        }
      }
      if (t == 2) {
        worker_started.store(true);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    });
    ASSERT_TRUE(worker_started.load());
    EXPECT_EQ(runner[0], caller) << "round " << round;
    EXPECT_EQ(runner[1], caller) << "round " << round;
    // Task 2 may have been taken over if the worker was late to start (then the caller
    // ran the whole block); once the worker has it, the rest of the block is its own.
    if (runner[2] != caller) {
      EXPECT_EQ(runner[3], runner[2]) << "round " << round;
    }
  }
}

// set_active(k) gives the runs after it to k threads (the caller and the first k - 1
// workers), clamped to [1, size()], and concurrency() says k. With 2 of 4, many runs of
// many tasks see at most two threads (a pool whose other workers still took tasks, or
// took over blocks, shows more); raised again, the parked workers come back: four tasks
// that each wait for all four to have started can only finish on four threads; with 1,
// the caller runs every task.
TEST(ThreadPool, SetActiveLimitsTheThreadsThatTakeTasks) {
  ThreadPool pool(4);
  EXPECT_EQ(pool.size(), 4u);
  const std::thread::id caller = std::this_thread::get_id();
  pool.set_active(2);
  EXPECT_EQ(pool.concurrency(), 2u);
  std::vector<std::thread::id> seen;
  std::mutex seen_mutex;
  for (int round = 0; round < 200; ++round) {
    pool.run(64, [&](size_t) {
      const std::lock_guard<std::mutex> lock(seen_mutex);
      if (std::find(seen.begin(), seen.end(), std::this_thread::get_id()) == seen.end()) {
        seen.push_back(std::this_thread::get_id());
      }
    });
  }
  EXPECT_LE(seen.size(), 2u);

  pool.set_active(9);
  EXPECT_EQ(pool.concurrency(), 4u);
  std::atomic<size_t> started{0};
  std::atomic<int> met{0};
  pool.run(4, [&](size_t) {
    started.fetch_add(1);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (started.load() < 4 && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::yield();
    }
    if (started.load() == 4) met.fetch_add(1);
  });
  EXPECT_EQ(met.load(), 4);

  pool.set_active(0);
  EXPECT_EQ(pool.concurrency(), 1u);
  std::vector<std::thread::id> runner(16);
  pool.run(16, [&](size_t t) { runner[t] = std::this_thread::get_id(); });
  for (const std::thread::id& id : runner) EXPECT_EQ(id, caller);
}

TEST(SerialTaskRunner, RunsTheTasksInOrderOnTheCallingThread) {
  SerialTaskRunner serial;
  EXPECT_EQ(serial.concurrency(), 1u);
  std::vector<size_t> order;
  const std::thread::id caller = std::this_thread::get_id();
  bool same_thread = true;
  serial.run(5, [&](size_t t) {
    order.push_back(t);
    same_thread &= std::this_thread::get_id() == caller;
  });
  EXPECT_EQ(order, (std::vector<size_t>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(same_thread);
}

}  // namespace
}  // namespace icedem
