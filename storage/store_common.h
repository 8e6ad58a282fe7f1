// What the JobStore backends (storage/sqlite_job_store.cc, storage/postgres_job_store.cc)
// share besides SQL: argument checks, the admission rule, the words of their errors and
// the byte layout of a series channel. One place, so that both stores answer the same
// call with the same Status (the conformance suite, tests/storage, holds them to it).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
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

// Series data: little-endian IEEE 754 binary64, 8 bytes per value, whatever the host
// (bit for bit: NaN payloads, infinities and -0.0 survive).
std::vector<unsigned char> encode_doubles(const std::vector<double>& values);
std::vector<double> decode_doubles(const unsigned char* bytes, size_t size_bytes);

}  // namespace icedem::storage::common
