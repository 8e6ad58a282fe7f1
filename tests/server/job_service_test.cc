// JobService against a store that fails on demand (a wrapper of the real SQLite
// store): a result that cannot be written is retried, and if it still cannot be
// written the job is requeued once its lease expires and runs again. Never lost.
#include "server/job_service.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "server/api_routes.h"
#include "server/clock.h"
#include "server/cost_check.h"
#include "storage/sqlite_job_store.h"
#include "support/temp_dir.h"

namespace icedem::server {
namespace {

const char* const kSmallJob =
    R"({"type": "moored", "duration_s": 20, "output": {"frames": 1},
        "ice": {"field_length_m": 300, "field_width_m": 300}})";

// Forwards to a real store; complete() fails with Unavailable ("disk full") while
// `failures_left` is positive.
class FaultyStore : public storage::JobStore {
 public:
  explicit FaultyStore(storage::JobStore* real) : real_(real) {}
  std::atomic<int> failures_left{0};
  std::atomic<int> complete_calls{0};

  Result<storage::CreateOutcome> create(const storage::NewJob& job) override {
    return real_->create(job);
  }
  Result<storage::JobRecord> get(int64_t id) override { return real_->get(id); }
  Result<storage::ListPage> list(const storage::ListQuery& q) override { return real_->list(q); }
  Result<int64_t> count(const std::string& status) override { return real_->count(status); }
  Result<std::optional<storage::JobRecord>> claim(const std::string& owner, const std::string& now,
                                                  const std::string& expiry) override {
    return real_->claim(owner, now, expiry);
  }
  Status update_progress(int64_t id, const std::string& owner, double progress,
                         const std::string& message, const std::string& expiry) override {
    return real_->update_progress(id, owner, progress, message, expiry);
  }
  Status renew_lease(int64_t id, const std::string& owner, const std::string& expiry) override {
    return real_->renew_lease(id, owner, expiry);
  }
  Status complete(int64_t id, const std::string& owner, const storage::JobResult& result,
                  const std::string& now) override {
    ++complete_calls;
    if (failures_left.fetch_sub(1) > 0) return Status::Unavailable("disk I/O error (injected)");
    return real_->complete(id, owner, result, now);
  }
  Status fail(int64_t id, const std::string& owner, const std::string& problem,
              const std::string& message, const std::string& now) override {
    return real_->fail(id, owner, problem, message, now);
  }
  Result<storage::JobRecord> dismiss(int64_t id, const std::string& now) override {
    return real_->dismiss(id, now);
  }
  Result<int> requeue_abandoned(const std::string& live, const std::string& now,
                                int max_attempts) override {
    return real_->requeue_abandoned(live, now, max_attempts);
  }
  Result<int> requeue_expired(const std::string& now, int max_attempts) override {
    return real_->requeue_expired(now, max_attempts);
  }
  Result<int> release(const std::string& owner) override { return real_->release(owner); }
  Result<int> purge_finished(const std::string& before, int limit) override {
    return real_->purge_finished(before, limit);
  }
  Result<std::string> summary(int64_t id) override { return real_->summary(id); }
  Result<std::vector<storage::StoredChannel>> series(int64_t id) override {
    return real_->series(id);
  }
  Result<std::string> frame(int64_t id, int index) override {
    if (frames_fail) return Status::Unavailable("database is locked (injected)");
    return real_->frame(id, index);
  }
  Result<std::string> frame_slice(int64_t id, int index, int64_t offset_bytes,
                                  int64_t max_bytes) override {
    if (frames_fail) return Status::Unavailable("database is locked (injected)");
    return real_->frame_slice(id, index, offset_bytes, max_bytes);
  }
  Result<int> frame_count(int64_t id) override {
    if (frame_count_fails) return Status::Internal("database disk image is malformed (injected)");
    return real_->frame_count(id);
  }
  Result<storage::StudyCreateOutcome> create_study(const storage::NewStudy& study) override {
    return real_->create_study(study);
  }
  Result<storage::StudyRecord> get_study(int64_t id) override { return real_->get_study(id); }
  Result<storage::StudyListPage> list_studies(const storage::StudyListQuery& q) override {
    return real_->list_studies(q);
  }
  Result<std::vector<storage::StudyJobRow>> study_jobs(int64_t id) override {
    return real_->study_jobs(id);
  }
  Result<std::vector<int64_t>> dismiss_study(int64_t id, const std::string& now) override {
    return real_->dismiss_study(id, now);
  }
  // frame() / frame_count() fail while these are set.
  std::atomic<bool> frames_fail{false};
  std::atomic<bool> frame_count_fails{false};

