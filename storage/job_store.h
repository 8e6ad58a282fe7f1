// JobStore: where jobs, their status and their results live. The interface every
// backend implements (SQLite: storage/sqlite_job_store.h; PostgreSQL:
// storage/postgres_job_store.h).
//
// The queue contract (docs/storage.md, "The queue and the lease protocol"):
// - create() stores an accepted job durably before it returns (an accepted job is
//   never lost), honouring an idempotency key.
// - claim() hands the oldest accepted job to one worker, atomically, with a lease
//   (owner + expiry). Execution is at least once: a job whose lease expired, or that
//   was left running by a dead process, goes back to the queue (requeue_abandoned at
//   start, requeue_expired while running).
// - complete() writes the results and the final status in one transaction, guarded by
//   the lease: a worker that lost its lease cannot overwrite anything, and no reader
//   ever sees half a result.
//
// Times are UTC ISO 8601 strings ("2026-12-13T06:02:33.123Z") made by the caller's
// Clock, so that tests control them. Thread safety: every method may be called from
// any thread concurrently.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"

namespace icedem::storage {

// Status values as in OGC API - Processes.
inline constexpr const char* kAccepted = "accepted";
inline constexpr const char* kRunning = "running";
inline constexpr const char* kSuccessful = "successful";
inline constexpr const char* kFailed = "failed";
inline constexpr const char* kDismissed = "dismissed";

struct JobRecord {
  int64_t id = 0;
  std::string status;                      // one of the k* values above
  double progress = 0.0;                   // 0..1
  std::string message;                     // last progress or error message
  std::string created, started, finished;  // "" when not yet
  std::string scenario_json;               // the resolved scenario
  std::string problem_json;  // for failed jobs: the problem+json of the failure ("" else)
  int attempts = 0;          // how many times a worker claimed it
  std::string lease_owner;   // while running
  std::string submitted_by;  // who submitted it (a token's name; "" without tokens)
  // What the job is, for people and filters: a name and tags (a JSON array of strings,
  // "[]" when none), and, for a study's job, the study and the index of its point in
  // the study's list of points (0 and -1 otherwise).
  std::string name;
  std::string tags_json = "[]";
  int64_t study_id = 0;
  int64_t study_point = -1;
};

struct NewJob {
  std::string scenario_json;    // resolved scenario
  std::string idempotency_key;  // "" = none
  std::string request_hash;     // hash of the request body (for the key's conflict check)
  std::string created;          // time stamp
  // Who submits it (a token's name, "" without tokens). Idempotency keys are scoped
  // by it: another submitter's key is another key.
  std::string submitted_by;
  // Admission, checked in the same transaction as the insert (so racing submissions
  // cannot overshoot): the job is refused when the queue already holds
  // `max_accepted` accepted jobs, or `submitted_by` already has `max_owner_active`
  // accepted + running jobs. 0 = no limit. A replayed key is never refused.
  int64_t max_accepted = 0;
  int64_t max_owner_active = 0;
  std::string name;              // "" = none
  std::string tags_json = "[]";  // a JSON array of strings
};

enum class Admission {
  kAdmitted,
  kQueueFull,      // max_accepted reached
  kQuotaExceeded,  // max_owner_active reached
};

struct CreateOutcome {
  JobRecord job;          // empty unless admitted
  bool replayed = false;  // the key was seen before with the same request: the old job
  Admission admission = Admission::kAdmitted;
  int64_t counted = 0;  // when refused: the count that reached the limit
};

// One stored series channel: name and values (stored as a binary array of doubles).
struct StoredChannel {
  std::string name;
  std::vector<double> values;
};

struct JobResult {
  std::string summary_json;
  std::vector<StoredChannel> series;
  std::vector<std::string> frames_svg;
};

struct ListQuery {
  std::string status;                       // "" = any
  int limit = 20;                           // 1..1000
  int64_t before_id = 0;                    // 0 = from the newest; otherwise only ids < before_id
  std::optional<std::string> submitted_by;  // nullopt = every submitter's jobs
  int64_t study_id = 0;                     // 0 = any; otherwise only that study's jobs
  std::string tag;                          // "" = any; otherwise only jobs with that tag
};

// ---- Studies: many jobs submitted as one (a sweep over points, seeds per point) ----

struct StudyRecord {
  int64_t id = 0;
  std::string name;
  std::string tags_json = "[]";
  std::string request_json;  // the study as resolved (base, points, seeds, exposure)
  std::string created;
  std::string submitted_by;
  int64_t jobs = 0;  // how many jobs it has (fixed at creation)
};

// One job of a new study: its resolved scenario and the index of its point.
struct NewStudyJob {
  std::string scenario_json;
  int64_t point = 0;
};

struct NewStudy {
  std::string name;
  std::string tags_json = "[]";
  std::string request_json;
  std::vector<NewStudyJob> jobs;  // >= 1, stored in this order (ids ascending)
  std::string idempotency_key;    // "" = none; scoped by submitted_by, apart from jobs' keys
  std::string request_hash;
  std::string created;
  std::string submitted_by;
  // Admission as for NewJob, counting every job of the study: refused when the queue
  // would then hold more than max_accepted accepted jobs, or the submitter more than
  // max_owner_active accepted + running ones. 0 = no limit.
  int64_t max_accepted = 0;
  int64_t max_owner_active = 0;
};

struct StudyCreateOutcome {
  StudyRecord study;
  bool replayed = false;
  Admission admission = Admission::kAdmitted;
  int64_t counted = 0;  // when refused: the count that would pass the limit
};

// A study's job as its status and results need it.
struct StudyJobRow {
  int64_t job_id = 0;
  int64_t point = 0;
  std::string status;
  double progress = 0.0;
  std::string started, finished;
};

struct StudyListQuery {
  int limit = 20;                           // 1..1000
  int64_t before_id = 0;                    // 0 = from the newest
  std::optional<std::string> submitted_by;  // nullopt = everyone's
};

struct StudyListPage {
  std::vector<StudyRecord> studies;  // newest first
  int64_t next_before_id = 0;
};

struct ListPage {
  std::vector<JobRecord> jobs;  // newest first
  int64_t next_before_id = 0;   // 0 when this is the last page
};

class JobStore {
 public:
  virtual ~JobStore() = default;

