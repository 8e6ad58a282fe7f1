// SqliteJobStore: the JobStore (storage/job_store.h) on one SQLite file.
//
// Schema, pragmas and the queue/lease protocol are described in docs/storage.md. In
// short:
// - The schema is a list of numbered migrations (kMigrations in the .cc); the number
//   applied is PRAGMA user_version. Never edit a released migration: append one.
// - The connection is a SqliteDatabase (WAL, synchronous=FULL, busy_timeout, foreign
//   keys): a transaction that returned is on disk and survives a power loss.
// - Every write is one BEGIN IMMEDIATE transaction; claim() is a single
//   UPDATE ... WHERE id = (SELECT oldest accepted) RETURNING; complete(), fail() and
//   update_progress() change a row only while `owner` holds its lease.
//
// Error mapping: unknown job id -> NotFound; a lost lease, a dismissed job or an
// idempotency key reused with another request -> FailedPrecondition; an invalid
// argument (unknown status filter, limit outside 1..1000, NaN progress, empty lease
// owner) -> InvalidArgument; SQLITE_BUSY beyond the busy timeout, I/O errors, a full
// disk -> Unavailable with SQLite's message; a row breaking one of our own invariants
// (constraint violation, a series blob that is not a whole number of doubles) -> Internal.
//
// Thread safety: every method may be called concurrently from any thread. One
// connection is shared and guarded by a mutex, which also serialises our
// multi-statement transactions; other processes on the same file are kept out by
// SQLite's locks (they wait up to the busy timeout).
#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"
#include "storage/job_store.h"
#include "storage/sqlite_database.h"

namespace icedem::storage {

struct SqliteJobStoreOptions {
  // How long a write waits for another process's transaction before the call fails
  // with Unavailable.
  int busy_timeout_ms = 5000;
  // Makes this store the file's only live user among exclusive openers: an advisory
  // lock (flock) on "<path>.lock", held for the store's lifetime and released by the
  // kernel when the process dies in any way (kill -9 included). A second exclusive
  // Open, from another process or this one, fails with FailedPrecondition naming the
  // holder's pid. The server opens its store so, because at start it requeues every
  // running job of another owner (requeue_abandoned): with two live servers on one
  // file, each would redo the other's work. Ignored for ":memory:".
  bool exclusive = false;
};

class SqliteJobStore : public JobStore {
 public:
  // The schema version this build writes (the number of migrations).
  static int schema_version();

  // Opens (creating when absent) the store at `path` and migrates it to
  // schema_version(). Unavailable when the file cannot be opened or migrated;
  // FailedPrecondition when its schema is newer than this build's, or when it is not
  // an SQLite database or is damaged (PRAGMA quick_check), the message naming the file.
  static Result<std::unique_ptr<SqliteJobStore>> Open(const std::string& path);
  static Result<std::unique_ptr<SqliteJobStore>> Open(const std::string& path,
                                                      const SqliteJobStoreOptions& options);

  ~SqliteJobStore() override;
  SqliteJobStore(const SqliteJobStore&) = delete;
  SqliteJobStore& operator=(const SqliteJobStore&) = delete;

  Result<CreateOutcome> create(const NewJob& job) override;
  Result<JobRecord> get(int64_t id) override;
  // `status` "" = any; limit must be 1..1000.
  Result<ListPage> list(const ListQuery& query) override;
  // `status` "" = all jobs.
  Result<int64_t> count(const std::string& status) override;

  Result<std::optional<JobRecord>> claim(const std::string& owner, const std::string& now,
                                         const std::string& lease_expiry) override;
  // `progress` is clamped to 0..1 (NaN is InvalidArgument).
  Status update_progress(int64_t id, const std::string& owner, double progress,
                         const std::string& message, const std::string& lease_expiry) override;
  Status renew_lease(int64_t id, const std::string& owner,
                     const std::string& lease_expiry) override;
  // Sets progress 1, `finished`, clears the lease; results and status in one transaction.
  Status complete(int64_t id, const std::string& owner, const JobResult& result,
                  const std::string& now) override;
  Status fail(int64_t id, const std::string& owner, const std::string& problem_json,
              const std::string& message, const std::string& now) override;
  // Sets `finished`, the message "dismissed" and clears the lease.
  Result<JobRecord> dismiss(int64_t id, const std::string& now) override;
  // Requeued jobs get progress 0, no lease and the message "requeued: ..."; their
  // `started` and `attempts` are kept (the next claim counts one more attempt).
  Result<int> requeue_abandoned(const std::string& live_owner, const std::string& now,
                                int max_attempts = 0) override;
  Result<int> requeue_expired(const std::string& now, int max_attempts = 0) override;
  // Released jobs get progress 0, no lease and the message "requeued: ...".
  Result<int> release(const std::string& owner) override;
  Result<int> purge_finished(const std::string& finished_before, int limit) override;

  // Results exist only for successful jobs. Series values come back bit for bit as
  // stored (NaN payloads, infinities and -0.0 included).
  Result<std::string> summary(int64_t id) override;
  Result<std::vector<StoredChannel>> series(int64_t id) override;
  // NotFound also for an index outside 0..frame_count-1.
  Result<std::string> frame(int64_t id, int index) override;
  Result<std::string> frame_slice(int64_t id, int index, int64_t offset_bytes,
                                  int64_t max_bytes) override;
  Result<int> frame_count(int64_t id) override;

  Result<StudyCreateOutcome> create_study(const NewStudy& study) override;
  Result<StudyRecord> get_study(int64_t id) override;
  Result<StudyListPage> list_studies(const StudyListQuery& query) override;
  Result<std::vector<StudyJobRow>> study_jobs(int64_t id) override;
  Result<std::vector<int64_t>> dismiss_study(int64_t id, const std::string& now) override;

 private:
  SqliteJobStore(std::unique_ptr<SqliteDatabase> db, int lock_fd)
      : db_(std::move(db)), lock_fd_(lock_fd) {}

  // Helpers; the caller holds mutex_.
  Result<std::optional<JobRecord>> load_locked(int64_t id);
  Status lease_lost_locked(int64_t id, const std::string& owner);
  // The outcome of a write guarded by `owner`'s lease that changed `changed` rows:
  // OK for one, the reason the lease is gone for none, the error of a failed write.
  Status lease_guarded_locked(int64_t id, const std::string& owner, const Result<int>& changed);
  Status require_result_locked(int64_t id);
  Status write_results_locked(int64_t id, const JobResult& result);
  // requeue_*: running jobs matching `condition` (SQL over ?1 = owner, ?2 = now).
  Result<int> requeue_where(const char* condition, const std::string& owner, const std::string& now,
                            int max_attempts);

  std::mutex mutex_;
  std::unique_ptr<SqliteDatabase> db_;
  int lock_fd_ = -1;  // the exclusive lock's file descriptor, or -1
};

}  // namespace icedem::storage