 private:
  storage::JobStore* real_;
};

class JobServiceFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = icedem::test::fresh_temp_dir("icedem-jobservice");
    auto store = storage::SqliteJobStore::Open((dir_ / "jobs.db").string());
    ASSERT_TRUE(store.ok()) << store.status().message();
    real_ = std::move(*store);
    faulty_ = std::make_unique<FaultyStore>(real_.get());
  }
  void TearDown() override {
    faulty_.reset();
    real_.reset();
    std::filesystem::remove_all(dir_);
  }
  // Submits kSmallJob and waits for it to end; returns its final record.
  storage::JobRecord run_one(JobService& jobs) {
    SubmitResult submitted = jobs.submit(kSmallJob, "");
    EXPECT_TRUE(submitted.job.has_value());
    if (!submitted.job) return {};
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (std::chrono::steady_clock::now() < deadline) {
      Result<storage::JobRecord> j = real_->get(submitted.job->id);
      if (j.ok() && (j->status == storage::kSuccessful || j->status == storage::kFailed)) return *j;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "job " << submitted.job->id << " did not end";
    return {};
  }
  struct Recovery {
    int attempts;        // runs of the job
    int complete_calls;  // result writes tried, failed ones included
    int requeued;        // by the service's lease sweep
  };
  // Runs kSmallJob on a service with `options` while the store fails the first
  // `failures` result writes: the job must end successful, as `expected` says, with its
  // summary stored.
  void expect_recovery(const JobServiceOptions& options, int failures, const Recovery& expected) {
    JobService jobs(faulty_.get(), &clock_, options);
    ASSERT_TRUE(jobs.start().ok());
    faulty_->failures_left = failures;
    const storage::JobRecord job = run_one(jobs);
    EXPECT_EQ(job.status, storage::kSuccessful);
    EXPECT_EQ(job.attempts, expected.attempts);
    EXPECT_EQ(faulty_->complete_calls.load(), expected.complete_calls);
    EXPECT_TRUE(real_->summary(job.id).ok());
    EXPECT_EQ(jobs.metrics().requeued, expected.requeued);
  }

  std::filesystem::path dir_;
  RealClock clock_;
  std::unique_ptr<storage::JobStore> real_;
  std::unique_ptr<FaultyStore> faulty_;
};

TEST_F(JobServiceFaults, AResultWriteThatFailsOnceIsRetried) {
  JobServiceOptions options;
  options.workers = 1;
  // The same run, written on the second try.
  expect_recovery(options, 1, {.attempts = 1, .complete_calls = 2, .requeued = 0});
}

TEST_F(JobServiceFaults, AResultThatCannotBeWrittenRunsAgainAfterItsLease) {
  JobServiceOptions options;
  options.workers = 1;
  options.lease_s = 1.0;  // the maintenance sweep runs every 0.25 s
  options.write_retries = 2;
  // The first run's write and both its retries fail: requeued when the lease expired,
  // then run again.
  expect_recovery(options, 3, {.attempts = 2, .complete_calls = 4, .requeued = 1});
}

TEST_F(JobServiceFaults, ARunningJobIsKeptByTheHeartbeatAloneAndNotRequeued) {
  // Progress writes are switched off after the first, so only the maintenance
  // thread's heartbeat (every 0.5 s) renews the 2 s lease; the job must stay ours for
  // many lease lengths.
  JobServiceOptions options;
  options.workers = 1;
  options.lease_s = 2.0;
  options.progress_interval_s = 1e9;
  options.max_job_memory_bytes = 4e9;  // the long series is the point here
  JobService jobs(faulty_.get(), &clock_, options);
  ASSERT_TRUE(jobs.start().ok());
  SubmitResult submitted = jobs.submit(R"({"type": "moored", "duration_s": 900000})", "");
  ASSERT_TRUE(submitted.job.has_value());
  std::this_thread::sleep_for(std::chrono::seconds(6));
  Result<storage::JobRecord> j = real_->get(submitted.job->id);
  ASSERT_TRUE(j.ok());
  EXPECT_EQ(j->status, storage::kRunning);
  EXPECT_EQ(j->attempts, 1);
  EXPECT_EQ(jobs.metrics().requeued, 0);
  ASSERT_TRUE(jobs.cancel(submitted.job->id).ok());
}

// ---- cost limits ----

