#include "storage/postgres_job_store.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "storage/pg_connection.h"
#include "storage/schemas.h"
#include "storage/store_common.h"

namespace icedem::storage {

namespace {

using common::job_name;
using common::kJobColumns;
using common::kStudyColumns;
using common::study_name;

// Advisory lock keys (one 64-bit space per database, shared with any other
// application using advisory locks there): arbitrary constants, "ICEDEM" + a number.
constexpr int64_t kMigrationLock = 0x494345444D0001;
constexpr int64_t kAdmissionLock = 0x494345444D0002;

// One row of a result, read by column (store_common's record readers take it).
class PgRow {
 public:
  PgRow(const PgResult& r, int row) : r_(r), row_(row) {}
  bool is_null(int col) const { return r_.is_null(row_, col); }
  std::string text(int col) const { return r_.text(row_, col); }
  int64_t int64(int col) const { return r_.int64(row_, col); }
  double real(int col) const { return r_.real(row_, col); }

 private:
  const PgResult& r_;
  int row_;
};

JobRecord read_job(const PgResult& r, int row) {
  return common::read_job(PgRow(r, row));
}

StudyRecord read_study(const PgResult& r, int row) {
  return common::read_study(PgRow(r, row));
}

using Params = std::vector<PgValue>;

// Every row `sql` selects, read by `read`.
template <typename Record>
Result<std::vector<Record>> select_rows(PgConnection& c, const std::string& sql,
                                        const std::vector<PgValue>& params,
                                        Record (*read)(const PgRow&), const std::string& what) {
  Result<PgResult> r = c.exec(sql, params, what);
  if (!r.ok()) return r.status();
  std::vector<Record> rows;
  for (int i = 0; i < r->rows(); ++i) rows.push_back(read(PgRow(*r, i)));
  return rows;
}

// The id a statement RETURNING id gives in each row.
int64_t read_id(const PgRow& row) {
  return row.int64(0);
}

// Dismisses the accepted and running jobs `which` names (SQL over $2 = id) at `now`:
// finished then, the message "dismissed", no lease. The ids dismissed, ascending
// (dismiss() of one job ignores them: RETURNING one id or none costs nothing there).
Result<std::vector<int64_t>> dismiss_where(PgConnection& c, const std::string& which, int64_t id,
                                           const std::string& now, const std::string& what) {
  Result<std::vector<int64_t>> ids =
      select_rows(c,
                  "UPDATE jobs SET status = 'dismissed', finished = $1, message = 'dismissed', "
                  "lease_owner = NULL, lease_expiry = NULL WHERE (" +
                      which + ") AND status IN ('accepted', 'running') RETURNING id",
                  {PgValue::text_or_null(now), PgValue::int8(id)}, read_id, what);
  if (ids.ok()) std::sort(ids->begin(), ids->end());
  return ids;
}

// A list's SELECT, put together from fixed fragments with bound values, so that each
// combination can use its index. $1 is the limit, one more than asked: is there a
// next page?
class ListSelect {
 public:
  ListSelect(const std::string& select, int limit)
      : sql_(select + " WHERE true"),
        params_{PgValue::int8(static_cast<int64_t>(limit) + 1)},
        limit_(limit) {}
  // Adds " AND " + `before` + the value's parameter + `after` ("id < $" gives "id < $2").
  void where(const std::string& before, PgValue value, const std::string& after = "") {
    params_.push_back(std::move(value));
    sql_ += " AND " + before + std::to_string(params_.size()) + after;
  }
  std::string sql() const { return sql_ + " ORDER BY id DESC LIMIT $1"; }
  const std::vector<PgValue>& params() const { return params_; }
  int limit() const { return limit_; }

