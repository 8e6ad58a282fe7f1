#include "server/thread_shares.h"

#include <gtest/gtest.h>

#include <optional>
#include <thread>
#include <vector>

#include "core/threads/thread_pool.h"

namespace icedem::server {
namespace {

using Counts = std::vector<size_t>;

// One each first, then one more each in turn in the jobs' order, to those that want
// more, until the cores are given; never more than a job wants, never fewer than one.
TEST(ShareThreads, OneEachThenOneMoreEachInTurnUpToTheCores) {
  EXPECT_EQ(share_threads(2, Counts{}), Counts{});
  EXPECT_EQ(share_threads(2, Counts{2}), (Counts{2}));
  EXPECT_EQ(share_threads(2, Counts{2, 2}), (Counts{1, 1}));
  EXPECT_EQ(share_threads(4, Counts{4, 1, 3}), (Counts{2, 1, 1}));
  EXPECT_EQ(share_threads(5, Counts{4, 1, 3}), (Counts{2, 1, 2}));
  EXPECT_EQ(share_threads(8, Counts{3, 2}), (Counts{3, 2}));
  EXPECT_EQ(share_threads(7, Counts{8, 1}), (Counts{6, 1}));
  // More jobs than cores: one each all the same (a job is never held back).
  EXPECT_EQ(share_threads(1, Counts{2, 2, 1}), (Counts{1, 1, 1}));
}

// Pools join and leave: each one's concurrency() is its share of the cores at once,
// a job that started alone gives up threads when another joins and gets them back
// when it leaves.
TEST(ThreadShares, APoolsThreadsFollowTheJobsThatRun) {
  ThreadShares shares(2);
  ThreadPool first(2), second(2);
  std::optional<ThreadShares::Member> a(shares.join(&first));
  EXPECT_EQ(first.concurrency(), 2u);
  EXPECT_EQ(shares.threads_in_use(), 2u);
  {
    const ThreadShares::Member b = shares.join(&second);
    EXPECT_EQ(first.concurrency(), 1u);
    EXPECT_EQ(second.concurrency(), 1u);
    EXPECT_EQ(shares.threads_in_use(), 2u);
    EXPECT_EQ(shares.members(), 2u);
    // A pool that is stepped meanwhile runs its tasks on its share alone: one thread,
    // the caller's.
    const std::thread::id caller = std::this_thread::get_id();
    std::vector<std::thread::id> runner(64);
    first.run(runner.size(), [&](size_t t) { runner[t] = std::this_thread::get_id(); });
    for (const std::thread::id& id : runner) EXPECT_EQ(id, caller);
  }
  EXPECT_EQ(first.concurrency(), 2u);
  EXPECT_EQ(shares.members(), 1u);
  a.reset();
  EXPECT_EQ(shares.threads_in_use(), 0u);
  EXPECT_EQ(shares.members(), 0u);
}

}  // namespace
}  // namespace icedem::server