TEST_F(JobServiceFaults, SubmitRefusesJobsOverEachCostLimitWithTheFigureAndTheLimit) {
  JobServiceOptions options;
  options.workers = 1;
  options.max_job_memory_bytes = 2e9;
  options.max_series_samples = 1e5;
  JobService jobs(faulty_.get(), &clock_, options);
  struct Case {
    const char* body;
    const char* figure;
  };
  const Case cases[] = {
      // 1000 frames of a 6 km field of 10 m floes (grew to 5.4 GB before bad_alloc).
      {R"({"type":"moored","duration_s":20,"ice":{"concentration":0.9,"mean_floe_size_m":10,
           "field_length_m":6000,"field_width_m":300},"output":{"interval_s":1,"frames":1000}})",
       "peak memory"},
      // A 1e7 m field, a feather-light iceberg, a million seconds of series.
      {R"({"type":"moored","duration_s":20,"ice":{"field_length_m":1e7,"field_width_m":300}})",
       "peak memory"},
      {R"({"type":"towed","tow":{"iceberg_density_kg_m3":1e-12}})", "cost"},
      {R"({"type":"moored","duration_s":1e6,"ice":{"field_length_m":300,"field_width_m":300}})",
       "series length"},
      // An interval below the step still asks for a row every interval (interpolated):
      // 200,001 rows from 2000 s at 0.01 s with a step of about 0.1 s (below 1e-6 s
      // the validator refuses the interval instead).
      {R"({"type":"moored","duration_s":2000,"ice":{"field_length_m":300,"field_width_m":300},
           "output":{"interval_s":0.01}})",
       "series length"},
  };
  for (const Case& c : cases) {
    SubmitResult r = jobs.submit(c.body, "");
    ASSERT_TRUE(r.problem.has_value()) << c.body;
    EXPECT_EQ(r.problem->status, 422) << c.body;
    EXPECT_EQ(r.problem->slug, "too-costly") << c.body;
    EXPECT_NE(r.problem->detail.find(std::string("estimated ") + c.figure), std::string::npos)
        << r.problem->detail;
    EXPECT_NE(r.problem->detail.find("limit of"), std::string::npos) << r.problem->detail;
  }
  Result<int64_t> stored = real_->count("");
  ASSERT_TRUE(stored.ok());
  EXPECT_EQ(*stored, 0);
  EXPECT_FALSE(jobs.submit(kSmallJob, "").problem.has_value());
}

TEST(CostCheck, AScenarioWhoseCostCannotBeEstimatedIsRefused) {
  Scenario s;
  s.ice.floes_m.push_back({{-100.0, 0.0}, {-90.0, 0.0}, {-80.0, 0.0}});  // no area
  const std::optional<api::Problem> p = check_cost(s, CostLimits{});
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->status, 422);
  EXPECT_EQ(p->slug, "too-costly");
  EXPECT_NE(p->detail.find("cannot be estimated"), std::string::npos) << p->detail;
  Scenario fine;
  fine.ice.field_length_m = 300.0;
  CostEstimate e;
  EXPECT_FALSE(check_cost(fine, CostLimits{}, &e).has_value());
  EXPECT_GT(e.floe_steps, 0.0);
  EXPECT_FALSE(check_cost(fine, CostLimits{e.floe_steps, 1e12, 1e12}).has_value());
  EXPECT_TRUE(check_cost(fine, CostLimits{0.5 * e.floe_steps, 1e12, 1e12}).has_value());
  EXPECT_TRUE(check_cost(fine, CostLimits{1e30, 0.5 * e.memory_bytes, 1e12}).has_value());
  EXPECT_TRUE(check_cost(fine, CostLimits{1e30, 1e12, 0.5 * e.series_samples}).has_value());
}

// ---- cancellation within 1 s, whatever the phase (acceptance 2) ----

// A field whose generation alone takes many seconds (100 tessellations of ~8,000
// cells) and little memory.
const char* const kSlowFieldJob =
    R"({"type":"moored","duration_s":1,"output":{"frames":1},
        "ice":{"concentration":0.9,"mean_floe_size_m":20,"field_length_m":2000,
               "field_width_m":1000,"tessellations":100}})";