 private:
  std::string sql_;
  std::vector<PgValue> params_;
  int limit_;
};

// The statements of list() and list_studies(); InvalidArgument for a query they refuse.
Result<ListSelect> job_list(const ListQuery& query) {
  if (Status st = common::check_list_query(query); !st.ok()) return st;
  ListSelect q("SELECT " + kJobColumns + " FROM jobs", query.limit);
  if (!query.status.empty()) q.where("status = $", PgValue::text(query.status));
  if (query.before_id > 0) q.where("id < $", PgValue::int8(query.before_id));
  if (query.submitted_by) q.where("submitted_by = $", PgValue::text(*query.submitted_by));
  if (query.study_id > 0) q.where("study_id = $", PgValue::int8(query.study_id));
  if (!query.tag.empty()) {
    q.where("tags_json::jsonb @> jsonb_build_array($", PgValue::text(query.tag), "::text)");
  }
  return q;
}

Result<ListSelect> study_list(const StudyListQuery& query) {
  if (Status st = common::check_study_list_query(query); !st.ok()) return st;
  ListSelect q("SELECT " + kStudyColumns + " FROM studies", query.limit);
  if (query.before_id > 0) q.where("id < $", PgValue::int8(query.before_id));
  if (query.submitted_by) q.where("submitted_by = $", PgValue::text(*query.submitted_by));
  return q;
}

// The row of `table` (jobs or studies) with this id, read by `read`; nullopt when there
// is none. `name` names the row in the error message.
template <typename Record>
Result<std::optional<Record>> load_by_id(PgConnection& c, const std::string& table,
                                         const std::string& columns, int64_t id,
                                         Record (*read)(const PgResult&, int),
                                         const std::string& name) {
  Result<PgResult> r = c.exec("SELECT " + columns + " FROM " + table + " WHERE id = $1",
                              {PgValue::int8(id)}, "cannot read " + name);
  if (!r.ok()) return r.status();
  if (r->rows() == 0) return std::optional<Record>();
  return std::optional<Record>(read(*r, 0));
}

Result<std::optional<JobRecord>> load(PgConnection& c, int64_t id) {
  return load_by_id(c, "jobs", kJobColumns, id, read_job, job_name(id));
}

Result<std::optional<StudyRecord>> load_study(PgConnection& c, int64_t id) {
  return load_by_id(c, "studies", kStudyColumns, id, read_study, study_name(id));
}

// create()'s new row, an accepted job, as stored.
Result<std::optional<JobRecord>> insert_job(PgConnection& c, const NewJob& job) {
  Result<PgResult> r = c.exec(
      "INSERT INTO jobs (status, created, scenario_json, idempotency_key, request_hash, "
      "submitted_by, name, tags_json) "
      "VALUES ('accepted', $1, $2, $3, $4, $5, $6, $7) RETURNING " +
          kJobColumns,
      {PgValue::text(job.created), PgValue::text(job.scenario_json),
       PgValue::text_or_null(job.idempotency_key), PgValue::text(job.request_hash),
       PgValue::text(job.submitted_by), PgValue::text(job.name),
       PgValue::text(common::stored_tags(job.tags_json))},
      "cannot store the job");
  if (!r.ok()) return r.status();
  if (r->rows() != 1) return std::optional<JobRecord>();
  return std::optional<JobRecord>(read_job(*r, 0));
}

// create_study()'s new rows: the study and every job of it (accepted), in the caller's
// transaction, so whole or not at all. The study as stored.
Result<std::optional<StudyRecord>> insert_study(PgConnection& c, const NewStudy& study) {
  const std::string& tags = common::stored_tags(study.tags_json);
  Result<PgResult> r = c.exec(
      "INSERT INTO studies (name, tags_json, request_json, created, submitted_by, "
      "idempotency_key, request_hash, jobs) "
      "VALUES ($1, $2, $3, $4, $5, $6, $7, $8) RETURNING id",
      {PgValue::text(study.name), PgValue::text(tags), PgValue::text(study.request_json),
       PgValue::text(study.created), PgValue::text(study.submitted_by),
       PgValue::text_or_null(study.idempotency_key), PgValue::text(study.request_hash),
       PgValue::int8(common::jobs_added(study))},
      "cannot store the study");
  if (!r.ok()) return r.status();
  const int64_t id = r->int64(0, 0);
  // Row by row, in the study's order, so ids ascend with it.
  for (const NewStudyJob& job : study.jobs) {
    if (Result<PgResult> j =
            c.exec("INSERT INTO jobs (status, created, scenario_json, submitted_by, name, "
                   "tags_json, study_id, study_point) "
                   "VALUES ('accepted', $1, $2, $3, $4, $5, $6, $7)",
                   {PgValue::text(study.created), PgValue::text(job.scenario_json),
                    PgValue::text(study.submitted_by), PgValue::text(study.name),
                    PgValue::text(tags), PgValue::int8(id), PgValue::int8(job.point)},
                   "cannot store a job of the study");
        !j.ok()) {
      return j.status();
    }
  }
  return load_study(c, id);
}

// A write guarded by `owner`'s lease: OK when it changed a row, otherwise why not.
Status lease_guarded(PgConnection& c, int64_t id, const std::string& owner,
                     const Result<PgResult>& changed) {
  if (!changed.ok()) return changed.status();
  if (changed->affected() > 0) return Status::Ok();
  Result<std::optional<JobRecord>> job = load(c, id);
  if (!job.ok()) return job.status();
  return common::lease_lost(id, owner, *job);
}

// OK when the job has results; NotFound (unknown job, or no result) otherwise.
Status require_result(PgConnection& c, int64_t id) {
  Result<PgResult> r = c.exec("SELECT 1 FROM job_summaries WHERE job_id = $1", {PgValue::int8(id)},
                              "cannot read the result of " + job_name(id));
  if (!r.ok()) return r.status();
  if (r->rows() > 0) return Status::Ok();
  Result<std::optional<JobRecord>> job = load(c, id);
  if (!job.ok()) return job.status();
  return common::no_result(id, *job);
}

// The row an idempotency key names in `table` for this submitter: its id (0 when the
// key is new or empty); FailedPrecondition when it was used with another request. The
// caller's transaction holds kAdmissionLock.
Result<int64_t> find_idempotent(PgConnection& c, const std::string& table,
                                const std::string& submitted_by, const std::string& key,
                                const std::string& hash, std::string (*name)(int64_t)) {
  if (key.empty()) return int64_t{0};
  Result<PgResult> r = c.exec(
      "SELECT id, request_hash FROM " + table + " WHERE submitted_by = $1 AND idempotency_key = $2",
      {PgValue::text(submitted_by), PgValue::text(key)}, "cannot look up the idempotency key");
  if (!r.ok()) return r.status();
  if (r->rows() == 0) return int64_t{0};
  const int64_t id = r->int64(0, 0);
  if (r->text(0, 1) != hash) return common::idempotency_conflict(key, name(id));
  return id;
}

// Admission of `adding` new jobs (store_common's rule) on counts read in the caller's
// transaction, which holds kAdmissionLock.
Result<Admission> admit(PgConnection& c, const std::string& submitted_by, int64_t adding,
                        int64_t max_accepted, int64_t max_owner_active, int64_t* counted) {
  int64_t accepted = 0, owner_active = 0;
  if (max_accepted > 0) {
    Result<PgResult> r =
        c.exec("SELECT count(*) FROM jobs WHERE status = 'accepted'", {}, "cannot count the queue");
    if (!r.ok()) return r.status();
    accepted = r->int64(0, 0);
  }
  if (max_owner_active > 0) {
    Result<PgResult> r = c.exec(
        "SELECT count(*) FROM jobs WHERE submitted_by = $1 AND status IN ('accepted', 'running')",
        {PgValue::text(submitted_by)}, "cannot count the queue");
    if (!r.ok()) return r.status();
    owner_active = r->int64(0, 0);
  }
  return common::admission_for(accepted, owner_active, adding, max_accepted, max_owner_active,
                               counted);
}

// Serialises submissions across servers for the rest of the transaction: the key
// look-up and the counts then see one state, as SQLite's write lock gives there.
// Without a key and without limits nothing needs it (the insert alone is safe).
Status admission_lock(PgConnection& c, const std::string& key, int64_t max_accepted,
                      int64_t max_owner_active) {
  if (key.empty() && max_accepted == 0 && max_owner_active == 0) return Status::Ok();
  Result<PgResult> r = c.exec("SELECT pg_advisory_xact_lock($1)", {PgValue::int8(kAdmissionLock)},
                              "cannot take the admission lock");
  return r.status();
}

Result<int> changed_rows(const Result<PgResult>& r) {
  if (!r.ok()) return r.status();
  return static_cast<int>(r->affected());
}

// The JobStore on a PostgreSQL database (storage/postgres_job_store.h). Each call
// borrows one connection of pool_ for its duration.
class PostgresStore final : public common::RequeueingJobStore {
 public:
  PostgresStore(const std::string& url, const PostgresJobStoreOptions& options)
      : pool_(url, options.pool_size,
              "-c lock_timeout=" + std::to_string(options.lock_timeout_ms) +
                  " -c statement_timeout=" + std::to_string(options.statement_timeout_ms) +
                  " -c idle_in_transaction_session_timeout=" +
                  std::to_string(options.idle_in_transaction_timeout_ms)),
        chunk_bytes_(options.read_chunk_bytes) {}

