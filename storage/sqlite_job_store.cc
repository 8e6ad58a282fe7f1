#include "storage/sqlite_job_store.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "storage/schemas.h"
#include "storage/sqlite_database.h"
#include "storage/store_common.h"

namespace icedem::storage {

namespace {

using common::job_name;
using common::kJobColumns;
using common::kStudyColumns;
using common::read_job;
using common::read_study;
using common::stored_tags;
using common::study_name;

// A failed SQLite call as a Status: environment trouble (busy, I/O, full disk, ...) is
// Unavailable and worth retrying; a violated constraint or a misused API is our bug.
Status sqlite_status(sqlite3* db, int rc, const std::string& what) {
  std::string msg = what + ": " + sqlite3_errmsg(db) + " (" + sqlite3_errstr(rc) + ")";
  switch (rc & 0xff) {
    case SQLITE_CONSTRAINT:
    case SQLITE_MISUSE:
    case SQLITE_RANGE:
    case SQLITE_ERROR:
    case SQLITE_MISMATCH:
      return Status::Internal(std::move(msg));
    case SQLITE_TOOBIG:
      return Status::InvalidArgument(std::move(msg));
    default:
      return Status::Unavailable(std::move(msg));
  }
}

// One prepared statement. Bound strings and blobs are not copied (SQLITE_STATIC): they
// must outlive the last step(), which every caller below guarantees by binding only
// parameters and locals of the calling function.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& sql) : db_(db) {
    rc_ = sqlite3_prepare_v2(db, sql.c_str(), static_cast<int>(sql.size() + 1), &stmt_, nullptr);
  }
  ~Stmt() { sqlite3_finalize(stmt_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& bind(int i, int64_t v) { return note(sqlite3_bind_int64(stmt_, i, v)); }
  Stmt& bind(int i, double v) { return note(sqlite3_bind_double(stmt_, i, v)); }
  Stmt& bind(int i, const std::string& v) {
    return note(sqlite3_bind_text64(stmt_, i, v.data(), v.size(), nullptr, SQLITE_UTF8));
  }
  // "" binds NULL (absent idempotency key, absent time stamp).
  Stmt& bind_or_null(int i, const std::string& v) {
    return v.empty() ? note(sqlite3_bind_null(stmt_, i)) : bind(i, v);
  }
  Stmt& bind_blob(int i, const std::vector<unsigned char>& v) {
    // A null pointer would bind NULL, not an empty blob.
    if (v.empty()) return note(sqlite3_bind_zeroblob(stmt_, i, 0));
    return note(sqlite3_bind_blob64(stmt_, i, v.data(), v.size(), nullptr));
  }

  // SQLITE_ROW, SQLITE_DONE, or the error of preparing, binding or stepping.
  int step() {
    if (rc_ != SQLITE_OK) return rc_;
    return sqlite3_step(stmt_);
  }
  // For reuse in a loop: keeps the statement, forgets the bindings.
  void reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  // Steps a statement that returns no rows.
  Status run(const std::string& what) {
    const int rc = step();
    if (rc != SQLITE_DONE) return sqlite_status(db_, rc, what);
    return Status::Ok();
  }

  int64_t int64(int col) const { return sqlite3_column_int64(stmt_, col); }
  bool is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  double real(int col) const { return sqlite3_column_double(stmt_, col); }
  std::string text(int col) const {  // "" for NULL
    const unsigned char* p = sqlite3_column_text(stmt_, col);
    if (!p) return {};
    return std::string(reinterpret_cast<const char*>(p),
                       static_cast<size_t>(sqlite3_column_bytes(stmt_, col)));
  }
  // The bytes of a blob column (nullptr when empty) and their number.
  std::pair<const unsigned char*, size_t> blob(int col) const {
    const void* p = sqlite3_column_blob(stmt_, col);
    const auto n = static_cast<size_t>(sqlite3_column_bytes(stmt_, col));
    return {static_cast<const unsigned char*>(p), n};
  }

 private:
  Stmt& note(int rc) {
    if (rc_ == SQLITE_OK) rc_ = rc;
    return *this;
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  int rc_ = SQLITE_OK;
};

// BEGIN IMMEDIATE ... COMMIT; rolls back when destroyed before commit(). IMMEDIATE
// takes the write lock up front, so a transaction that reads and then writes waits
// for other writers (busy_timeout) instead of failing with SQLITE_BUSY half way.
class WriteTxn {
 public:
  explicit WriteTxn(sqlite3* db) : db_(db) {}
  ~WriteTxn() {
    // Some errors (I/O, full disk, ...) already rolled the transaction back.
    if (active_ && !sqlite3_get_autocommit(db_)) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    }
  }
  WriteTxn(const WriteTxn&) = delete;
  WriteTxn& operator=(const WriteTxn&) = delete;

  Status begin() {
    const int rc = sqlite3_exec(db_, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr);
    if (rc != SQLITE_OK) return sqlite_status(db_, rc, "cannot start a write transaction");
    active_ = true;
    return Status::Ok();
  }
  Status commit() {
    const int rc = sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
    if (rc != SQLITE_OK) return sqlite_status(db_, rc, "cannot commit");
    active_ = false;
    return Status::Ok();
  }

 private:
  sqlite3* db_;
  bool active_ = false;
};

// Dismisses the accepted and running jobs `which` names (SQL over ?2 = id) at `now`:
// finished then, the message "dismissed", no lease.
Status dismiss_where(sqlite3* db, const std::string& which, int64_t id, const std::string& now,
                     const std::string& what) {
  Stmt s(db,
         "UPDATE jobs SET status = 'dismissed', finished = ?1, message = 'dismissed', "
         "lease_owner = NULL, lease_expiry = NULL WHERE (" +
             which + ") AND status IN ('accepted', 'running')");
  s.bind_or_null(1, now).bind(2, id);
  return s.run(what);
}

// Every row of `s`, read by `read`.
template <typename Record>
Result<std::vector<Record>> read_rows(sqlite3* db, Stmt& s, Record (*read)(const Stmt&),
                                      const std::string& what) {
  std::vector<Record> rows;
  int rc;
  while ((rc = s.step()) == SQLITE_ROW) rows.push_back(read(s));
  if (rc != SQLITE_DONE) return sqlite_status(db, rc, what);
  return rows;
}

// The row of `table` (jobs or studies) with this id, read by `read`; nullopt when there
// is none. `name` names the row in the error message.
template <typename Record>
Result<std::optional<Record>> load_by_id(sqlite3* db, const std::string& table,
                                         const std::string& columns, int64_t id,
                                         Record (*read)(const Stmt&), const std::string& name) {
  Stmt s(db, "SELECT " + columns + " FROM " + table + " WHERE id = ?1");
  s.bind(1, id);
  const int rc = s.step();
  if (rc == SQLITE_ROW) return std::optional<Record>(read(s));
  if (rc == SQLITE_DONE) return std::optional<Record>();
  return sqlite_status(db, rc, "cannot read " + name);
}

Result<std::optional<JobRecord>> load_job(sqlite3* db, int64_t id) {
  return load_by_id(db, "jobs", kJobColumns, id, read_job<Stmt>, job_name(id));
}

Result<std::optional<StudyRecord>> load_study(sqlite3* db, int64_t id) {
  return load_by_id(db, "studies", kStudyColumns, id, read_study<Stmt>, study_name(id));
}

// The row an idempotency key names in `table` (jobs or studies) for this submitter:
// its id (0 when the key is new or empty); FailedPrecondition when the key was used
// with another request. The caller holds the write transaction.
Result<int64_t> find_idempotent(sqlite3* db, const char* table, const std::string& submitted_by,
                                const std::string& key, const std::string& hash,
                                std::string (*name)(int64_t)) {
  if (key.empty()) return int64_t{0};
  const std::string sql = std::string("SELECT id, request_hash FROM ") + table +
                          " WHERE submitted_by = ?1 AND idempotency_key = ?2";
  Stmt s(db, sql);
  s.bind(1, submitted_by).bind(2, key);
  const int rc = s.step();
  if (rc == SQLITE_DONE) return int64_t{0};
  if (rc != SQLITE_ROW) return sqlite_status(db, rc, "cannot look up the idempotency key");
  const int64_t id = s.int64(0);
  if (s.text(1) != hash) return common::idempotency_conflict(key, name(id));
  return id;
}

// Admission of `adding` new accepted jobs for `submitted_by`: kQueueFull when the
// queue's accepted count plus them passes max_accepted, kQuotaExceeded when the
// submitter's accepted + running count plus them passes max_owner_active (0 = no
// limit); *counted is the count found. The caller holds the write transaction, so
// racing submissions see one state.
Result<Admission> admit(sqlite3* db, const std::string& submitted_by, int64_t adding,
                        int64_t max_accepted, int64_t max_owner_active, int64_t* counted) {
  auto count_where = [&](const char* sql, bool by_owner) -> Result<int64_t> {
    Stmt s(db, sql);
    if (by_owner) s.bind(1, submitted_by);
    const int rc = s.step();
    if (rc != SQLITE_ROW) return sqlite_status(db, rc, "cannot count the queue");
    return s.int64(0);
  };
  int64_t accepted = 0, owner_active = 0;
  if (max_accepted > 0) {
    Result<int64_t> n = count_where("SELECT count(*) FROM jobs WHERE status = 'accepted'", false);
    if (!n.ok()) return n.status();
    accepted = *n;
  }
  if (max_owner_active > 0) {
    Result<int64_t> n = count_where(
        "SELECT count(*) FROM jobs WHERE submitted_by = ?1 AND status IN ('accepted', 'running')",
        true);
    if (!n.ok()) return n.status();
    owner_active = *n;
  }
  return common::admission_for(accepted, owner_active, adding, max_accepted, max_owner_active,
                               counted);
}

// Takes the advisory lock of SqliteJobStoreOptions::exclusive and writes this process's
// pid into the lock file (for the error message of the next one). Returns its fd.
Result<int> lock_store_file(const std::string& path) {
  const std::string lock_path = path + ".lock";
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    return Status::Unavailable("cannot open the lock file " + lock_path + ": " +
                               std::strerror(errno));
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    char pid[32] = {};
    const ssize_t n = ::pread(fd, pid, sizeof pid - 1, 0);
    ::close(fd);
    if (error != EWOULDBLOCK) {
      return Status::Unavailable("cannot lock " + lock_path + ": " + std::strerror(error));
    }
    std::string holder(pid, n > 0 ? static_cast<size_t>(n) : 0);
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    return Status::FailedPrecondition(
        "the job store " + path + " is in use by another process" +
        (holder.empty() ? std::string() : " (pid " + holder + ")") +
        "; one server per store file (stop it, or give this one another --db)");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 ||
      ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // The lock is held all the same; only the next process's message loses the pid.
  }
  return fd;
}

// The JobStore on one SQLite file (storage/sqlite_job_store.h). One connection, shared
// and guarded by mutex_, which every member takes first: it also serialises the
// multi-statement transactions.
class SqliteStore final : public common::RequeueingJobStore {
 public:
  SqliteStore(std::unique_ptr<SqliteDatabase> db, int lock_fd)
      : db_(std::move(db)), lock_fd_(lock_fd) {}
  SqliteStore(const SqliteStore&) = delete;
  SqliteStore& operator=(const SqliteStore&) = delete;