// Waits until job `id` has status `status` (up to `limit_s`); true when it has.
bool wait_for(storage::JobStore* store, int64_t id, const std::string& status, double limit_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (std::chrono::steady_clock::now() < deadline) {
    Result<storage::JobRecord> j = store->get(id);
    if (j.ok() && j->status == status) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST_F(JobServiceFaults, DismissingAJobDuringFieldGenerationFreesTheWorkerWithinASecond) {
  JobServiceOptions options;
  options.workers = 1;
  options.progress_interval_s = 0.05;  // the message tells the phase
  JobService jobs(faulty_.get(), &clock_, options);
  ASSERT_TRUE(jobs.start().ok());
  SubmitResult slow = jobs.submit(kSlowFieldJob, "");
  ASSERT_TRUE(slow.job.has_value()) << (slow.problem ? slow.problem->detail : "");
  SubmitResult next = jobs.submit(kSmallJob, "");
  ASSERT_TRUE(next.job.has_value());
  ASSERT_TRUE(wait_for(real_.get(), slow.job->id, storage::kRunning, 30.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // well into the generation
  EXPECT_NE(real_->get(slow.job->id)->message.find("generating"), std::string::npos);
  const auto cancelled_at = std::chrono::steady_clock::now();
  ASSERT_TRUE(jobs.cancel(slow.job->id).ok());
  // The one worker is free again when it claims the next job.
  const bool claimed = [&] {
    while (std::chrono::steady_clock::now() - cancelled_at < std::chrono::seconds(30)) {
      Result<storage::JobRecord> j = real_->get(next.job->id);
      if (j.ok() && j->status != storage::kAccepted) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
  }();
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - cancelled_at).count();
  ASSERT_TRUE(claimed);
  EXPECT_LT(waited, 1.0) << "the worker left the dismissed run after " << waited << " s";
  EXPECT_EQ(real_->get(slow.job->id)->status, storage::kDismissed);
  EXPECT_TRUE(wait_for(real_.get(), next.job->id, storage::kSuccessful, 120.0));
}

// Jobs running at once share --cores threads: with two cores, a job that may step on
// two gets both while it runs alone, and one each while two run (four threads on two
// cores would make both slower than one thread each; server/thread_shares.h).
TEST_F(JobServiceFaults, RunningJobsShareTheCores) {
  JobServiceOptions options;
  options.workers = 2;
  options.threads_per_job = 2;
  options.cores = 2;
  JobService jobs(faulty_.get(), &clock_, options);
  ASSERT_TRUE(jobs.start().ok());
  std::string two_threads = kSlowFieldJob;
  two_threads.insert(1, R"("numerics":{"threads":2},)");
  SubmitResult first = jobs.submit(two_threads, "");
  ASSERT_TRUE(first.job.has_value()) << (first.problem ? first.problem->detail : "");
  // A job is running (in the store) a moment before its pool joins the sharing.
  const auto sharing = [&](size_t running) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (jobs.jobs_sharing_threads() != running && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return jobs.jobs_sharing_threads() == running;
  };
  ASSERT_TRUE(sharing(1));
  EXPECT_EQ(jobs.job_threads(), 2u);
  SubmitResult second = jobs.submit(two_threads, "");
  ASSERT_TRUE(second.job.has_value());
  ASSERT_TRUE(sharing(2));
  EXPECT_EQ(jobs.job_threads(), 2u);  // one each (not 2 + 2)
  ASSERT_TRUE(jobs.cancel(first.job->id).ok());
  ASSERT_TRUE(jobs.cancel(second.job->id).ok());
}

TEST_F(JobServiceFaults, StopDuringFieldGenerationReturnsWithinASecondAndCountsNoAttempt) {
  JobServiceOptions options;
  options.workers = 1;
  options.progress_interval_s = 0.05;
  JobService jobs(faulty_.get(), &clock_, options);
  ASSERT_TRUE(jobs.start().ok());
  SubmitResult slow = jobs.submit(kSlowFieldJob, "");
  ASSERT_TRUE(slow.job.has_value());
  ASSERT_TRUE(wait_for(real_.get(), slow.job->id, storage::kRunning, 30.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_NE(real_->get(slow.job->id)->message.find("generating"), std::string::npos);
  const auto t0 = std::chrono::steady_clock::now();
  jobs.stop();
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(waited, 1.0) << "stop() took " << waited << " s";
  // Released: back in the queue, its claim not counted.
  const storage::JobRecord j = *real_->get(slow.job->id);
  EXPECT_EQ(j.status, storage::kAccepted);
  EXPECT_EQ(j.attempts, 0);
  EXPECT_EQ(j.lease_owner, "");
}

// ---- poison jobs ----

TEST_F(JobServiceFaults, AJobWhoseProcessDiedMaxAttemptsTimesIsFailedAtStart) {
  storage::NewJob job;
  job.scenario_json = "{}";
  job.created = "2026-12-13T00:00:00.000Z";
  Result<storage::CreateOutcome> created = real_->create(job);
  ASSERT_TRUE(created.ok());
  const int64_t id = created->job.id;
  // Two dead processes claimed it and were requeued by the next start; the third
  // died too.
  for (int k = 1; k <= 3; ++k) {
    auto c = real_->claim("dead-" + std::to_string(k), "2026-12-13T00:00:01.000Z",
                          "2099-01-01T00:00:00.000Z");
    ASSERT_TRUE(c.ok() && c->has_value());
    if (k < 3) {
      ASSERT_TRUE(real_->requeue_abandoned("next", "2026-12-13T00:00:02.000Z", 0).ok());
    }
  }
  JobServiceOptions options;
  options.workers = 1;
  options.max_attempts = 3;
  JobService jobs(faulty_.get(), &clock_, options);
  ASSERT_TRUE(jobs.start().ok());
  const storage::JobRecord j = *real_->get(id);
  EXPECT_EQ(j.status, storage::kFailed);
  EXPECT_EQ(j.attempts, 3);
  EXPECT_NE(j.message.find("3 attempts"), std::string::npos) << j.message;
  EXPECT_NE(j.problem_json.find("attempts-exhausted"), std::string::npos) << j.problem_json;
}

TEST_F(JobServiceFaults, UnderMaxAttemptsADeadProcessesJobRunsAgain) {
  storage::NewJob job;
  job.scenario_json = "{}";  // the defaults would run long; fail fast instead: see below
  job.created = "2026-12-13T00:00:00.000Z";
  Result<storage::CreateOutcome> created = real_->create(job);
  ASSERT_TRUE(created.ok());
  auto c = real_->claim("dead-1", "2026-12-13T00:00:01.000Z", "2099-01-01T00:00:00.000Z");
  ASSERT_TRUE(c.ok() && c->has_value());
  JobServiceOptions options;
  options.workers = 1;
  options.max_attempts = 3;
  JobService jobs(faulty_.get(), &clock_, options);
  ASSERT_TRUE(jobs.start().ok());
  // Requeued and claimed again by this process (the "{}" scenario then fails as
  // invalid, which is a finished job, not an attempt left hanging).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  storage::JobRecord j;
  while (std::chrono::steady_clock::now() < deadline) {
    j = *real_->get(created->job.id);
    if (j.attempts == 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(j.attempts, 2);
  EXPECT_EQ(j.message.find("attempts:"), std::string::npos) << j.message;
  jobs.stop();
}

}  // namespace
}  // namespace icedem::server

namespace icedem::server {
namespace {

// The status code and the problem's type of one GET through the whole HTTP pipeline.
std::pair<int, std::string> get_problem(HttpService& http, const std::string& path) {
  const std::string out = http.handle_bytes(
      "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  const int status = out.size() > 12 ? std::stoi(out.substr(9, 3)) : 0;
  const size_t body = out.find("\r\n\r\n");
  const auto j = nlohmann::json::parse(
      out.substr(body == std::string::npos ? out.size() : body + 4), nullptr, false);
  std::string type = j.is_object() && j.contains("type") ? j["type"].get<std::string>() : "";
  EXPECT_EQ(out.find("injected"), std::string::npos) << "the store's own words leaked: " << out;
  return {status, type};
}

}  // namespace

// A frame the store cannot read is the store's failure (503 or 500, as on the other
// result routes), not a 404 that tells the client the job has no such frame.
TEST_F(JobServiceFaults, AFrameTheStoreCannotReadIsNot404) {
  JobServiceOptions options;
  options.workers = 1;
  JobService jobs(faulty_.get(), &clock_, options);
  ASSERT_TRUE(jobs.start().ok());
  const storage::JobRecord job = run_one(jobs);
  ASSERT_EQ(job.status, storage::kSuccessful);
  std::ostringstream log;
  ServiceOptions http_options;
  http_options.access_log = false;
  HttpService http(http_options, log);
  install_api_routes(http, jobs);
  const std::string frames = "/v1/jobs/" + std::to_string(job.id) + "/frames/";
  // kSmallJob asks for one frame: 0 is there, 1 is truly absent.
  EXPECT_EQ(get_problem(http, frames + "0.svg").first, 200);
  EXPECT_EQ(get_problem(http, frames + "1.svg"),
            std::make_pair(404, std::string("/problems/not-found")));
  faulty_->frames_fail = true;
  EXPECT_EQ(get_problem(http, frames + "0.svg"),
            std::make_pair(503, std::string("/problems/unavailable")));
  faulty_->frames_fail = false;
  faulty_->frame_count_fails = true;
  EXPECT_EQ(get_problem(http, frames + "1.svg"),
            std::make_pair(500, std::string("/problems/internal-error")));
  jobs.stop();
}

}  // namespace icedem::server