  // Migrates the schema to schema_version() (PostgresJobStore::Open, once).
  Status migrate() {
    PgPool::Lease c = pool_.acquire();
    // One transaction holds the migration lock, reads the version and applies what is
    // missing: a second server starting at the same moment waits for the lock, then
    // finds the schema current. DDL is transactional in PostgreSQL, so a failed
    // migration leaves the previous version whole.
    PgTransaction txn(*c);
    if (Status s = txn.begin(); !s.ok()) return s;
    // Waiting for another server's migration, and a migration of a large table, may
    // take longer than a store call may: this transaction is held to neither limit.
    if (Status s = c->exec_script("SET LOCAL lock_timeout = 0; SET LOCAL statement_timeout = 0",
                                  "cannot lift the migration's time limits");
        !s.ok()) {
      return s;
    }
    if (Result<PgResult> r =
            c->exec("SELECT pg_advisory_xact_lock($1)", {PgValue::int8(kMigrationLock)},
                    "cannot take the migration lock");
        !r.ok()) {
      return r.status();
    }
    if (Status s =
            c->exec_script("CREATE TABLE IF NOT EXISTS icedem_schema (version integer PRIMARY KEY, "
                           "applied text NOT NULL)",
                           "cannot create the schema table");
        !s.ok()) {
      return s;
    }
    Result<PgResult> v = c->exec("SELECT coalesce(max(version), 0) FROM icedem_schema", {},
                                 "cannot read the schema");
    if (!v.ok()) return v.status();
    const int64_t current = v->int64(0, 0);
    const int64_t target = PostgresJobStore::schema_version();
    if (current > target) {
      return Status::FailedPrecondition("the PostgreSQL job store has schema version " +
                                        std::to_string(current) + ", newer than this build's " +
                                        std::to_string(target) + " (upgrade icedem)");
    }
    for (int64_t k = current; k < target; ++k) {
      if (Status s = c->exec_script(postgres_migrations()[static_cast<size_t>(k)],
                                    "cannot migrate to schema version " + std::to_string(k + 1));
          !s.ok()) {
        return s;
      }
      if (Result<PgResult> r =
              c->exec("INSERT INTO icedem_schema (version, applied) VALUES ($1, now()::text)",
                      {PgValue::int8(k + 1)}, "cannot record the schema version");
          !r.ok()) {
        return r.status();
      }
    }
    return txn.commit();
  }

