#include "storage/store_common.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <iterator>

namespace icedem::storage::common {

namespace {
constexpr const char* kJobStatuses[] = {kAccepted, kRunning, kSuccessful, kFailed, kDismissed};
}  // namespace

bool known_status(const std::string& s) {
  return std::any_of(std::begin(kJobStatuses), std::end(kJobStatuses),
                     [&](const char* k) { return s == k; });
}

std::string job_name(int64_t id) {
  return "job " + std::to_string(id);
}

std::string study_name(int64_t id) {
  return "study " + std::to_string(id);
}

Status check_list_query(const ListQuery& query) {
  if (query.limit < 1 || query.limit > 1000) {
    return Status::InvalidArgument("limit must be 1..1000, not " + std::to_string(query.limit));
  }
  if (query.before_id < 0) return Status::InvalidArgument("before_id must not be negative");
  if (!query.status.empty() && !known_status(query.status)) {
    return Status::InvalidArgument("unknown job status '" + query.status + "'");
  }
  if (query.study_id < 0) return Status::InvalidArgument("study_id must not be negative");
  return Status::Ok();
}

Status check_count_status(const std::string& status) {
  if (!status.empty() && !known_status(status)) {
    return Status::InvalidArgument("unknown job status '" + status + "'");
  }
  return Status::Ok();
}

Status check_study_list_query(const StudyListQuery& query) {
  if (query.limit < 1 || query.limit > 1000) {
    return Status::InvalidArgument("limit must be 1..1000, not " + std::to_string(query.limit));
  }
  if (query.before_id < 0) return Status::InvalidArgument("before_id must not be negative");
  return Status::Ok();
}

Status check_purge(const std::string& finished_before, int limit) {
  if (finished_before.empty()) return Status::InvalidArgument("the time stamp must not be empty");
  if (limit < 1 || limit > 10000) return Status::InvalidArgument("limit must be in 1..10000");
  return Status::Ok();
}

Status check_admission_limits(int64_t max_accepted, int64_t max_owner_active) {
  if (max_accepted < 0 || max_owner_active < 0) {
    return Status::InvalidArgument("admission limits must not be negative");
  }
  return Status::Ok();
}

Status check_requeue(const std::string& now, int max_attempts) {
  if (now.empty()) return Status::InvalidArgument("the time stamp must not be empty");
  if (max_attempts < 0) return Status::InvalidArgument("max_attempts must not be negative");
  return Status::Ok();
}

Status check_submission(const NewJob& job) {
  return check_admission_limits(job.max_accepted, job.max_owner_active);
}

Status check_submission(const NewStudy& study) {
  if (study.jobs.empty()) return Status::InvalidArgument("a study needs at least one job");
  return check_admission_limits(study.max_accepted, study.max_owner_active);
}

int64_t jobs_added(const NewJob&) {
  return 1;
}

int64_t jobs_added(const NewStudy& study) {
  return static_cast<int64_t>(study.jobs.size());
}

int64_t refused_count(const NewJob&, int64_t counted) {
  return counted;
}

int64_t refused_count(const NewStudy& study, int64_t counted) {
  return counted + jobs_added(study);
}

Admission admission_for(int64_t accepted, int64_t owner_active, int64_t adding,
                        int64_t max_accepted, int64_t max_owner_active, int64_t* counted) {
  if (max_accepted > 0 && accepted + adding > max_accepted) {
    *counted = accepted;
    return Admission::kQueueFull;
  }
  if (max_owner_active > 0 && owner_active + adding > max_owner_active) {
    *counted = owner_active;
    return Admission::kQuotaExceeded;
  }
  return Admission::kAdmitted;
}

Status idempotency_conflict(const std::string& key, const std::string& holder) {
  return Status::FailedPrecondition("the idempotency key '" + key +
                                    "' was already used with another request (" + holder + ")");
}

Status lease_lost(int64_t id, const std::string& owner, const std::optional<JobRecord>& job) {
  if (!job) return Status::NotFound(job_name(id) + " not found");
  if (job->status != kRunning) {
    return Status::FailedPrecondition(job_name(id) + " is " + job->status +
                                      ", not running: the lease of '" + owner + "' is gone");
  }
  return Status::FailedPrecondition(job_name(id) + " is leased to '" + job->lease_owner +
                                    "', not to '" + owner + "'");
}

Status no_result(int64_t id, const std::optional<JobRecord>& job) {
  if (!job) return Status::NotFound(job_name(id) + " not found");
  return Status::NotFound(job_name(id) + " has no result (it is " + job->status + ")");
}

std::vector<unsigned char> encode_doubles(const std::vector<double>& values) {
  std::vector<unsigned char> out(values.size() * 8);
  if constexpr (std::endian::native == std::endian::little) {
    if (!values.empty()) std::memcpy(out.data(), values.data(), out.size());
  } else {
    for (size_t i = 0; i < values.size(); ++i) {
      const auto bits = std::bit_cast<uint64_t>(values[i]);
      for (size_t b = 0; b < 8; ++b) out[8 * i + b] = static_cast<unsigned char>(bits >> (8 * b));
    }
  }
  return out;
}

std::vector<double> decode_doubles(const unsigned char* p, size_t n) {
  std::vector<double> out(n / 8);
  if (out.empty()) return out;
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(out.data(), p, out.size() * 8);
  } else {
    for (size_t i = 0; i < out.size(); ++i) {
      uint64_t bits = 0;
      for (size_t b = 0; b < 8; ++b) bits |= static_cast<uint64_t>(p[8 * i + b]) << (8 * b);
      out[i] = std::bit_cast<double>(bits);
    }
  }
  return out;
}

}  // namespace icedem::storage::common
