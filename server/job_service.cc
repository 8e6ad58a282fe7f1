#include "server/job_service.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "api/field_paths.h"
#include "api/result_json.h"
#include "api/scenario_json.h"
#include "api/study_json.h"
#include "core/run.h"
#include "core/threads/thread_pool.h"
#include "server/cost_check.h"

namespace icedem::server {

namespace {

// FNV-1a over the canonical JSON text: the same request, however formatted, hashes alike.
std::string request_hash(const nlohmann::json& body) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : body.dump()) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// The answer to a store that refused to create: the key was used with another request
// (the store's message quotes the whole key: said again with an excerpt only), or
// the store failed (its words go to the log only).
api::Problem create_failure(const Status& status, const std::string& idempotency_key,
                            std::string* cause) {
  if (status.code() == StatusCode::kFailedPrecondition) {
    return api::Problem{422,
                        "idempotency-key-reused",
                        "Idempotency key reused",
                        "the Idempotency-Key '" + api::excerpt(idempotency_key) +
                            "' was already used with another request",
                        {}};
  }
  *cause = api::status_text(status);
  return api::from_status(status);
}

// True when the request parsed; else its problem (400 or 422: `problem(parsed)`) into
// *out.
template <typename Parsed>
bool parsed_ok(const Parsed& parsed, api::Problem (*problem)(const Parsed&), Submission* out) {
  if (parsed.ok()) return true;
  out->problem = problem(parsed);
  return false;
}

// 503 queue-full or 429 quota-exceeded for a refused job or, with `study_jobs` > 0, a
// study of that many jobs, with what was counted (the queue's jobs, or the submitter's).
api::Problem admission_problem(storage::Admission admission, int64_t counted,
                               const Principal& submitter, size_t study_jobs, int max_queue) {
  const std::string c = std::to_string(counted), n = std::to_string(study_jobs);
  if (admission == storage::Admission::kQueueFull) {
    return api::Problem{503,
                        "queue-full",
                        "Queue full",
                        study_jobs == 0 ? "the queue holds " + c + " jobs; try again later"
                                        : "the study's " + n + " jobs would make the queue " + c +
                                              " jobs, more than its " + std::to_string(max_queue) +
                                              "; try again later",
                        {}};
  }
  return api::Problem{429,
                      "quota-exceeded",
                      "Quota exceeded",
                      study_jobs == 0
                          ? "'" + submitter.name + "' has " + c +
                                " accepted or running jobs, its limit (max_queued); submit more "
                                "when some have finished, or dismiss some"
                          : "the study's " + n + " jobs would give '" + submitter.name + "' " + c +
                                " accepted or running jobs, more than its limit (max_queued)",
                      {}};
}

// The store's answer to a submission's insert: true when it took it (or had it stored
// already: out->replayed); else the problem into *out, a failure (create_failure) or a
// refusal (admission_problem, with a Retry-After).
template <typename Outcome>
bool taken(const Result<Outcome>& created, const std::string& idempotency_key,
           const Principal& submitter, size_t study_jobs, int max_queue, Submission* out) {
  if (!created.ok()) {
    out->problem = create_failure(created.status(), idempotency_key, &out->cause);
    return false;
  }
  if (created->admission != storage::Admission::kAdmitted) {
    out->problem =
        admission_problem(created->admission, created->counted, submitter, study_jobs, max_queue);
    out->retry_after_s = 30;
    return false;
  }
  out->replayed = created->replayed;
  return true;
}

// What a job and a study are stored with alike: the request's identity (for the
// idempotency key's conflict check) and the admission limits. The queue cap and the
// submitter's quota are checked by the store in the insert's own transaction: checked
// here first, racing submissions would overshoot them.
template <typename NewRow>
void set_submission(NewRow* row, const nlohmann::json& request, const std::string& idempotency_key,
                    const Principal& submitter, std::string created, int max_queue) {
  row->idempotency_key = idempotency_key;
  row->request_hash = request_hash(request);
  row->created = std::move(created);
  row->submitted_by = submitter.name;
  row->max_accepted = max_queue;
  row->max_owner_active = submitter.max_queued;
}

// Forwards progress to the store at most every `interval` seconds (renewing the lease)
// and turns a dismissal or a lost lease into a cancellation.
class StoreObserver : public RunObserver {
 public:
  StoreObserver(storage::JobStore* store, Clock* clock, int64_t id, std::string owner,
                double interval, double lease_s, std::shared_ptr<std::atomic<bool>> cancel)
      : store_(store),
        clock_(clock),
        id_(id),
        owner_(std::move(owner)),
        interval_(interval),
        lease_s_(lease_s),
        cancel_(std::move(cancel)) {}
  bool on_progress(double fraction, const std::string& message) override {
    if (cancel_->load()) return false;
    const double now = clock_->monotonic_s();
    if (now - last_ < interval_) return true;
    last_ = now;
    const auto expiry =
        clock_->now() + std::chrono::milliseconds(static_cast<int64_t>(lease_s_ * 1000));
    const Status s = store_->update_progress(id_, owner_, fraction, message, iso8601(expiry));
    if (s.code() == StatusCode::kFailedPrecondition) return false;  // dismissed, or lease lost
    return !cancel_->load();
  }