  Result<CreateOutcome> create(const NewJob& job) override {
    return submit(job, "jobs", job_name, insert_job, load, &CreateOutcome::job);
  }

  Result<JobRecord> get(int64_t id) override {
    PgPool::Lease c = pool_.acquire();
    return common::found(load(*c, id), job_name(id));
  }

  Result<ListPage> list(const ListQuery& query) override {
    return list_page(job_list(query), common::read_job<PgRow>, &ListPage::jobs, "cannot list jobs");
  }

  Result<int64_t> count(const std::string& status) override {
    if (Status st = common::check_count_status(status); !st.ok()) return st;
    PgPool::Lease c = pool_.acquire();
    Result<PgResult> r = status.empty()
                             ? c->exec("SELECT count(*) FROM jobs", {}, "cannot count jobs")
                             : c->exec("SELECT count(*) FROM jobs WHERE status = $1",
                                       {PgValue::text(status)}, "cannot count jobs");
    if (!r.ok()) return r.status();
    return r->int64(0, 0);
  }

  Result<std::optional<JobRecord>> claim(const std::string& owner, const std::string& now,
                                         const std::string& lease_expiry) override {
    if (owner.empty()) return Status::InvalidArgument("the lease owner must not be empty");
    if (lease_expiry.empty()) return Status::InvalidArgument("the lease expiry must not be empty");
    PgPool::Lease c = pool_.acquire();
    // One statement: the oldest accepted job no other transaction is claiming right now
    // (SKIP LOCKED: racing servers take the next one instead of waiting), leased.
    Result<PgResult> r = c->exec(
        "UPDATE jobs SET status = 'running', started = coalesce(started, $1), "
        "attempts = attempts + 1, lease_owner = $2, lease_expiry = $3 "
        "WHERE id = (SELECT id FROM jobs WHERE status = 'accepted' ORDER BY id LIMIT 1 "
        "FOR UPDATE SKIP LOCKED) RETURNING " +
            kJobColumns,
        {PgValue::text_or_null(now), PgValue::text(owner), PgValue::text(lease_expiry)},
        "cannot claim a job");
    if (!r.ok()) return r.status();
    if (r->rows() == 0) return std::optional<JobRecord>();
    return std::optional<JobRecord>(read_job(*r, 0));
  }

  Status update_progress(int64_t id, const std::string& owner, double progress,
                         const std::string& message, const std::string& lease_expiry) override {
    if (std::isnan(progress)) return Status::InvalidArgument("progress is NaN");
    if (lease_expiry.empty()) return Status::InvalidArgument("the lease expiry must not be empty");
    progress = std::clamp(progress, 0.0, 1.0);
    PgPool::Lease c = pool_.acquire();
    return lease_guarded(
        *c, id, owner,
        c->exec("UPDATE jobs SET progress = $1, message = $2, lease_expiry = $3 "
                "WHERE id = $4 AND status = 'running' AND lease_owner = $5",
                {PgValue::float8(progress), PgValue::text(message), PgValue::text(lease_expiry),
                 PgValue::int8(id), PgValue::text(owner)},
                "cannot update the progress of " + job_name(id)));
  }

  Status renew_lease(int64_t id, const std::string& owner,
                     const std::string& lease_expiry) override {
    if (lease_expiry.empty()) return Status::InvalidArgument("the lease expiry must not be empty");
    PgPool::Lease c = pool_.acquire();
    return lease_guarded(
        *c, id, owner,
        c->exec("UPDATE jobs SET lease_expiry = $1 "
                "WHERE id = $2 AND status = 'running' AND lease_owner = $3",
                {PgValue::text(lease_expiry), PgValue::int8(id), PgValue::text(owner)},
                "cannot renew the lease of " + job_name(id)));
  }