  ~SqliteStore() override {
    db_.reset();  // close the database before letting the next process in
    if (lock_fd_ >= 0) ::close(lock_fd_);
  }

  // ---- JobStore ----

  Result<CreateOutcome> create(const NewJob& job) override {
    // Bound without a copy (SQLITE_STATIC): it must outlive the statement.
    const std::string& tags = stored_tags(job.tags_json);
    return submit(
        job, "jobs", job_name,
        [&](sqlite3* db) -> Result<std::optional<JobRecord>> {
          Stmt s(db,
                 "INSERT INTO jobs (status, created, scenario_json, idempotency_key, request_hash, "
                 "submitted_by, name, tags_json) VALUES ('accepted', ?1, ?2, ?3, ?4, ?5, ?6, ?7)");
          s.bind(1, job.created).bind(2, job.scenario_json).bind_or_null(3, job.idempotency_key);
          s.bind(4, job.request_hash).bind(5, job.submitted_by).bind(6, job.name);
          s.bind(7, tags);
          if (Status st = s.run("cannot store the job"); !st.ok()) return st;
          return load_job(db, sqlite3_last_insert_rowid(db));
        },
        load_job, &CreateOutcome::job);
  }

  Result<JobRecord> get(int64_t id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    return common::found(load_locked(id), job_name(id));
  }