  // Stores a new accepted job, unless its admission limits refuse it (outcome
  // admission != kAdmitted, nothing stored). With a key this submitter already used:
  // the same request_hash gives the existing job back (replayed = true); another hash
  // is FailedPrecondition.
  virtual Result<CreateOutcome> create(const NewJob& job) = 0;
  virtual Result<JobRecord> get(int64_t id) = 0;  // NotFound when absent
  virtual Result<ListPage> list(const ListQuery& query) = 0;
  virtual Result<int64_t> count(const std::string& status) = 0;

  // Claims the oldest accepted job for `owner` until `lease_expiry` (a time stamp).
  // nullopt when the queue is empty.
  virtual Result<std::optional<JobRecord>> claim(const std::string& owner, const std::string& now,
                                                 const std::string& lease_expiry) = 0;
  // Progress of a running job, renewing the lease. FailedPrecondition when `owner` no
  // longer holds it (the job was dismissed or requeued).
  virtual Status update_progress(int64_t id, const std::string& owner, double progress,
                                 const std::string& message, const std::string& lease_expiry) = 0;
  // Renews the lease only (a heartbeat, for runs whose progress writes are far apart).
  // FailedPrecondition when `owner` no longer holds it.
  virtual Status renew_lease(int64_t id, const std::string& owner,
                             const std::string& lease_expiry) = 0;
  // Results and status "successful" in one transaction, if `owner` holds the lease.
  virtual Status complete(int64_t id, const std::string& owner, const JobResult& result,
                          const std::string& now) = 0;
  // Status "failed" with a problem+json body, if `owner` holds the lease.
  virtual Status fail(int64_t id, const std::string& owner, const std::string& problem_json,
                      const std::string& message, const std::string& now) = 0;
  // Cancels an accepted or running job ("dismissed"). Returns the job after the
  // change; a finished job is returned unchanged. NotFound when absent.
  virtual Result<JobRecord> dismiss(int64_t id, const std::string& now) = 0;