  Status complete(int64_t id, const std::string& owner, const JobResult& result,
                  const std::string& now) override {
    PgPool::Lease c = pool_.acquire();
    PgTransaction txn(*c);
    if (Status s = txn.begin(); !s.ok()) return s;
    // The guard first: the row stays locked by this transaction until the commit, so a
    // dismiss or requeue from another server waits and then finds the job finished.
    Result<PgResult> guard = c->exec(
        "UPDATE jobs SET status = 'successful', progress = 1, finished = $1, "
        "lease_owner = NULL, lease_expiry = NULL "
        "WHERE id = $2 AND status = 'running' AND lease_owner = $3",
        {PgValue::text_or_null(now), PgValue::int8(id), PgValue::text(owner)},
        "cannot complete " + job_name(id));
    if (Status s = lease_guarded(*c, id, owner, guard); !s.ok()) return s;
    // Any failure from here on returns before commit(): the status rolls back too.
    if (Result<PgResult> r =
            c->exec("INSERT INTO job_summaries (job_id, summary_json) VALUES ($1, $2)",
                    {PgValue::int8(id), PgValue::text(result.summary_json)},
                    "cannot store the summary of " + job_name(id));
        !r.ok()) {
      return r.status();
    }
    for (size_t k = 0; k < result.series.size(); ++k) {
      const StoredChannel& ch = result.series[k];
      const std::vector<unsigned char> data = common::encode_doubles(ch.values);
      if (Result<PgResult> r = c->exec(
              "INSERT INTO job_series (job_id, channel_index, name, data) VALUES ($1, $2, $3, $4)",
              {PgValue::int8(id), PgValue::int8(static_cast<int64_t>(k)), PgValue::text(ch.name),
               PgValue::bytes(data.data(), data.size())},
              "cannot store series channel '" + ch.name + "' of " + job_name(id));
          !r.ok()) {
        return r.status();
      }
    }
    for (size_t k = 0; k < result.frames_svg.size(); ++k) {
      const std::string& svg = result.frames_svg[k];
      if (Result<PgResult> r = c->exec(
              "INSERT INTO job_frames (job_id, frame_index, svg) VALUES ($1, $2, $3)",
              {PgValue::int8(id), PgValue::int8(static_cast<int64_t>(k)),
               PgValue::bytes(reinterpret_cast<const unsigned char*>(svg.data()), svg.size())},
              "cannot store frame " + std::to_string(k) + " of " + job_name(id));
          !r.ok()) {
        return r.status();
      }
    }
    return txn.commit();
  }

  Status fail(int64_t id, const std::string& owner, const std::string& problem_json,
              const std::string& message, const std::string& now) override {
    PgPool::Lease c = pool_.acquire();
    return lease_guarded(
        *c, id, owner,
        c->exec(
            "UPDATE jobs SET status = 'failed', problem_json = $1, message = $2, finished = $3, "
            "lease_owner = NULL, lease_expiry = NULL "
            "WHERE id = $4 AND status = 'running' AND lease_owner = $5",
            {PgValue::text_or_null(problem_json), PgValue::text(message),
             PgValue::text_or_null(now), PgValue::int8(id), PgValue::text(owner)},
            "cannot mark " + job_name(id) + " failed"));
  }

  Result<JobRecord> dismiss(int64_t id, const std::string& now) override {
    PgPool::Lease c = pool_.acquire();
    PgTransaction txn(*c);
    if (Status s = txn.begin(); !s.ok()) return s;
    if (Result<std::vector<int64_t>> dismissed =
            dismiss_where(*c, "id = $2", id, now, "cannot dismiss " + job_name(id));
        !dismissed.ok()) {
      return dismissed.status();
    }
    Result<JobRecord> job = common::found(load(*c, id), job_name(id));
    if (!job.ok()) return job;
    if (Status s = txn.commit(); !s.ok()) return s;
    return job;
  }

  Result<int> release(const std::string& owner) override {
    if (owner.empty()) return Status::InvalidArgument("the lease owner must not be empty");
    PgPool::Lease c = pool_.acquire();
    return changed_rows(
        c->exec("UPDATE jobs SET status = 'accepted', progress = 0, "
                "message = 'requeued: the service stopped', attempts = greatest(attempts - 1, 0), "
                "lease_owner = NULL, lease_expiry = NULL "
                "WHERE status = 'running' AND lease_owner = $1",
                {PgValue::text(owner)}, "cannot release the jobs of '" + owner + "'"));
  }

  Result<int> purge_finished(const std::string& finished_before, int limit) override {
    if (Status st = common::check_purge(finished_before, limit); !st.ok()) return st;
    PgPool::Lease c = pool_.acquire();
    // The results go with the job (ON DELETE CASCADE). SKIP LOCKED: two servers purging
    // at once split the batch instead of queueing behind each other.
    return changed_rows(c->exec(
        "DELETE FROM jobs WHERE id IN (SELECT id FROM jobs "
        "WHERE status IN ('successful', 'failed', 'dismissed') AND finished < $1 "
        "ORDER BY finished LIMIT $2 FOR UPDATE SKIP LOCKED)",
        {PgValue::text(finished_before), PgValue::int8(limit)}, "cannot purge finished jobs"));
  }