 private:
  storage::JobStore* store_;
  Clock* clock_;
  int64_t id_;
  std::string owner_;
  double interval_, lease_s_;
  double last_ = -1e300;
  std::shared_ptr<std::atomic<bool>> cancel_;
};

}  // namespace

JobService::JobService(storage::JobStore* store, Clock* clock, JobServiceOptions options)
    : store_(store),
      clock_(clock),
      options_(std::move(options)),
      shares_(options_.cores > 0 ? static_cast<size_t>(options_.cores)
                                 : std::max(1u, std::thread::hardware_concurrency())) {
  if (options_.owner.empty()) {
    options_.owner = "icedem-" + std::to_string(clock_->now().time_since_epoch().count());
  }
}

JobService::~JobService() {
  stop();
}

std::string JobService::stamp(double offset_s) {
  return iso8601(clock_->now() + std::chrono::milliseconds(static_cast<int64_t>(offset_s * 1000)));
}

Status JobService::start() {
  // Alone on its store, every other owner's running job is a dead process's; on a
  // store shared by several servers it is most likely a live one's, so only expired
  // leases are taken (the maintenance loop goes on doing so).
  const int max_attempts = std::max(1, options_.max_attempts);
  Result<int> requeued = store_->shared_by_servers()
                             ? store_->requeue_expired(stamp(), max_attempts)
                             : store_->requeue_abandoned(options_.owner, stamp(), max_attempts);
  if (!requeued.ok()) return requeued.status();
  for (int k = 0; k < options_.workers; ++k) threads_.emplace_back([this] { worker_loop(); });
  threads_.emplace_back([this] { maintenance_loop(); });
  return Status::Ok();
}

void JobService::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
    for (auto& [id, flag] : running_) flag->store(true);
  }
  wake_.notify_all();
  maintenance_wake_.notify_all();
  const bool joined = !threads_.empty();
  for (auto& t : threads_) t.join();
  threads_.clear();
  // The cancelled runs go back to the queue now, their claims not counted: a graceful
  // stop is no attempt (if this write fails, the next start requeues them, counted).
  if (joined) (void)store_->release(options_.owner);
}

SubmitResult JobService::submit(const std::string& body, const std::string& idempotency_key,
                                const Principal& submitter) {
  SubmitResult out;
  // 400 malformed-json for bytes that are not JSON we accept, 422 invalid-scenario
  // for fields (api::parse_scenario_body is the one parser of request bodies).
  const api::ParsedScenario parsed = api::parse_scenario_body(body);
  if (!parsed_ok(parsed, api::scenario_problem, &out)) return out;
  if (auto costly = check_cost(parsed.scenario, cost_limits())) {
    out.problem = std::move(*costly);
    return out;
  }
  storage::NewJob job;
  job.scenario_json = parsed.resolved.dump();
  set_submission(&job, parsed.request, idempotency_key, submitter, stamp(), options_.max_queue);
  Result<storage::CreateOutcome> created = store_->create(job);
  if (!taken(created, idempotency_key, submitter, 0, options_.max_queue, &out)) return out;
  out.job = created->job;
  wake_.notify_one();
  return out;
}