  // Jobs left running by a process that died (lease owner other than `live_owner`, or
  // lease expired before `now`) go back to "accepted". Returns how many.
  // Poison jobs: with max_attempts > 0, a job among them already claimed max_attempts
  // times is "failed" instead (finished = now, a problem+json with slug
  // "attempts-exhausted" and a message naming the attempts): a job that takes its
  // process down is not run for ever.
  virtual Result<int> requeue_abandoned(const std::string& live_owner, const std::string& now,
                                        int max_attempts = 0) = 0;
  // Running jobs whose lease expired before `now`, whoever holds it, go back to
  // "accepted": a worker that could not write its result (or stalled) within its
  // lease. Returns how many. max_attempts as for requeue_abandoned.
  virtual Result<int> requeue_expired(const std::string& now, int max_attempts = 0) = 0;
  // A graceful stop: every job running under `owner` goes back to "accepted" with its
  // claim not counted (attempts - 1), so a stop never brings a job nearer to
  // max_attempts. Returns how many.
  virtual Result<int> release(const std::string& owner) = 0;

  // Retention: deletes up to `limit` (1..10000) jobs that finished (successful, failed
  // or dismissed) before the time stamp `finished_before`, oldest first, with all their
  // results, in one transaction. Returns how many. Accepted and running jobs are never
  // deleted. A deleted job is NotFound afterwards; its id is never reused; its
  // idempotency key is free again.
  virtual Result<int> purge_finished(const std::string& finished_before, int limit) = 0;

  // Results. NotFound when the job has none (not finished, failed or dismissed).
  virtual Result<std::string> summary(int64_t id) = 0;
  virtual Result<std::vector<StoredChannel>> series(int64_t id) = 0;
  virtual Result<std::string> frame(int64_t id, int index) = 0;
  // Up to `max_bytes` (> 0) bytes of frame `index` from byte `offset_bytes` (>= 0): ""
  // at or past the end. Concatenated slices are bit for bit frame(): a route streams a
  // frame with them without holding it whole. NotFound as frame().
  virtual Result<std::string> frame_slice(int64_t id, int index, int64_t offset_bytes,
                                          int64_t max_bytes) = 0;
  virtual Result<int> frame_count(int64_t id) = 0;

  // Studies. create_study stores the study and all its jobs (accepted, name and tags of
  // the study, study_id and point set) in one transaction, with the idempotency and
  // admission rules of create(). A study's jobs are ordinary jobs: claimed, run,
  // requeued and purged like any other.
  virtual Result<StudyCreateOutcome> create_study(const NewStudy& study) = 0;
  virtual Result<StudyRecord> get_study(int64_t id) = 0;  // NotFound when absent
  virtual Result<StudyListPage> list_studies(const StudyListQuery& query) = 0;
  // The study's jobs, by point then id (jobs purged by retention are absent).
  virtual Result<std::vector<StudyJobRow>> study_jobs(int64_t id) = 0;
  // Dismisses every accepted or running job of the study in one transaction; returns
  // the ids of the jobs it dismissed (so that running ones can be stopped).
  // NotFound when the study is absent.
  virtual Result<std::vector<int64_t>> dismiss_study(int64_t id, const std::string& now) = 0;

  // True when several server processes may use this store at once (PostgreSQL), so
  // that a starting server must not requeue other owners' jobs (requeue_abandoned):
  // they are most likely another live server's. It requeues expired leases only.
  virtual bool shared_by_servers() const { return false; }
};

}  // namespace icedem::storage