  Result<std::string> summary(int64_t id) override {
    PgPool::Lease c = pool_.acquire();
    Result<PgResult> r = c->exec("SELECT summary_json FROM job_summaries WHERE job_id = $1",
                                 {PgValue::int8(id)}, "cannot read the summary of " + job_name(id));
    if (!r.ok()) return r.status();
    if (r->rows() > 0) return r->text(0, 0);
    if (Status s = require_result(*c, id); !s.ok()) return s;
    return Status::Internal("the summary of " + job_name(id) + " vanished");
  }

  Result<std::vector<StoredChannel>> series(int64_t id) override {
    PgPool::Lease c = pool_.acquire();
    // One snapshot for the list and every slice: a purge meanwhile cannot tear a read.
    PgTransaction txn(*c);
    if (Status s = txn.begin("BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY"); !s.ok()) return s;
    if (Status s = require_result(*c, id); !s.ok()) return s;
    // Channels up to one slice come with the list; longer ones are read in slices.
    Result<PgResult> r = c->exec(
        "SELECT channel_index, name, octet_length(data), "
        "CASE WHEN octet_length(data) <= $2 THEN data END "
        "FROM job_series WHERE job_id = $1 ORDER BY channel_index",
        {PgValue::int8(id), PgValue::int8(chunk_bytes_)},
        "cannot read the series of " + job_name(id));
    if (!r.ok()) return r.status();
    std::vector<StoredChannel> out;
    for (int i = 0; i < r->rows(); ++i) {
      StoredChannel ch;
      ch.name = r->text(i, 1);
      const int64_t size_bytes = r->int64(i, 2);
      Result<std::string> bytes = size_bytes <= chunk_bytes_
                                      ? Result<std::string>(r->bytea_at(i, 3))
                                      : read_sliced(*c, "job_series", "data", "channel_index", id,
                                                    r->int64(i, 0), size_bytes);
      if (!bytes.ok()) return bytes.status();
      if (bytes->size() % 8 != 0) {
        return Status::Internal("series channel '" + ch.name + "' of " + job_name(id) + " has " +
                                std::to_string(bytes->size()) +
                                " bytes, not a whole number of doubles");
      }
      ch.values = common::decode_doubles(reinterpret_cast<const unsigned char*>(bytes->data()),
                                         bytes->size());
      out.push_back(std::move(ch));
    }
    if (Status s = txn.commit(); !s.ok()) return s;
    return out;
  }

  Result<std::string> frame(int64_t id, int index) override {
    PgPool::Lease c = pool_.acquire();
    PgTransaction txn(*c);
    if (Status s = txn.begin("BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY"); !s.ok()) return s;
    Result<PgResult> r = c->exec(
        "SELECT octet_length(svg), CASE WHEN octet_length(svg) <= $3 THEN svg END "
        "FROM job_frames WHERE job_id = $1 AND frame_index = $2",
        {PgValue::int8(id), PgValue::int8(index), PgValue::int8(chunk_bytes_)},
        "cannot read frame " + std::to_string(index) + " of " + job_name(id));
    if (!r.ok()) return r.status();
    if (r->rows() == 0) {
      if (Status s = require_result(*c, id); !s.ok()) return s;
      return Status::NotFound(job_name(id) + " has no frame " + std::to_string(index));
    }
    const int64_t size_bytes = r->int64(0, 0);
    Result<std::string> svg =
        size_bytes <= chunk_bytes_
            ? Result<std::string>(r->bytea_at(0, 1))
            : read_sliced(*c, "job_frames", "svg", "frame_index", id, index, size_bytes);
    if (!svg.ok()) return svg.status();
    if (Status s = txn.commit(); !s.ok()) return s;
    return svg;
  }

  Result<std::string> frame_slice(int64_t id, int index, int64_t offset_bytes,
                                  int64_t max_bytes) override {
    // substring() takes integer positions: a frame and a slice stay below 2 GiB.
    constexpr int64_t kMaxPosition = 2147483647;
    if (offset_bytes < 0 || max_bytes <= 0 || offset_bytes >= kMaxPosition) {
      return Status::InvalidArgument(
          "a frame slice needs 0 <= offset_bytes < 2^31 - 1 and max_bytes > 0");
    }
    PgPool::Lease c = pool_.acquire();
    Result<PgResult> r = c->exec(
        "SELECT substring(svg FROM $3::integer FOR $4::integer) "
        "FROM job_frames WHERE job_id = $1 AND frame_index = $2",
        {PgValue::int8(id), PgValue::int8(index), PgValue::int8(offset_bytes + 1),
         PgValue::int8(std::min(max_bytes, kMaxPosition - offset_bytes))},
        "cannot read frame " + std::to_string(index) + " of " + job_name(id));
    if (!r.ok()) return r.status();
    if (r->rows() == 0) {
      if (Status s = require_result(*c, id); !s.ok()) return s;
      return Status::NotFound(job_name(id) + " has no frame " + std::to_string(index));
    }
    return r->bytea_at(0, 0);
  }