StudySubmitResult JobService::submit_study(const std::string& body,
                                           const std::string& idempotency_key,
                                           const Principal& submitter) {
  StudySubmitResult out;
  const api::ParsedStudy parsed = api::parse_study_body(body);
  if (!parsed_ok(parsed, api::study_problem, &out)) return out;
  // Each job is held to a job's limits; the first that is over them names its point.
  for (const api::StudyJobSpec& job : parsed.jobs) {
    if (auto costly = check_cost(job.scenario, cost_limits())) {
      costly->detail = "point " + std::to_string(job.point) + " (seed " + std::to_string(job.seed) +
                       "): " + costly->detail;
      out.problem = std::move(*costly);
      return out;
    }
  }
  storage::NewStudy study;
  study.name = parsed.name;
  study.tags_json = nlohmann::json(parsed.tags).dump();
  study.request_json = parsed.resolved.dump();
  set_submission(&study, parsed.request, idempotency_key, submitter, stamp(), options_.max_queue);
  // The queue hands out the oldest job first, so the study's jobs are stored costliest
  // first (by the cost estimate, ties in the study's order): the long runs start at
  // once and the short ones fill in around them, instead of one long run left at the
  // end holding one worker while the others idle. Each job keeps its point; the
  // results are grouped by point whatever the order.
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t k = 0; k < parsed.jobs.size(); ++k) {
    Result<CostEstimate> cost = estimate_cost(parsed.jobs[k].scenario);
    order.push_back({cost.ok() ? cost->floe_steps : 0.0, k});
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [cost, k] : order) {
    const api::StudyJobSpec& job = parsed.jobs[k];
    study.jobs.push_back({job.resolved.dump(), static_cast<int64_t>(job.point)});
  }
  Result<storage::StudyCreateOutcome> created = store_->create_study(study);
  if (!taken(created, idempotency_key, submitter, parsed.jobs.size(), options_.max_queue, &out)) {
    return out;
  }
  out.study = created->study;
  wake_.notify_all();
  return out;
}

Result<std::vector<int64_t>> JobService::cancel_study(int64_t id) {
  Result<std::vector<int64_t>> ids = store_->dismiss_study(id, stamp());
  if (!ids.ok()) return ids;
  std::lock_guard<std::mutex> lock(mutex_);
  for (int64_t job : *ids) {
    const auto it = running_.find(job);
    if (it != running_.end()) it->second->store(true);
  }
  return ids;
}

Result<storage::JobRecord> JobService::cancel(int64_t id) {
  Result<storage::JobRecord> job = store_->dismiss(id, stamp());
  if (!job.ok()) return job;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = running_.find(id);
  if (it != running_.end()) it->second->store(true);
  return job;
}

JobMetrics JobService::metrics() {
  std::lock_guard<std::mutex> lock(mutex_);
  return metrics_;
}

void JobService::worker_loop() {
  while (true) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) return;
    }
    const std::string expiry = stamp(options_.lease_s);
    Result<std::optional<storage::JobRecord>> claimed =
        store_->claim(options_.owner, stamp(), expiry);
    if (claimed.ok() && claimed->has_value()) {
      run_job(**claimed);
      continue;
    }
    // Nothing to do (or the store is busy): sleep until woken, or poll again in 1 s
    // for jobs another process may have queued.
    std::unique_lock<std::mutex> lock(mutex_);
    if (stopping_) return;
    wake_.wait_for(lock, std::chrono::seconds(1));
  }
}

void JobService::maintenance_loop() {
  double interval_s = options_.lease_s / 4.0;
  if (options_.retain_s > 0.0) interval_s = std::min(interval_s, options_.retain_s / 20.0);
  interval_s = std::clamp(interval_s, 0.05, 600.0);
  constexpr int kBatch = 500;  // jobs per purge transaction: the write lock is held briefly
  while (true) {
    // A failing store call is tried again at the next sweep; the workers meet the
    // store's health anyway.
    // Heartbeat first: the leases of this process's runs are renewed here whatever
    // their progress writes do (a big field's set-up, or 200 slow steps, can take
    // longer than a lease), so only a run whose worker gave up can expire.
    std::vector<int64_t> live;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& [id, flag] : running_) live.push_back(id);
    }
    for (const int64_t id : live)
      (void)store_->renew_lease(id, options_.owner, stamp(options_.lease_s));
    if (Result<int> requeued = store_->requeue_expired(stamp(), std::max(1, options_.max_attempts));
        requeued.ok() && *requeued > 0) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        metrics_.requeued += *requeued;
      }
      wake_.notify_all();
    }
    while (options_.retain_s > 0.0) {
      Result<int> purged = store_->purge_finished(stamp(-options_.retain_s), kBatch);
      if (!purged.ok() || *purged == 0) break;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        metrics_.purged += *purged;
        if (stopping_) return;
      }
      if (*purged < kBatch) break;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    if (stopping_) return;
    maintenance_wake_.wait_for(lock, std::chrono::duration<double>(interval_s));
    if (stopping_) return;
  }
}

