// What the JobStore backends (storage/sqlite_job_store.cc, storage/postgres_job_store.cc)
// share besides SQL: argument checks, the admission rule, the words of their errors and
// the byte layout of a series channel. One place, so that both stores answer the same
// call with the same Status (the conformance suite, tests/storage, holds them to it).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/status.h"
#include "storage/job_store.h"

namespace icedem::storage::common {

bool known_status(const std::string& status);
std::string job_name(int64_t id);    // "job 7"
std::string study_name(int64_t id);  // "study 3"

// InvalidArgument for what list(), count(), list_studies(), purge_finished() and the
// admission limits refuse, before any store is touched; OK otherwise.
Status check_list_query(const ListQuery& query);
Status check_count_status(const std::string& status);
Status check_study_list_query(const StudyListQuery& query);
Status check_purge(const std::string& finished_before, int limit);
Status check_admission_limits(int64_t max_accepted, int64_t max_owner_active);
Status check_requeue(const std::string& now, int max_attempts);

// A submission (NewJob, NewStudy): what create() or create_study() refuses before any
// store is touched (InvalidArgument), how many accepted jobs it adds, and the count a
// refusal reports, from the count that reached the limit: for a job that count, for a
// study what the queue would then hold.
Status check_submission(const NewJob& job);
Status check_submission(const NewStudy& study);
int64_t jobs_added(const NewJob& job);
int64_t jobs_added(const NewStudy& study);
int64_t refused_count(const NewJob& job, int64_t counted);
int64_t refused_count(const NewStudy& study, int64_t counted);

// The admission rule of NewJob/NewStudy: `adding` new accepted jobs for a submitter
// with `owner_active` accepted + running jobs, on a queue of `accepted` accepted jobs.
// kQueueFull when accepted + adding passes max_accepted, kQuotaExceeded when
// owner_active + adding passes max_owner_active (0 = no limit; the queue is judged
// first). *counted is the count that reached the limit. The counts must come from one
// state of the store (the caller's transaction holds the lock that keeps it so).
Admission admission_for(int64_t accepted, int64_t owner_active, int64_t adding,
                        int64_t max_accepted, int64_t max_owner_active, int64_t* counted);

// FailedPrecondition for an idempotency key used before with another request, naming
// the row that holds it (job_name or study_name of its id).
Status idempotency_conflict(const std::string& key, const std::string& holder);

// Why a write guarded by `owner`'s lease on job `id` changed nothing, given the job as
// it is now (nullopt: there is no such job).
Status lease_lost(int64_t id, const std::string& owner, const std::optional<JobRecord>& job);
// Why job `id` has no result, given the job as it is now (nullopt: no such job).
Status no_result(int64_t id, const std::optional<JobRecord>& job);

// The message (and the problem+json detail) of a job failed by max_attempts: %d
// stands for the attempts (both stores fill it in with their SQL's printf/format).
inline constexpr const char* kAttemptsExhaustedFormat =
    "failed after %d attempts: the process running it ended each time before the job "
    "finished (the job may crash the service), so it is not run again";

// A job's or a study's tags as stored: NewJob and NewStudy say "[]" for none, and an
// empty string (a caller that set none at all) is stored as that too. A reference into
// `tags_json` or to a constant, never to a temporary, so that a store may bind it
// without a copy for as long as `tags_json` lives.
inline const std::string& stored_tags(const std::string& tags_json) {
  static const std::string kNoTags = "[]";
  return tags_json.empty() ? kNoTags : tags_json;
}

// The columns of a record, in the order its reader below takes them: both stores
// name the same columns, so one list and one reader serve both.
inline const std::string kJobColumns =
    "id, status, progress, message, created, started, finished, scenario_json, problem_json, "
    "attempts, lease_owner, submitted_by, name, tags_json, study_id, study_point";
inline const std::string kStudyColumns =
    "id, name, tags_json, request_json, created, submitted_by, jobs";
inline const std::string kStudyJobColumns = "id, study_point, status, progress, started, finished";

// Reading a result row column by column. `Row` reads a column by its index: int64(col)
// (0 for NULL), real(col), text(col) ("" for NULL) and is_null(col).
namespace columns {

template <typename Row>
void read(const Row& row, int col, int64_t& v) {
  v = row.int64(col);
}
template <typename Row>
void read(const Row& row, int col, int& v) {
  v = static_cast<int>(row.int64(col));
}
template <typename Row>
void read(const Row& row, int col, double& v) {
  v = row.real(col);
}
template <typename Row>
void read(const Row& row, int col, std::string& v) {
  v = row.text(col);
}

// An integer column whose NULL reads as `if_null` rather than 0.
struct NullAs {
  int64_t if_null;
  int64_t& value;
};
template <typename Row>
void read(const Row& row, int col, NullAs v) {
  v.value = row.is_null(col) ? v.if_null : row.int64(col);
}

}  // namespace columns

// Reads column 0, 1, 2, ... of `row` into the fields, in their order, each by its
// type (columns::read).
template <typename Row, typename... Fields>
void read_columns(const Row& row, Fields&&... fields) {
  int col = 0;
  (columns::read(row, col++, fields), ...);  // a fold over ',': left to right
}

// The record in one result row of either store, its columns in the order of its list
// above.
template <typename Row>
JobRecord read_job(const Row& row) {
  JobRecord j;
  // A NULL study_id (no study) reads as 0, a NULL study_point as -1 (job_store.h).
  read_columns(row, j.id, j.status, j.progress, j.message, j.created, j.started, j.finished,
               j.scenario_json, j.problem_json, j.attempts, j.lease_owner, j.submitted_by, j.name,
               j.tags_json, j.study_id, columns::NullAs{-1, j.study_point});
  return j;
}

template <typename Row>
StudyRecord read_study(const Row& row) {
  StudyRecord s;
  read_columns(row, s.id, s.name, s.tags_json, s.request_json, s.created, s.submitted_by, s.jobs);
  return s;
}

template <typename Row>
StudyJobRow read_study_job(const Row& row) {
  StudyJobRow r;
  read_columns(row, r.job_id, r.point, r.status, r.progress, r.started, r.finished);
  return r;
}

// What get(), dismiss() and get_study() answer after a look-up: the record, or
// NotFound naming it ("job 7 not found") when there was none.
template <typename Record>
Result<Record> found(Result<std::optional<Record>> looked_up, const std::string& name) {
  if (!looked_up.ok()) return looked_up.status();
  if (!looked_up->has_value()) return Status::NotFound(name + " not found");
  return std::move(**looked_up);
}

// The rule of create() and create_study(), over one store's steps, which the caller runs
// in one transaction: find() gives the id of the row the idempotency key already names
// (0: none), and load(id) reads that row; a new submission of jobs_added(sub) jobs is
// admit(&counted)-ed and,
// when admitted, insert()-ed, which gives the row stored. The row goes to out.*record.
// A replay adds nothing, so it is never refused; a refusal stores nothing.
template <typename Submission, typename Outcome, typename Record, typename Find, typename Admit,
          typename Insert, typename Load>
Result<Outcome> submit(const Submission& sub, Find find, Admit admit, Insert insert, Load load,
                       Record Outcome::*record, std::string (*name)(int64_t)) {
  Outcome out;
  Result<int64_t> id = find();
  if (!id.ok()) return id.status();
  out.replayed = *id != 0;
  if (!out.replayed) {
    Result<Admission> admission = admit(&out.counted);
    if (!admission.ok()) return admission.status();
    out.admission = *admission;
    if (out.admission != Admission::kAdmitted) {
      out.counted = refused_count(sub, out.counted);
      return out;
    }
  }
  Result<std::optional<Record>> stored = out.replayed ? load(*id) : insert();
  if (!stored.ok()) return stored.status();
  if (!stored->has_value()) {
    // A new row has no id until it is read back: name the replayed one only.
    return Status::Internal((out.replayed ? name(*id) : std::string("the new row")) +
                            " vanished while created");
  }
  out.*record = std::move(**stored);
  return out;
}

// The page (ListPage, StudyListPage) of a list that asked for `limit` + 1 rows, newest
// first (the one more tells whether there is a next page): `limit` of them in
// page.*list, and the id the next page starts before (0 on the last page).
template <typename Page, typename Record>
Page make_page(std::vector<Record> rows, int limit, std::vector<Record> Page::*list) {
  Page page;
  if (rows.size() > static_cast<size_t>(limit)) {
    rows.pop_back();
    page.next_before_id = rows.back().id;
  }
  page.*list = std::move(rows);
  return page;
}

// A JobStore whose requeue_abandoned() and requeue_expired() are one operation,
// requeue(), with and without the owner test. Both stores are one.
class RequeueingJobStore : public JobStore {
 public:
  Result<int> requeue_abandoned(const std::string& live_owner, const std::string& now,
                                int max_attempts) final {
    if (Status st = check_requeue(now, max_attempts); !st.ok()) return st;
    return requeue(&live_owner, now, max_attempts);
  }
  Result<int> requeue_expired(const std::string& now, int max_attempts) final {
    if (Status st = check_requeue(now, max_attempts); !st.ok()) return st;
    return requeue(nullptr, now, max_attempts);
  }

 protected:
  // Running jobs whose lease expired before `now` and, with a `live_owner`, those leased
  // to any other owner go back to "accepted", poison jobs among them failing
  // (max_attempts as in job_store.h). The arguments are checked.
  virtual Result<int> requeue(const std::string* live_owner, const std::string& now,
                              int max_attempts) = 0;
};

// Series data: little-endian IEEE 754 binary64, 8 bytes per value, whatever the host
// (bit for bit: NaN payloads, infinities and -0.0 survive).
std::vector<unsigned char> encode_doubles(const std::vector<double>& values);
std::vector<double> decode_doubles(const unsigned char* bytes, size_t size_bytes);

}  // namespace icedem::storage::common
