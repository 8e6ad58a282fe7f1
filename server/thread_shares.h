// ThreadShares: the cores that the running jobs' threads share.
//
// Each job runs on a ThreadPool of the threads it may use (min(numerics.threads,
// --threads-per-job)). The jobs running at once share `cores` threads (--cores, by
// default the machine's): each gets one, then, in the order they started, one more each
// in turn while it has fewer than its pool and threads are left (share_threads). The
// shares are given out again whenever a job starts or ends, so a job that had every
// core to itself drops to its share when another starts and gets them back when that
// one ends. A job whose threads would outnumber the cores loses more than it gains: a
// step waits for its slowest thread, and a thread the machine has descheduled holds
// it (docs/performance.md, "Threads on a loaded machine"). Which threads a job steps on
// changes no bit of its results (core/parallel.h).
//
// Thread safety: every member from any thread.
#pragma once

#include <cstddef>
#include <mutex>
#include <span>
#include <vector>

#include "core/threads/thread_pool.h"

namespace icedem::server {

// The threads each of the jobs gets when they want `wanted` (each >= 1) and `cores`
// (>= 1) are shared between them, in the order given: at least one each (the jobs may
// then outnumber the cores: a job is never held back for want of one), then one more
// each in turn to those that want more, until `cores` are given.
std::vector<size_t> share_threads(size_t cores, std::span<const size_t> wanted);

class ThreadShares {
 public:
  explicit ThreadShares(size_t cores);  // REQUIRES: cores >= 1

  // A running job's place in the sharing, from join() to its destruction (which must
  // come before the pool's).
  class Member {
   public:
    Member(Member&& other) noexcept;
    Member& operator=(Member&&) = delete;
    ~Member();

   private:
    friend class ThreadShares;
    Member(ThreadShares* shares, ThreadPool* pool) : shares_(shares), pool_(pool) {}
    ThreadShares* shares_;
    ThreadPool* pool_;
  };
  // Takes the pool of a job that starts into the sharing (its set_active is then this
  // object's until the Member goes).
  Member join(ThreadPool* pool);

  // Threads given to the running jobs now, and how many jobs hold them.
  size_t threads_in_use() const;
  size_t members() const;

 private:
  void leave(ThreadPool* pool);
  void share_out();  // REQUIRES: mutex_ held

  const size_t cores_;
  mutable std::mutex mutex_;
  std::vector<ThreadPool*> pools_;  // in the order the jobs started
  size_t in_use_ = 0;
};

}  // namespace icedem::server