Status JobService::write_with_retries(const std::function<Status()>& write) {
  Status s = write();
  double wait_s = 0.25;
  // Only Unavailable (disk full, I/O error, busy beyond the timeout) may pass; a lost
  // lease, a missing job or an internal error will not change by waiting.
  for (int k = 0; k < options_.write_retries && s.code() == StatusCode::kUnavailable; ++k) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      // When stopping, give up at once: the job stays running under our lease and
      // the next start requeues it.
      if (maintenance_wake_.wait_for(lock, std::chrono::duration<double>(wait_s),
                                     [this] { return stopping_; })) {
        break;
      }
    }
    wait_s *= 2.0;
    s = write();
  }
  return s;
}

void JobService::run_job(const storage::JobRecord& job) {
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;  // stays running under our owner: requeued at the next start
    running_[job.id] = cancel;
  }
  const double start = clock_->monotonic_s();
  // How the run ended, for the counters: `written` false means its final status could
  // not be stored (the job stays running and is requeued when its lease expires, so
  // the rerun is what counts); `cancelled` means dismissed, or stopping.
  auto finish = [&](bool ok, bool cancelled, bool written = true) {
    std::lock_guard<std::mutex> lock(mutex_);
    // Only our own entry: should the job ever have been requeued and claimed by another
    // worker meanwhile, its flag is that worker's.
    if (const auto it = running_.find(job.id); it != running_.end() && it->second == cancel) {
      running_.erase(it);
    }
    if (cancelled) {
      ++metrics_.cancelled;
      return;
    }
    if (!written) return;
    const double seconds = clock_->monotonic_s() - start;
    (ok ? metrics_.completed : metrics_.failed) += 1;
    metrics_.run_seconds_sum += seconds;
    ++metrics_.run_seconds_count;
    for (size_t b = 0; b < metrics_.run_seconds_bounds.size(); ++b) {
      if (seconds <= metrics_.run_seconds_bounds[b]) ++metrics_.run_seconds_buckets[b];
    }
  };

  const api::ParsedScenario parsed = api::parse_scenario_text(job.scenario_json);
  if (!parsed.ok()) {
    const api::Problem p = api::invalid_scenario_problem(parsed.errors);
    const Status written = write_with_retries(
        [&] { return store_->fail(job.id, options_.owner, p.body(), p.detail, stamp()); });
    finish(false, written.code() == StatusCode::kFailedPrecondition, written.ok());
    return;
  }
  StoreObserver observer(store_, clock_, job.id, options_.owner, options_.progress_interval_s,
                         options_.lease_s, cancel);
  ThreadPool pool(static_cast<size_t>(
      std::clamp(parsed.scenario.numerics.threads, 1, std::max(1, options_.threads_per_job))));
  // The pool steps on its share of the cores while the run lasts (none after it).
  Result<RunResult> result = [&] {
    const ThreadShares::Member share = shares_.join(&pool);
    return run_scenario(parsed.scenario, &observer, &pool);
  }();
  const double wall = clock_->monotonic_s() - start;
  if (!result.ok()) {
    if (result.status().code() == StatusCode::kCancelled) {
      finish(false, true);  // dismissed (the store says so) or stopping (requeued later)
      return;
    }
    api::Problem p = api::from_status(result.status());
    p.detail = api::status_text(result.status());  // the core's own words, no library text
    p.slug = "run-failed";
    p.title = "The simulation failed";
    const Status written = write_with_retries(
        [&] { return store_->fail(job.id, options_.owner, p.body(), p.detail, stamp()); });
    finish(false, written.code() == StatusCode::kFailedPrecondition, written.ok());
    return;
  }
  storage::JobResult stored;
  stored.summary_json = api::summary_to_json(result->summary, parsed.scenario.type, wall).dump();
  for (size_t c = 0; c < result->series.channels.size(); ++c) {
    stored.series.push_back({result->series.channels[c], std::move(result->series.columns[c])});
  }
  for (const Frame& f : result->frames) {
    if (cancel->load()) {  // assembling many frames takes a while: a dismissal bites here too
      finish(false, true);
      return;
    }
    stored.frames_svg.push_back(api::frame_to_svg(f));
  }
  result->frames.clear();  // the SVG text is what is stored: free the outlines first
  result->frames.shrink_to_fit();
  // If every try fails the job stays running under its lease, and the maintenance
  // sweep requeues it once the lease has expired: it runs again (at least once).
  const Status s =
      write_with_retries([&] { return store_->complete(job.id, options_.owner, stored, stamp()); });
  finish(s.ok(), s.code() == StatusCode::kFailedPrecondition,
         s.ok() || s.code() == StatusCode::kFailedPrecondition);
}

}  // namespace icedem::server
