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
#include <string>

#include "core/status.h"
#include "storage/job_store.h"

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

// The SQLite backend: the store is a JobStore defined in sqlite_job_store.cc, and it
// does what job_store.h says and no more, so callers hold it as a JobStore. Beyond
// that interface: update_progress() clamps `progress` to 0..1 (NaN is
// InvalidArgument); complete() sets progress 1 and `finished`; dismiss() sets
// `finished` and the message "dismissed"; a requeued or released job gets progress 0
// and a message "requeued: ...", keeping `started` (and `attempts`, for requeue_*).
// Series values come back bit for bit as stored (NaN payloads, infinities and -0.0).
class SqliteJobStore {
 public:
  SqliteJobStore() = delete;

  // The schema version this build writes (the number of migrations).
  static int schema_version();

  // Opens (creating when absent) the store at `path` and migrates it to
  // schema_version(). Unavailable when the file cannot be opened or migrated;
  // FailedPrecondition when its schema is newer than this build's, or when it is not
  // an SQLite database or is damaged (PRAGMA quick_check), the message naming the file.
  static Result<std::unique_ptr<JobStore>> Open(const std::string& path);
  static Result<std::unique_ptr<JobStore>> Open(const std::string& path,
                                                const SqliteJobStoreOptions& options);
};

}  // namespace icedem::storage
