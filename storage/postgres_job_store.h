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

#include "core/status.h"
#include "storage/job_store.h"

namespace icedem::storage {

struct PostgresJobStoreOptions {
  // Connections per process: at most this many store calls run at once; more wait.
  int pool_size = 4;
  // Bytes read per statement from one series channel or frame.
  int read_chunk_bytes = 1 << 20;
  // What a statement may wait for a lock and run, and how long a session may sit idle
  // in a transaction, ms (0: no limit), set on every session the store opens (a URL
  // with its own `options` parameter replaces all three). A lock another session keeps
  // (a table locked by hand, rows a stuck server updated and never committed) or a
  // statement that runs away would otherwise hold the caller, and the request or worker
  // behind it, for as long as it lasts: past these the call fails with Unavailable
  // (SQLSTATE 55P03, 57014), and a session left idle in a transaction is closed by the
  // server, its locks released. The migration at Open is not held to the first two.
  int lock_timeout_ms = 5'000;
  int statement_timeout_ms = 60'000;
  int idle_in_transaction_timeout_ms = 60'000;
};

// The PostgreSQL backend: the store is a JobStore defined in postgres_job_store.cc,
// and it does what job_store.h says, as SqliteJobStore does (unlike it, its
// shared_by_servers() is true), so callers hold it as a JobStore.
class PostgresJobStore {
 public:
  PostgresJobStore() = delete;

  // The schema version this build writes (the number of migrations).
  static int schema_version();
  // True for a postgres:// or postgresql:// URL (what --store takes).
  static bool is_url(const std::string& s);

  // Connects to `url` and migrates its schema to schema_version(). Unavailable when
  // the database cannot be reached; FailedPrecondition when its schema is newer than
  // this build's. The URL (which may hold a password) appears in no message.
  static Result<std::unique_ptr<JobStore>> Open(const std::string& url,
                                                const PostgresJobStoreOptions& options = {});
};

}  // namespace icedem::storage