  Result<int> frame_count(int64_t id) override {
    PgPool::Lease c = pool_.acquire();
    if (Status s = require_result(*c, id); !s.ok()) return s;
    Result<PgResult> r = c->exec("SELECT count(*) FROM job_frames WHERE job_id = $1",
                                 {PgValue::int8(id)}, "cannot count the frames of " + job_name(id));
    if (!r.ok()) return r.status();
    return static_cast<int>(r->int64(0, 0));
  }

  // ---- Studies ----

  Result<StudyCreateOutcome> create_study(const NewStudy& study) override {
    return submit(study, "studies", study_name, insert_study, load_study,
                  &StudyCreateOutcome::study);
  }

  Result<StudyRecord> get_study(int64_t id) override {
    PgPool::Lease c = pool_.acquire();
    return common::found(load_study(*c, id), study_name(id));
  }

  Result<StudyListPage> list_studies(const StudyListQuery& query) override {
    return list_page(study_list(query), common::read_study<PgRow>, &StudyListPage::studies,
                     "cannot list studies");
  }

  Result<std::vector<StudyJobRow>> study_jobs(int64_t id) override {
    PgPool::Lease c = pool_.acquire();
    return select_rows(*c,
                       "SELECT " + common::kStudyJobColumns +
                           " FROM jobs WHERE study_id = $1 ORDER BY study_point, id",
                       {PgValue::int8(id)}, common::read_study_job<PgRow>,
                       "cannot list the jobs of " + study_name(id));
  }

  Result<std::vector<int64_t>> dismiss_study(int64_t id, const std::string& now) override {
    PgPool::Lease c = pool_.acquire();
    PgTransaction txn(*c);
    if (Status s = txn.begin(); !s.ok()) return s;
    Result<PgResult> found = c->exec("SELECT 1 FROM studies WHERE id = $1", {PgValue::int8(id)},
                                     "cannot read " + study_name(id));
    if (!found.ok()) return found.status();
    if (found->rows() == 0) return Status::NotFound(study_name(id) + " not found");
    Result<std::vector<int64_t>> ids =
        dismiss_where(*c, "study_id = $2", id, now, "cannot dismiss the jobs of " + study_name(id));
    if (!ids.ok()) return ids;
    if (Status s = txn.commit(); !s.ok()) return s;
    return ids;
  }

  bool shared_by_servers() const override { return true; }

 private:
  // list() and list_studies(): the page `select` gives, its rows read by `read`.
  template <typename Page, typename Record>
  Result<Page> list_page(const Result<ListSelect>& select, Record (*read)(const PgRow&),
                         std::vector<Record> Page::*list, const std::string& what) {
    if (!select.ok()) return select.status();
    PgPool::Lease c = pool_.acquire();
    Result<std::vector<Record>> rows = select_rows(*c, select->sql(), select->params(), read, what);
    if (!rows.ok()) return rows.status();
    return common::make_page(std::move(*rows), select->limit(), list);
  }

  // create() and create_study(): common::submit in one transaction, over the rows of
  // `table`, admitting its jobs_added(); `insert(c, sub)` stores a new submission and gives
  // the row stored. The admission lock serialises the key look-up and the counts across
  // servers.
  template <typename Submission, typename Record, typename Outcome>
  Result<Outcome> submit(const Submission& sub, const std::string& table,
                         std::string (*name)(int64_t),
                         Result<std::optional<Record>> (*insert)(PgConnection&, const Submission&),
                         Result<std::optional<Record>> (*load)(PgConnection&, int64_t),
                         Record Outcome::*record) {
    if (Status st = common::check_submission(sub); !st.ok()) return st;
    const int64_t adding = common::jobs_added(sub);
    PgPool::Lease c = pool_.acquire();
    PgTransaction txn(*c);
    if (Status s = txn.begin(); !s.ok()) return s;
    if (Status s = admission_lock(*c, sub.idempotency_key, sub.max_accepted, sub.max_owner_active);
        !s.ok()) {
      return s;
    }
    Result<Outcome> out = common::submit(
        sub,
        [&] {
          return find_idempotent(*c, table, sub.submitted_by, sub.idempotency_key, sub.request_hash,
                                 name);
        },
        [&](int64_t* counted) {
          return admit(*c, sub.submitted_by, adding, sub.max_accepted, sub.max_owner_active,
                       counted);
        },
        [&] { return insert(*c, sub); }, [&](int64_t id) { return load(*c, id); }, record, name);
    if (!out.ok()) return out;
    // Committed before the caller answers 201: an accepted job is never lost.
    if (Status s = txn.commit(); !s.ok()) return s;
    return out;
  }

