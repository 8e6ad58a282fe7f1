// JobService: accepts jobs into the store and runs them on a bounded pool of worker
// threads, in submission order.
//
// A worker claims the oldest accepted job with a lease, runs it (core/run.h) while
// reporting progress to the store (which renews the lease) and checking a cancel flag,
// and writes the results with the final status in one transaction. DELETE dismisses a
// job in the store and raises its flag, so a running simulation stops within a few
// hundred steps. At start, jobs a dead process left running go back to the queue
// (they run again from the start; runs are deterministic, so the result is the same).
//
// One more thread does the maintenance, at start and then every lease_s / 4 (or
// retain_s / 20 if shorter; between 0.05 s and 10 min). It renews the leases of this
// process's runs (a heartbeat), then requeues running jobs whose lease expired: a job
// whose result could not be written runs again rather than staying "running" until
// the next start. With JobServiceOptions::retain_s it also
// deletes finished jobs once they are older than that.
//
// Thread safety: all public methods may be called from any thread.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "api/problem.h"
#include "server/auth.h"
#include "server/clock.h"
#include "server/cost_check.h"
#include "server/thread_shares.h"
#include "storage/job_store.h"

namespace icedem::server {

struct JobServiceOptions {
  int workers = 2;  // jobs run at once, >= 1
  // The most threads one job may step on, >= 1: a job gets min(numerics.threads, this),
  // so up to workers x threads_per_job threads simulate at once. Results do not depend
  // on it (core/parallel.h).
  int threads_per_job = 1;
  // The threads the running jobs share (server/thread_shares.h), >= 1; 0: one per core
  // of the machine. A job that runs alone may step on min(numerics.threads,
  // threads_per_job) of them; jobs running at once get them between them.
  int cores = 0;
  double lease_s = 120.0;            // a claimed job's lease, renewed with every progress write
  double progress_interval_s = 0.5;  // how often progress goes to the store
  double max_cost = 2.0e10;          // refuse jobs above this estimate (floes x steps)
  // Refuse jobs whose estimated peak memory (bytes) or series length (samples per
  // channel) is above these (server/cost_check.h; 422 too-costly).
  double max_job_memory_bytes = 1073741824.0;
  double max_series_samples = 2.0e6;
  // A job claimed this many times without finishing (its process died each time) is
  // failed at the next requeue instead of running again (a poison job); >= 1.
  int max_attempts = 3;
  int max_queue = 1000;  // accepted jobs waiting; beyond: 503
  std::string owner;     // this process's lease owner name (unique per start)
  // Retention: a job that finished (successful, failed or dismissed) is deleted with
  // its results this long after it finished, s; 0 keeps every job forever.
  double retain_s = 0.0;
  // Writing a result that fails (disk full, store busy) is tried this many more
  // times, waiting 0.25 s, then twice as long each time. If it still fails, the job
  // stays running until its lease expires, and the maintenance sweep then requeues it.
  int write_retries = 3;
};

// Counters for /metrics.
struct JobMetrics {
  int64_t completed = 0, failed = 0, cancelled = 0;
  int64_t purged = 0;    // finished jobs deleted by retention
  int64_t requeued = 0;  // running jobs requeued at runtime because their lease expired
  double run_seconds_sum = 0.0;
  std::vector<double> run_seconds_bounds{0.1, 0.5, 1, 5, 10, 30, 60, 300, 1800, 7200};
  std::vector<int64_t> run_seconds_buckets = std::vector<int64_t>(10, 0);  // cumulative
  int64_t run_seconds_count = 0;
};

// What a submission of a job or a study gives besides its record: the problem to
// answer with when it was refused, or whether an earlier request stored it.
struct Submission {
  bool replayed = false;
  std::optional<api::Problem> problem;
  int retry_after_s = 0;  // with a 503 or a 429
  std::string cause;      // for the log only (a store failure in SQLite's words)
};

// The outcome of a submission: the job, or the problem to answer with.
struct SubmitResult : Submission {
  std::optional<storage::JobRecord> job;
};

// The outcome of a study submission.
struct StudySubmitResult : Submission {
  std::optional<storage::StudyRecord> study;
};

class JobService {
 public:
  JobService(storage::JobStore* store, Clock* clock, JobServiceOptions options);
  ~JobService();
  JobService(const JobService&) = delete;
  JobService& operator=(const JobService&) = delete;

  // Requeues abandoned jobs and starts the workers.
  Status start();
  // Stops the workers: running simulations are cancelled and stay "running" in the
  // store under this owner, so the next start runs them again. Idempotent.
  void stop();

  // Validates `body` (JSON text) and stores the job for `submitter` (its name is the
  // job's owner and scopes `idempotency_key`, which may be ""). Refused with 503
  // queue-full at max_queue accepted jobs, and with 429 quota-exceeded when the
  // submitter already has its max_queued accepted + running jobs (both checked
  // atomically with the insert).
  SubmitResult submit(const std::string& body, const std::string& idempotency_key,
                      const Principal& submitter = Principal{});
  // Dismisses an accepted or running job (stopping its run).
  Result<storage::JobRecord> cancel(int64_t id);

  // Validates a study (api/study_json.h) and stores it with all its jobs in one
  // transaction. Every job passes the cost limits of a job; the study is refused whole
  // (503 queue-full, 429 quota-exceeded) when its jobs do not fit the queue or the
  // submitter's quota. Idempotency keys as for jobs, in their own namespace.
  StudySubmitResult submit_study(const std::string& body, const std::string& idempotency_key,
                                 const Principal& submitter = Principal{});
  // Dismisses the study's accepted and running jobs (stopping those running here).
  Result<std::vector<int64_t>> cancel_study(int64_t id);

  storage::JobStore* store() { return store_; }
  JobMetrics metrics();
  int workers() const { return options_.workers; }
  // Threads the running jobs step on now (their shares of options_.cores).
  size_t job_threads() const { return shares_.threads_in_use(); }
  size_t jobs_sharing_threads() const { return shares_.members(); }

 private:
  void worker_loop();
  void maintenance_loop();
  // Calls `write` until it succeeds, the lease is lost (FailedPrecondition) or the
  // retries are used up; returns the last status.
  Status write_with_retries(const std::function<Status()>& write);
  void run_job(const storage::JobRecord& job);
  std::string stamp(double offset_s = 0.0);
  // The limits a submitted job is held to (options_).
  CostLimits cost_limits() const {
    return {options_.max_cost, options_.max_job_memory_bytes, options_.max_series_samples};
  }

  storage::JobStore* store_;
  Clock* clock_;
  JobServiceOptions options_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_;              // workers: a job was queued, or stop
  std::condition_variable maintenance_wake_;  // the maintenance thread: stop
  bool stopping_ = false;
  std::map<int64_t, std::shared_ptr<std::atomic<bool>>> running_;  // cancel flags
  JobMetrics metrics_;
  ThreadShares shares_;
};

}  // namespace icedem::server