  Result<ListPage> list(const ListQuery& query) override {
    if (Status st = common::check_list_query(query); !st.ok()) return st;
    // The statement is put together from fixed fragments (values are bound), so that
    // each combination can use its index: the primary key for all jobs, (status, id)
    // for one status, (submitted_by, id) for one submitter's.
    const bool by_status = !query.status.empty();
    const bool cursor = query.before_id > 0;
    const bool by_submitter = query.submitted_by.has_value();
    const bool by_study = query.study_id > 0;
    const bool by_tag = !query.tag.empty();
    std::string sql = "SELECT " + kJobColumns + " FROM jobs WHERE 1";
    if (by_status) sql += " AND status = ?1";
    if (cursor) sql += " AND id < ?2";
    if (by_submitter) sql += " AND submitted_by = ?4";
    if (by_study) sql += " AND study_id = ?5";
    // Tags are few per job: a scan of each candidate's array (SQLite's JSON functions).
    if (by_tag) sql += " AND EXISTS (SELECT 1 FROM json_each(jobs.tags_json) WHERE value = ?6)";
    sql += " ORDER BY id DESC LIMIT ?3";

    std::lock_guard<std::mutex> lock(mutex_);
    sqlite3* db = db_->handle();
    Stmt s(db, sql);
    if (by_status) s.bind(1, query.status);
    if (cursor) s.bind(2, query.before_id);
    if (by_submitter) s.bind(4, *query.submitted_by);
    if (by_study) s.bind(5, query.study_id);
    if (by_tag) s.bind(6, query.tag);
    s.bind(3, static_cast<int64_t>(query.limit) + 1);  // one more: is there a next page?
    Result<std::vector<JobRecord>> rows = read_rows(db, s, read_job<Stmt>, "cannot list jobs");
    if (!rows.ok()) return rows.status();
    return common::make_page(std::move(*rows), query.limit, &ListPage::jobs);
  }

  Result<int64_t> count(const std::string& status) override {
    if (Status st = common::check_count_status(status); !st.ok()) return st;
    std::lock_guard<std::mutex> lock(mutex_);
    sqlite3* db = db_->handle();
    Stmt s(db, status.empty() ? "SELECT count(*) FROM jobs"
                              : "SELECT count(*) FROM jobs WHERE status = ?1");
    if (!status.empty()) s.bind(1, status);
    const int rc = s.step();
    if (rc != SQLITE_ROW) return sqlite_status(db, rc, "cannot count jobs");
    return s.int64(0);
  }