  Result<int> requeue(const std::string* live_owner, const std::string& now,
                      int max_attempts) override {
    const std::string owner = live_owner ? *live_owner : std::string();
    const std::string condition =
        live_owner ? "lease_owner IS DISTINCT FROM $4 OR lease_expiry < $1" : "lease_expiry < $1";
    // Both statements take the same typed parameters ($1 now, $2 max_attempts, $3 the
    // message format, $4 the live owner); a statement may leave some unused.
    const Params params = {PgValue::text(now), PgValue::int8(max_attempts),
                           PgValue::text(common::kAttemptsExhaustedFormat), PgValue::text(owner)};
    PgPool::Lease c = pool_.acquire();
    PgTransaction txn(*c);
    if (Status s = txn.begin(); !s.ok()) return s;
    // Fixed-width UTC stamps in the "C" collation: text order is time order.
    const std::string where = "WHERE status = 'running' AND (" + condition + ")";
    if (max_attempts > 0) {
      // Poison jobs first, in the same transaction (as on SQLite). The problem+json is
      // built from our own words and a number (no client text).
      const std::string detail = "replace($3, '%d', attempts::text)";
      if (Result<PgResult> r = c->exec(
              "UPDATE jobs SET status = 'failed', finished = $1, progress = 0, message = " +
                  detail +
                  ", problem_json = json_build_object('type', '/problems/attempts-exhausted', "
                  "'title', 'The job was started too many times', 'status', 500, 'detail', " +
                  detail + ")::text, lease_owner = NULL, lease_expiry = NULL " + where +
                  " AND attempts >= $2",
              params, "cannot fail exhausted jobs");
          !r.ok()) {
        return r.status();
      }
    }
    Result<int> requeued =
        changed_rows(c->exec("UPDATE jobs SET status = 'accepted', progress = 0, "
                             "message = 'requeued: the previous worker''s lease ended', "
                             "lease_owner = NULL, lease_expiry = NULL " +
                                 where,
                             params, "cannot requeue abandoned jobs"));
    if (!requeued.ok()) return requeued;
    if (Status s = txn.commit(); !s.ok()) return s;
    return requeued;
  }

  // One bytea value (series channel data or frame svg) read in slices; `size_bytes`
  // from octet_length. The caller's transaction keeps one snapshot across slices.
  Result<std::string> read_sliced(PgConnection& c, const std::string& table,
                                  const std::string& column, const std::string& key_column,
                                  int64_t id, int64_t index, int64_t size_bytes) {
    std::string out;
    out.reserve(static_cast<size_t>(size_bytes));
    // substring() counts from 1. Each slice is one statement, so a 100 MB channel never
    // sits whole in a libpq result (twice: hex text, then decoded) at once.
    for (int64_t from = 0; from < size_bytes; from += chunk_bytes_) {
      Result<PgResult> r =
          c.exec("SELECT substring(" + column + " FROM $3::integer FOR $4::integer) FROM " + table +
                     " WHERE job_id = $1 AND " + key_column + " = $2",
                 {PgValue::int8(id), PgValue::int8(index), PgValue::int8(from + 1),
                  PgValue::int8(chunk_bytes_)},
                 "cannot read " + table + " of " + job_name(id));
      if (!r.ok()) return r.status();
      if (r->rows() != 1) return Status::Internal(table + " of " + job_name(id) + " vanished");
      out += r->bytea_at(0, 0);
    }
    if (static_cast<int64_t>(out.size()) != size_bytes) {
      return Status::Internal(table + " of " + job_name(id) + " changed while read");
    }
    return out;
  }

  PgPool pool_;
  int chunk_bytes_;
};

}  // namespace

int PostgresJobStore::schema_version() {
  return static_cast<int>(postgres_migrations().size());
}

bool PostgresJobStore::is_url(const std::string& s) {
  return s.rfind("postgres://", 0) == 0 || s.rfind("postgresql://", 0) == 0;
}

Result<std::unique_ptr<JobStore>> PostgresJobStore::Open(const std::string& url,
                                                         const PostgresJobStoreOptions& options) {
  if (options.pool_size < 1) return Status::InvalidArgument("pool_size must be at least 1");
  if (options.read_chunk_bytes < 8) {
    return Status::InvalidArgument("read_chunk_bytes must be at least 8");
  }
  auto store = std::make_unique<PostgresStore>(url, options);
  if (Status s = store->migrate(); !s.ok()) return s;
  return std::unique_ptr<JobStore>(std::move(store));
}

}  // namespace icedem::storage
