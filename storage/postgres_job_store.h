// PostgresJobStore: the JobStore (storage/job_store.h) on a PostgreSQL database, so that
// several `icedem serve` processes, on several machines, share one queue.
//
// The promises are those of SqliteJobStore (docs/storage.md, "PostgreSQL"):
// - create() commits (synchronous_commit as the server has it, "on" by default) before
//   it returns; idempotency keys are UNIQUE (submitted_by, idempotency_key).
// - claim() is one statement: UPDATE ... WHERE id = (SELECT ... FOR UPDATE SKIP LOCKED
//   LIMIT 1) RETURNING, so racing servers never wait for, nor take, the same job.
// - update_progress(), renew_lease(), complete() and fail() change a job only while
//   `owner` holds its lease; complete() writes results and status in one transaction.
// - shared_by_servers() is true: a starting server calls requeue_expired() (no owner
//   test), not requeue_abandoned(), since another owner is most likely another live
//   server; a dead server's jobs go back to the queue when their lease ends, whichever
//   server looks first (server/job_service.cc). requeue_abandoned() itself behaves as
//   on SQLite, for tools that know that every other owner is dead.
// - Admission counts and idempotency look-ups are serialised across servers by a
//   transaction-scoped advisory lock, so racing submissions never overshoot a limit.
// - The schema is a list of numbered migrations applied at Open under an advisory lock:
//   several servers starting at once apply each exactly once.
// - Series and frames are bytea; a large one is read in slices (substring) of
//   kReadChunkBytes, so no single statement result holds more than one slice.
//
// Errors map as for SQLite (unknown id NotFound, lost lease FailedPrecondition, bad
// arguments InvalidArgument, our bugs Internal); a database that cannot be reached
// (down, restarting, the connection lost) is Unavailable, and the next call connects
// again by itself.
//
// Thread safety: every method may be called from any thread concurrently; each call
// borrows one connection of a small pool for its duration.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/status.h"
#include "storage/job_store.h"
#include "storage/pg_connection.h"

namespace icedem::storage {

struct PostgresJobStoreOptions {
  // Connections per process: at most this many store calls run at once; more wait.
  int pool_size = 4;
  // Bytes read per statement from one series channel or frame.
  int read_chunk_bytes = 1 << 20;
};

class PostgresJobStore : public JobStore {
 public:
  // The schema version this build writes (the number of migrations).
  static int schema_version();
  // True for a postgres:// or postgresql:// URL (what --store takes).
  static bool is_url(const std::string& s);

  // Connects to `url` and migrates its schema to schema_version(). Unavailable when
  // the database cannot be reached; FailedPrecondition when its schema is newer than
  // this build's. The URL (which may hold a password) appears in no message.
  static Result<std::unique_ptr<PostgresJobStore>> Open(
      const std::string& url, const PostgresJobStoreOptions& options = {});

  Result<CreateOutcome> create(const NewJob& job) override;
  Result<JobRecord> get(int64_t id) override;
  Result<ListPage> list(const ListQuery& query) override;
  Result<int64_t> count(const std::string& status) override;
  Result<std::optional<JobRecord>> claim(const std::string& owner, const std::string& now,
                                         const std::string& lease_expiry) override;
  Status update_progress(int64_t id, const std::string& owner, double progress,
                         const std::string& message, const std::string& lease_expiry) override;
  Status renew_lease(int64_t id, const std::string& owner,
                     const std::string& lease_expiry) override;
  Status complete(int64_t id, const std::string& owner, const JobResult& result,
                  const std::string& now) override;
  Status fail(int64_t id, const std::string& owner, const std::string& problem_json,
              const std::string& message, const std::string& now) override;
  Result<JobRecord> dismiss(int64_t id, const std::string& now) override;
  Result<int> requeue_abandoned(const std::string& live_owner, const std::string& now,
                                int max_attempts = 0) override;
  Result<int> requeue_expired(const std::string& now, int max_attempts = 0) override;
  Result<int> release(const std::string& owner) override;
  Result<int> purge_finished(const std::string& finished_before, int limit) override;
  Result<std::string> summary(int64_t id) override;
  Result<std::vector<StoredChannel>> series(int64_t id) override;
  Result<std::string> frame(int64_t id, int index) override;
  Result<std::string> frame_slice(int64_t id, int index, int64_t offset_bytes,
                                  int64_t max_bytes) override;
  Result<int> frame_count(int64_t id) override;
  Result<StudyCreateOutcome> create_study(const NewStudy& study) override;
  Result<StudyRecord> get_study(int64_t id) override;
  Result<StudyListPage> list_studies(const StudyListQuery& query) override;
  Result<std::vector<StudyJobRow>> study_jobs(int64_t id) override;
  Result<std::vector<int64_t>> dismiss_study(int64_t id, const std::string& now) override;
  bool shared_by_servers() const override { return true; }

 private:
  PostgresJobStore(const std::string& url, const PostgresJobStoreOptions& options)
      : pool_(url, options.pool_size), chunk_bytes_(options.read_chunk_bytes) {}

  // requeue_*: running jobs matching `condition` (SQL over $1 = now, $4 = owner).
  Result<int> requeue_where(const std::string& condition, const std::string& owner,
                            const std::string& now, int max_attempts);
  // One bytea value (series channel data or frame svg) read in slices; `size_bytes`
  // from octet_length. The caller's transaction keeps one snapshot across slices.
  Result<std::string> read_sliced(PgConnection& c, const std::string& table,
                                  const std::string& column, const std::string& key_column,
                                  int64_t id, int64_t index, int64_t size_bytes);

  PgPool pool_;
  int chunk_bytes_;
};

}  // namespace icedem::storage