  Result<std::optional<JobRecord>> claim(const std::string& owner, const std::string& now,
                                         const std::string& lease_expiry) override {
    if (owner.empty()) return Status::InvalidArgument("the lease owner must not be empty");
    if (lease_expiry.empty()) return Status::InvalidArgument("the lease expiry must not be empty");
    return in_write_txn([&](sqlite3* db) -> Result<std::optional<JobRecord>> {
      // One statement picks the oldest accepted job and leases it.
      Stmt s(db,
             "UPDATE jobs SET status = 'running', started = coalesce(started, ?1), "
             "attempts = attempts + 1, lease_owner = ?2, lease_expiry = ?3 "
             "WHERE id = (SELECT id FROM jobs WHERE status = 'accepted' ORDER BY id LIMIT 1) "
             "RETURNING " +
                 kJobColumns);
      s.bind_or_null(1, now).bind(2, owner).bind(3, lease_expiry);
      std::optional<JobRecord> claimed;
      int rc = s.step();
      if (rc == SQLITE_ROW) {
        claimed = read_job(s);
        rc = s.step();
      }
      if (rc != SQLITE_DONE) return sqlite_status(db, rc, "cannot claim a job");
      return claimed;
    });
  }

  Status update_progress(int64_t id, const std::string& owner, double progress,
                         const std::string& message, const std::string& lease_expiry) override {
    if (std::isnan(progress)) return Status::InvalidArgument("progress is NaN");
    if (lease_expiry.empty()) return Status::InvalidArgument("the lease expiry must not be empty");
    progress = std::clamp(progress, 0.0, 1.0);
    return guarded_write(
        id, owner,
        "UPDATE jobs SET progress = ?1, message = ?2, lease_expiry = ?3 "
        "WHERE id = ?4 AND status = 'running' AND lease_owner = ?5",
        [&](Stmt& s) {
          s.bind(1, progress).bind(2, message).bind(3, lease_expiry).bind(4, id).bind(5, owner);
        },
        "cannot update the progress of " + job_name(id));
  }

  Status renew_lease(int64_t id, const std::string& owner,
                     const std::string& lease_expiry) override {
    if (lease_expiry.empty()) return Status::InvalidArgument("the lease expiry must not be empty");
    return guarded_write(
        id, owner,
        "UPDATE jobs SET lease_expiry = ?1 WHERE id = ?2 AND status = 'running' AND lease_owner = "
        "?3",
        [&](Stmt& s) { s.bind(1, lease_expiry).bind(2, id).bind(3, owner); },
        "cannot renew the lease of " + job_name(id));
  }

  Status complete(int64_t id, const std::string& owner, const JobResult& result,
                  const std::string& now) override {
    return in_write_txn([&](sqlite3* db) {
      if (Status st = guarded_update(
              db, id, owner,
              "UPDATE jobs SET status = 'successful', progress = 1, finished = ?1, "
              "lease_owner = NULL, lease_expiry = NULL "
              "WHERE id = ?2 AND status = 'running' AND lease_owner = ?3",
              [&](Stmt& s) { s.bind_or_null(1, now).bind(2, id).bind(3, owner); },
              "cannot complete " + job_name(id));
          !st.ok()) {
        return st;
      }
      // A failure from here on rolls back the status too.
      return write_results_locked(id, result);
    });
  }

  Status fail(int64_t id, const std::string& owner, const std::string& problem_json,
              const std::string& message, const std::string& now) override {
    return guarded_write(
        id, owner,
        "UPDATE jobs SET status = 'failed', problem_json = ?1, message = ?2, finished = ?3, "
        "lease_owner = NULL, lease_expiry = NULL "
        "WHERE id = ?4 AND status = 'running' AND lease_owner = ?5",
        [&](Stmt& s) {
          s.bind_or_null(1, problem_json).bind(2, message).bind_or_null(3, now).bind(4, id);
          s.bind(5, owner);
        },
        "cannot mark " + job_name(id) + " failed");
  }

  Result<JobRecord> dismiss(int64_t id, const std::string& now) override {
    return in_write_txn([&](sqlite3* db) -> Result<JobRecord> {
      if (Status st = dismiss_where(db, "id = ?2", id, now, "cannot dismiss " + job_name(id));
          !st.ok()) {
        return st;
      }
      return common::found(load_locked(id), job_name(id));
    });
  }

  Result<int> release(const std::string& owner) override {
    if (owner.empty()) return Status::InvalidArgument("the lease owner must not be empty");
    return changes(
        "UPDATE jobs SET status = 'accepted', progress = 0, "
        "message = 'requeued: the service stopped', attempts = max(attempts - 1, 0), "
        "lease_owner = NULL, lease_expiry = NULL "
        "WHERE status = 'running' AND lease_owner = ?1",
        [&](Stmt& s) { s.bind(1, owner); }, "cannot release the jobs of '" + owner + "'");
  }

  Result<int> purge_finished(const std::string& finished_before, int limit) override {
    if (Status st = common::check_purge(finished_before, limit); !st.ok()) return st;
    // The results go with the job (ON DELETE CASCADE). Bounded per call so that one
    // purge never holds the write lock for long.
    return changes(
        // INDEXED BY: the planner would rather use the status index, then sort every
        // finished job for each batch; with the partial index the rows come in order.
        "DELETE FROM jobs WHERE id IN (SELECT id FROM jobs INDEXED BY jobs_finished "
        "WHERE status IN ('successful', 'failed', 'dismissed') AND finished < ?1 "
        "ORDER BY finished LIMIT ?2)",
        [&](Stmt& s) { s.bind(1, finished_before).bind(2, static_cast<int64_t>(limit)); },
        "cannot purge finished jobs");
  }

  Result<std::string> summary(int64_t id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    sqlite3* db = db_->handle();
    Stmt s(db, "SELECT summary_json FROM job_summaries WHERE job_id = ?1");
    s.bind(1, id);
    const int rc = s.step();
    if (rc == SQLITE_ROW) return s.text(0);
    if (rc != SQLITE_DONE)
      return sqlite_status(db, rc, "cannot read the summary of " + job_name(id));
    // No summary: say why (results go only with their job, so this cannot turn OK).
    if (Status st = require_result_locked(id); !st.ok()) return st;
    return Status::Internal("the summary of " + job_name(id) + " vanished");
  }

  Result<std::vector<StoredChannel>> series(int64_t id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (Status st = require_result_locked(id); !st.ok()) return st;
    sqlite3* db = db_->handle();
    Stmt s(db, "SELECT name, data FROM job_series WHERE job_id = ?1 ORDER BY channel_index");
    s.bind(1, id);
    std::vector<StoredChannel> out;
    int rc;
    while ((rc = s.step()) == SQLITE_ROW) {
      StoredChannel c;
      c.name = s.text(0);
      const auto [bytes, n] = s.blob(1);
      if (n % 8 != 0) {
        return Status::Internal("series channel '" + c.name + "' of " + job_name(id) + " has " +
                                std::to_string(n) + " bytes, not a whole number of doubles");
      }
      c.values = common::decode_doubles(bytes, n);
      out.push_back(std::move(c));
    }
    if (rc != SQLITE_DONE)
      return sqlite_status(db, rc, "cannot read the series of " + job_name(id));
    return out;
  }

  Result<std::string> frame(int64_t id, int index) override {
    std::lock_guard<std::mutex> lock(mutex_);
    sqlite3* db = db_->handle();
    {
      Stmt s(db, "SELECT svg FROM job_frames WHERE job_id = ?1 AND frame_index = ?2");
      s.bind(1, id).bind(2, static_cast<int64_t>(index));
      const int rc = s.step();
      if (rc == SQLITE_ROW) return s.text(0);
      if (rc != SQLITE_DONE) {
        return sqlite_status(db, rc,
                             "cannot read frame " + std::to_string(index) + " of " + job_name(id));
      }
    }
    if (Status st = require_result_locked(id); !st.ok()) return st;
    return Status::NotFound(job_name(id) + " has no frame " + std::to_string(index));
  }

  Result<std::string> frame_slice(int64_t id, int index, int64_t offset_bytes,
                                  int64_t max_bytes) override {
    if (offset_bytes < 0 || max_bytes <= 0) {
      return Status::InvalidArgument("a frame slice needs offset_bytes >= 0 and max_bytes > 0");
    }
    std::lock_guard<std::mutex> lock(mutex_);
    sqlite3* db = db_->handle();
    const std::string what = "cannot read frame " + std::to_string(index) + " of " + job_name(id);
    int64_t rowid = 0;
    {
      Stmt s(db, "SELECT rowid FROM job_frames WHERE job_id = ?1 AND frame_index = ?2");
      s.bind(1, id).bind(2, static_cast<int64_t>(index));
      const int rc = s.step();
      if (rc != SQLITE_ROW && rc != SQLITE_DONE) return sqlite_status(db, rc, what);
      rowid = rc == SQLITE_ROW ? s.int64(0) : 0;
    }
    if (rowid != 0) {
      // Incremental blob I/O reads only the pages of the slice (the svg is TEXT; the
      // handle reads its bytes as stored). substr() would load the whole value for
      // every slice, quadratic in the frame's size.
      sqlite3_blob* blob = nullptr;
      int rc = sqlite3_blob_open(db, "main", "job_frames", "svg", rowid, 0, &blob);
      if (rc != SQLITE_OK) {
        sqlite3_blob_close(blob);
        return sqlite_status(db, rc, what);
      }
      const int64_t size_bytes = sqlite3_blob_bytes(blob);
      std::string out;
      if (offset_bytes < size_bytes) {
        out.resize(static_cast<size_t>(std::min(max_bytes, size_bytes - offset_bytes)));
        rc = sqlite3_blob_read(blob, out.data(), static_cast<int>(out.size()),
                               static_cast<int>(offset_bytes));
      }
      sqlite3_blob_close(blob);
      if (rc != SQLITE_OK) return sqlite_status(db, rc, what);
      return out;
    }
    if (Status st = require_result_locked(id); !st.ok()) return st;
    return Status::NotFound(job_name(id) + " has no frame " + std::to_string(index));
  }

  Result<int> frame_count(int64_t id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (Status st = require_result_locked(id); !st.ok()) return st;
    sqlite3* db = db_->handle();
    Stmt s(db, "SELECT count(*) FROM job_frames WHERE job_id = ?1");
    s.bind(1, id);
    const int rc = s.step();
    if (rc != SQLITE_ROW)
      return sqlite_status(db, rc, "cannot count the frames of " + job_name(id));
    return static_cast<int>(s.int64(0));
  }

  // ---- Studies ----

  Result<StudyCreateOutcome> create_study(const NewStudy& study) override {
    const std::string& tags = stored_tags(study.tags_json);
    // A study is stored whole or not at all: one transaction for it and every job.
    return submit(
        study, "studies", study_name,
        [&](sqlite3* db) -> Result<std::optional<StudyRecord>> {
          int64_t id = 0;
          {
            Stmt s(db,
                   "INSERT INTO studies (name, tags_json, request_json, created, submitted_by, "
                   "idempotency_key, request_hash, jobs) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
            s.bind(1, study.name).bind(2, tags).bind(3, study.request_json).bind(4, study.created);
            s.bind(5, study.submitted_by).bind_or_null(6, study.idempotency_key);
            s.bind(7, study.request_hash).bind(8, common::jobs_added(study));
            if (Status st = s.run("cannot store the study"); !st.ok()) return st;
            id = sqlite3_last_insert_rowid(db);
          }
          Stmt s(db,
                 "INSERT INTO jobs (status, created, scenario_json, submitted_by, name, tags_json, "
                 "study_id, study_point) VALUES ('accepted', ?1, ?2, ?3, ?4, ?5, ?6, ?7)");
          for (const NewStudyJob& job : study.jobs) {
            s.bind(1, study.created).bind(2, job.scenario_json).bind(3, study.submitted_by);
            s.bind(4, study.name).bind(5, tags).bind(6, id).bind(7, job.point);
            if (Status st = s.run("cannot store a job of the study"); !st.ok()) return st;
            s.reset();
          }
          return load_study(db, id);
        },
        load_study, &StudyCreateOutcome::study);
  }

  Result<StudyRecord> get_study(int64_t id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    return common::found(load_study(db_->handle(), id), study_name(id));
  }

  Result<StudyListPage> list_studies(const StudyListQuery& query) override {
    if (Status st = common::check_study_list_query(query); !st.ok()) return st;
    std::string sql = "SELECT " + kStudyColumns + " FROM studies WHERE 1";
    if (query.before_id > 0) sql += " AND id < ?2";
    if (query.submitted_by) sql += " AND submitted_by = ?3";
    sql += " ORDER BY id DESC LIMIT ?1";
    std::lock_guard<std::mutex> lock(mutex_);
    sqlite3* db = db_->handle();
    Stmt s(db, sql);
    s.bind(1, static_cast<int64_t>(query.limit) + 1);
    if (query.before_id > 0) s.bind(2, query.before_id);
    if (query.submitted_by) s.bind(3, *query.submitted_by);
    Result<std::vector<StudyRecord>> rows =
        read_rows(db, s, read_study<Stmt>, "cannot list studies");
    if (!rows.ok()) return rows.status();
    return common::make_page(std::move(*rows), query.limit, &StudyListPage::studies);
  }

  Result<std::vector<StudyJobRow>> study_jobs(int64_t id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    sqlite3* db = db_->handle();
    Stmt s(db, "SELECT " + common::kStudyJobColumns +
                   " FROM jobs WHERE study_id = ?1 ORDER BY study_point, id");
    s.bind(1, id);
    return read_rows(db, s, common::read_study_job<Stmt>,
                     "cannot list the jobs of " + study_name(id));
  }

  Result<std::vector<int64_t>> dismiss_study(int64_t id, const std::string& now) override {
    return in_write_txn([&](sqlite3* db) -> Result<std::vector<int64_t>> {
      {
        Stmt s(db, "SELECT 1 FROM studies WHERE id = ?1");
        s.bind(1, id);
        const int rc = s.step();
        if (rc == SQLITE_DONE) return Status::NotFound(study_name(id) + " not found");
        if (rc != SQLITE_ROW) return sqlite_status(db, rc, "cannot read " + study_name(id));
      }
      std::vector<int64_t> ids;
      {
        Stmt s(db,
               "SELECT id FROM jobs WHERE study_id = ?1 AND status IN ('accepted', 'running') "
               "ORDER BY id");
        s.bind(1, id);
        int rc;
        while ((rc = s.step()) == SQLITE_ROW) ids.push_back(s.int64(0));
        if (rc != SQLITE_DONE)
          return sqlite_status(db, rc, "cannot list the jobs of " + study_name(id));
      }
      if (Status st = dismiss_where(db, "study_id = ?2", id, now,
                                    "cannot dismiss the jobs of " + study_name(id));
          !st.ok()) {
        return st;
      }
      return ids;
    });
  }

 private:
  // Runs `body(db)` in one write transaction under mutex_ and commits when it returns
  // OK; an error rolls back all it wrote. BEGIN IMMEDIATE takes the write lock up
  // front: what the body reads stays so until the commit, whoever else writes, from
  // this process or another.
  template <typename Body>
  auto in_write_txn(Body body) -> decltype(body(nullptr)) {
    std::lock_guard<std::mutex> lock(mutex_);
    sqlite3* db = db_->handle();
    WriteTxn txn(db);
    if (Status st = txn.begin(); !st.ok()) return st;
    auto result = body(db);
    if (!result.ok()) return result;
    if (Status st = txn.commit(); !st.ok()) return st;
    return result;
  }

  // One statement in its own write transaction: how many rows it changed (`bind` binds
  // its parameters).
  template <typename Bind>
  Result<int> changes(const std::string& sql, Bind bind, const std::string& what) {
    return in_write_txn([&](sqlite3* db) -> Result<int> {
      Stmt s(db, sql);
      bind(s);
      if (Status st = s.run(what); !st.ok()) return st;
      return sqlite3_changes(db);
    });
  }

  // create() and create_study(): common::submit in one write transaction, over the
  // rows of `table`, admitting its jobs_added(); `insert(db)` stores a new submission and
  // gives the row stored.
  template <typename Submission, typename Insert, typename Record, typename Outcome>
  Result<Outcome> submit(const Submission& sub, const char* table, std::string (*name)(int64_t),
                         Insert insert, Result<std::optional<Record>> (*load)(sqlite3*, int64_t),
                         Record Outcome::*record) {
    if (Status st = common::check_submission(sub); !st.ok()) return st;
    const int64_t adding = common::jobs_added(sub);
    return in_write_txn([&](sqlite3* db) {
      return common::submit(
          sub,
          [&] {
            return find_idempotent(db, table, sub.submitted_by, sub.idempotency_key,
                                   sub.request_hash, name);
          },
          [&](int64_t* counted) {
            return admit(db, sub.submitted_by, adding, sub.max_accepted, sub.max_owner_active,
                         counted);
          },
          [&] { return insert(db); }, [&](int64_t id) { return load(db, id); }, record, name);
    });
  }

  // ---- helpers (mutex_ held) ----

  // An UPDATE of job `id` guarded by `owner`'s lease, in the caller's transaction: OK
  // when it changed the row, otherwise why the lease is gone.
  template <typename Bind>
  Status guarded_update(sqlite3* db, int64_t id, const std::string& owner, const std::string& sql,
                        Bind bind, const std::string& what) {
    Stmt s(db, sql);
    bind(s);
    if (Status st = s.run(what); !st.ok()) return st;
    if (sqlite3_changes(db) == 0) return lease_lost_locked(id, owner);
    return Status::Ok();
  }

  // guarded_update() in its own write transaction (mutex_ not held).
  template <typename Bind>
  Status guarded_write(int64_t id, const std::string& owner, const std::string& sql, Bind bind,
                       const std::string& what) {
    return in_write_txn(
        [&](sqlite3* db) { return guarded_update(db, id, owner, sql, bind, what); });
  }

  Result<std::optional<JobRecord>> load_locked(int64_t id) { return load_job(db_->handle(), id); }

  Status lease_lost_locked(int64_t id, const std::string& owner) {
    Result<std::optional<JobRecord>> job = load_locked(id);
    if (!job.ok()) return job.status();
    return common::lease_lost(id, owner, *job);
  }

  // OK when the job has results; NotFound (unknown job, or no result) otherwise.
  Status require_result_locked(int64_t id) {
    sqlite3* db = db_->handle();
    Stmt s(db, "SELECT 1 FROM job_summaries WHERE job_id = ?1");
    s.bind(1, id);
    const int rc = s.step();
    if (rc == SQLITE_ROW) return Status::Ok();
    if (rc != SQLITE_DONE)
      return sqlite_status(db, rc, "cannot read the result of " + job_name(id));
    Result<std::optional<JobRecord>> job = load_locked(id);
    if (!job.ok()) return job.status();
    return common::no_result(id, *job);
  }

  Status write_results_locked(int64_t id, const JobResult& result) {
    sqlite3* db = db_->handle();
    {
      Stmt s(db, "INSERT INTO job_summaries (job_id, summary_json) VALUES (?1, ?2)");
      s.bind(1, id).bind(2, result.summary_json);
      if (Status st = s.run("cannot store the summary of " + job_name(id)); !st.ok()) return st;
    }
    {
      Stmt s(db,
             "INSERT INTO job_series (job_id, channel_index, name, data) VALUES (?1, ?2, ?3, ?4)");
      for (size_t c = 0; c < result.series.size(); ++c) {
        const std::vector<unsigned char> data = common::encode_doubles(result.series[c].values);
        s.bind(1, id)
            .bind(2, static_cast<int64_t>(c))
            .bind(3, result.series[c].name)
            .bind_blob(4, data);
        if (Status st = s.run("cannot store series channel '" + result.series[c].name + "' of " +
                              job_name(id));
            !st.ok()) {
          return st;
        }
        s.reset();
      }
    }
    {
      Stmt s(db, "INSERT INTO job_frames (job_id, frame_index, svg) VALUES (?1, ?2, ?3)");
      for (size_t k = 0; k < result.frames_svg.size(); ++k) {
        s.bind(1, id).bind(2, static_cast<int64_t>(k)).bind(3, result.frames_svg[k]);
        if (Status st = s.run("cannot store frame " + std::to_string(k) + " of " + job_name(id));
            !st.ok()) {
          return st;
        }
        s.reset();
      }
    }
    return Status::Ok();
  }

  Result<int> requeue(const std::string* live_owner, const std::string& now,
                      int max_attempts) override {
    // Bound without a copy (SQLITE_STATIC): ?1 the live owner, ?2 now.
    const std::string owner = live_owner ? *live_owner : std::string();
    const std::string where =
        std::string("WHERE status = 'running' AND (") +
        (live_owner ? "lease_owner IS NOT ?1 OR lease_expiry < ?2" : "lease_expiry < ?2") + ")";
    return in_write_txn([&](sqlite3* db) -> Result<int> {
      if (max_attempts > 0) {
        // Poison jobs first, in the same transaction: each claim counted one attempt, and
        // a job whose every claim ended with its process is not handed out again. The
        // problem+json is built here from our own words and a number (no client text).
        const std::string sql =
            "UPDATE jobs SET status = 'failed', finished = ?2, progress = 0, "
            "message = printf(?4, attempts), "
            "problem_json = json_object('type', '/problems/attempts-exhausted', "
            "'title', 'The job was started too many times', 'status', 500, "
            "'detail', printf(?4, attempts)), "
            "lease_owner = NULL, lease_expiry = NULL " +
            where + " AND attempts >= ?3";
        Stmt s(db, sql);
        const std::string format = common::kAttemptsExhaustedFormat;  // bound without a copy
        s.bind(1, owner).bind(2, now).bind(3, static_cast<int64_t>(max_attempts)).bind(4, format);
        if (Status st = s.run("cannot fail exhausted jobs"); !st.ok()) return st;
      }
      // Time stamps are fixed-width UTC ISO 8601 ("...T06:02:33.123Z"): text order is
      // time order.
      Stmt s(db,
             "UPDATE jobs SET status = 'accepted', progress = 0, "
             "message = 'requeued: the previous worker''s lease ended', "
             "lease_owner = NULL, lease_expiry = NULL " +
                 where);
      s.bind(1, owner).bind(2, now);
      if (Status st = s.run("cannot requeue abandoned jobs"); !st.ok()) return st;
      return sqlite3_changes(db);
    });
  }

  std::mutex mutex_;
  std::unique_ptr<SqliteDatabase> db_;
  int lock_fd_ = -1;  // the exclusive lock's file descriptor, or -1
};

}  // namespace

int SqliteJobStore::schema_version() {
  return static_cast<int>(sqlite_migrations().size());
}

Result<std::unique_ptr<JobStore>> SqliteJobStore::Open(const std::string& path) {
  return Open(path, SqliteJobStoreOptions{});
}

Result<std::unique_ptr<JobStore>> SqliteJobStore::Open(const std::string& path,
                                                       const SqliteJobStoreOptions& options) {
  if (options.busy_timeout_ms < 0) {
    return Status::InvalidArgument("busy_timeout_ms must not be negative");
  }
  int lock_fd = -1;
  if (options.exclusive && path != ":memory:") {
    Result<int> locked = lock_store_file(path);
    if (!locked.ok()) return locked.status();
    lock_fd = *locked;
  }
  const auto release = [&] {
    if (lock_fd >= 0) ::close(lock_fd);
  };
  // Every job call reads the jobs table (and its indexes): those are checked at open,
  // in tens of milliseconds. The results tables, the bulk of a store (series, frames),
  // are not: a check of the whole file costs seconds per GB (docs/storage.md).
  Result<std::unique_ptr<SqliteDatabase>> db =
      SqliteDatabase::Open(path, sqlite_migrations(), {"jobs"});
  if (!db.ok()) {
    release();
    return db.status();
  }
  if (const int rc = sqlite3_busy_timeout((*db)->handle(), options.busy_timeout_ms);
      rc != SQLITE_OK) {
    release();
    return sqlite_status((*db)->handle(), rc, "cannot set the busy timeout");
  }
  return std::unique_ptr<JobStore>(std::make_unique<SqliteStore>(std::move(*db), lock_fd));
}

}  // namespace icedem::storage
