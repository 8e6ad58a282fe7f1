// The JobStore conformance suite: every promise of storage/job_store.h (docs/storage.md),
// checked against each backend (SQLite and PostgreSQL, support/store_backends.h) with
// the same expectations. What only one backend has (SQLite's file lock, its file
// checks and migrations from older files) is in sqlite_job_store_test.cc.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "support/store_backends.h"
#include "support/store_requests.h"
#include "support/store_time.h"

namespace icedem::storage {
namespace {

using test::at;
using test::Backend;
using test::by;
using test::new_job;
using test::new_study;
using test::small_result;

uint64_t bits(double v) {
  return std::bit_cast<uint64_t>(v);
}

using JobStoreConformance = test::JobStoreSuite;

TEST_P(JobStoreConformance, CreateAndGetRoundTrip) {
  NewJob j = new_job(R"({"type":"moored"})");
  j.created = at(5);
  auto c = store_->create(j);
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_FALSE(c->replayed);
  EXPECT_GT(c->job.id, 0);
  EXPECT_EQ(c->job.status, kAccepted);

  const JobRecord r = get(c->job.id);
  EXPECT_EQ(r.id, c->job.id);
  EXPECT_EQ(r.status, kAccepted);
  EXPECT_EQ(r.progress, 0.0);
  EXPECT_EQ(r.message, "");
  EXPECT_EQ(r.created, at(5));
  EXPECT_EQ(r.started, "");
  EXPECT_EQ(r.finished, "");
  EXPECT_EQ(r.scenario_json, R"({"type":"moored"})");
  EXPECT_EQ(r.problem_json, "");
  EXPECT_EQ(r.attempts, 0);
  EXPECT_EQ(r.lease_owner, "");

  const int64_t second = create();
  const int64_t third = create();
  EXPECT_GT(second, c->job.id);
  EXPECT_GT(third, second);

  auto missing = store_->get(third + 100);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
}

TEST_P(JobStoreConformance, ListsNewestFirstWithLimitCursorAndStatusFilter) {
  std::vector<int64_t> ids;
  for (int k = 0; k < 25; ++k) ids.push_back(create("{\"n\":" + std::to_string(k) + "}"));
  std::vector<int64_t> newest_first(ids.rbegin(), ids.rend());

  // Pages of 10, 10, 5 over all jobs.
  std::vector<int64_t> seen;
  std::vector<size_t> sizes;
  ListQuery q;
  q.limit = 10;
  for (int page = 0; page < 10; ++page) {
    auto p = store_->list(q);
    ASSERT_TRUE(p.ok()) << p.status().message();
    sizes.push_back(p->jobs.size());
    for (const JobRecord& j : p->jobs) seen.push_back(j.id);
    if (p->next_before_id == 0) break;
    EXPECT_EQ(p->next_before_id, p->jobs.back().id);
    q.before_id = p->next_before_id;
  }
  EXPECT_EQ(sizes, (std::vector<size_t>{10, 10, 5}));
  EXPECT_EQ(seen, newest_first);

  // Claim the 5 oldest: they are running, the other 20 accepted.
  for (int k = 0; k < 5; ++k) claim("w");
  EXPECT_EQ(count(""), 25);
  EXPECT_EQ(count(kRunning), 5);
  EXPECT_EQ(count(kAccepted), 20);
  EXPECT_EQ(count(kSuccessful), 0);

  ListQuery running;
  running.status = kRunning;
  running.limit = 5;  // exactly the number of rows: no next page
  auto r = store_->list(running);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->jobs.size(), 5u);
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(r->jobs[k].id, ids[4 - k]);
    EXPECT_EQ(r->jobs[k].status, kRunning);
  }
  EXPECT_EQ(r->next_before_id, 0);

  ListQuery accepted;
  accepted.status = kAccepted;
  accepted.limit = 3;
  accepted.before_id = ids[10];  // only ids[5..9] qualify
  const Page a = list_page(accepted);
  EXPECT_EQ(a.ids, (std::vector<int64_t>{ids[9], ids[8], ids[7]}));
  EXPECT_EQ(a.next_before_id, ids[7]);
  accepted.before_id = a.next_before_id;
  const Page rest = list_page(accepted);
  EXPECT_EQ(rest.ids, (std::vector<int64_t>{ids[6], ids[5]}));
  EXPECT_EQ(rest.next_before_id, 0);
}

TEST_P(JobStoreConformance, ListAndCountRejectBadArguments) {
  ListQuery q;
  q.limit = 0;
  EXPECT_EQ(store_->list(q).status().code(), StatusCode::kInvalidArgument);
  q.limit = 1001;
  EXPECT_EQ(store_->list(q).status().code(), StatusCode::kInvalidArgument);
  q.limit = 1000;
  EXPECT_TRUE(store_->list(q).ok());
  q.status = "finished";
  EXPECT_EQ(store_->list(q).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(store_->count("bogus").status().code(), StatusCode::kInvalidArgument);
  // A status with SQL in it is a value, not SQL.
  EXPECT_EQ(store_->count("accepted' OR '1'='1").status().code(), StatusCode::kInvalidArgument);
}

// ---- idempotency ----

TEST_P(JobStoreConformance, IdempotencyKeyReplaysOrConflicts) {
  auto first = store_->create(new_job("{\"a\":1}", "key-1", "hash-a"));
  ASSERT_TRUE(first.ok()) << first.status().message();
  EXPECT_FALSE(first->replayed);

  auto again = store_->create(new_job("{\"a\":1}", "key-1", "hash-a"));
  ASSERT_TRUE(again.ok()) << again.status().message();
  EXPECT_TRUE(again->replayed);
  EXPECT_EQ(again->job.id, first->job.id);
  EXPECT_EQ(again->job.scenario_json, "{\"a\":1}");

  auto other = store_->create(new_job("{\"a\":2}", "key-1", "hash-b"));
  ASSERT_FALSE(other.ok());
  EXPECT_EQ(other.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(other.status().message().find("already used with another request"), std::string::npos)
      << other.status().message();

  // A replay after the job moved on returns it as it is now.
  claim("w");
  auto later = store_->create(new_job("{\"a\":1}", "key-1", "hash-a"));
  ASSERT_TRUE(later.ok());
  EXPECT_TRUE(later->replayed);
  EXPECT_EQ(later->job.status, kRunning);

  auto other_key = store_->create(new_job("{\"a\":1}", "key-2", "hash-a"));
  ASSERT_TRUE(other_key.ok());
  EXPECT_FALSE(other_key->replayed);
  EXPECT_NE(other_key->job.id, first->job.id);

  // Without a key every request is a new job.
  std::set<int64_t> unkeyed;
  for (int k = 0; k < 3; ++k) {
    auto c = store_->create(new_job("{\"a\":1}", "", "hash-a"));
    ASSERT_TRUE(c.ok()) << c.status().message();
    EXPECT_FALSE(c->replayed);
    unkeyed.insert(c->job.id);
  }
  EXPECT_EQ(unkeyed.size(), 3u);
  EXPECT_EQ(count(""), 5);
}

TEST_P(JobStoreConformance, ConcurrentCreatesWithOneKeyMakeOneJob) {
  constexpr int kThreads = 8;
  std::vector<int64_t> ids(kThreads, 0);
  std::atomic<int> fresh{0}, errors{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      auto c = store_->create(new_job("{}", "same-key", "same-hash"));
      if (!c.ok()) {
        ++errors;
        return;
      }
      ids[static_cast<size_t>(t)] = c->job.id;
      if (!c->replayed) ++fresh;
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(fresh.load(), 1);
  EXPECT_EQ(std::set<int64_t>(ids.begin(), ids.end()).size(), 1u);
  EXPECT_EQ(count(""), 1);
}

// ---- claim ----

TEST_P(JobStoreConformance, ClaimIsFifoWithLeaseAndNulloptWhenEmpty) {
  const int64_t a = create(), b = create(), c = create();
  auto first = store_->claim("worker-1", at(10), at(130));
  ASSERT_TRUE(first.ok() && first->has_value());
  EXPECT_EQ((*first)->id, a);
  EXPECT_EQ((*first)->status, kRunning);
  EXPECT_EQ((*first)->attempts, 1);
  EXPECT_EQ((*first)->lease_owner, "worker-1");
  EXPECT_EQ((*first)->started, at(10));
  EXPECT_EQ(get(a).status, kRunning);

  EXPECT_EQ(claim("worker-2").id, b);
  EXPECT_EQ(claim("worker-1").id, c);
  auto empty = store_->claim("worker-1", at(11), at(131));
  ASSERT_TRUE(empty.ok()) << empty.status().message();
  EXPECT_FALSE(empty->has_value());

  EXPECT_EQ(store_->claim("", at(11), at(131)).status().code(), StatusCode::kInvalidArgument);
}

TEST_P(JobStoreConformance, ConcurrentClaimsHandEachJobOutExactlyOnce) {
  constexpr int kJobs = 200;
  constexpr int kThreads = 8;
  std::set<int64_t> created;
  for (int k = 0; k < kJobs; ++k) created.insert(create());

  std::mutex mu;
  std::vector<int64_t> claimed;
  std::atomic<int> errors{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      const std::string owner = std::to_string(t) + "-worker";
      while (true) {
        auto c = store_->claim(owner, at(1), at(100));
        if (!c.ok()) {
          ++errors;
          return;
        }
        if (!c->has_value()) return;
        if ((*c)->lease_owner != owner || (*c)->attempts != 1) ++errors;
        std::lock_guard<std::mutex> lock(mu);
        claimed.push_back((*c)->id);
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(claimed.size(), static_cast<size_t>(kJobs));                  // no duplicates...
  EXPECT_EQ(std::set<int64_t>(claimed.begin(), claimed.end()), created);  // ...none missing
  EXPECT_EQ(count(kRunning), kJobs);
  EXPECT_EQ(count(kAccepted), 0);
}

// ---- the lease guard ----

TEST_P(JobStoreConformance, OnlyTheLeaseOwnerCanReportOrFinish) {
  const int64_t id = create();
  claim("owner");
  const JobRecord before = get(id);

  const Status progress = store_->update_progress(id, "intruder", 0.5, "half", at(500));
  EXPECT_EQ(progress.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(progress.message().find("leased to 'owner'"), std::string::npos) << progress.message();
  EXPECT_EQ(store_->complete(id, "intruder", small_result(), at(20)).code(),
            StatusCode::kFailedPrecondition);
  EXPECT_EQ(store_->fail(id, "intruder", "{}", "boom", at(20)).code(),
            StatusCode::kFailedPrecondition);

  const JobRecord after = get(id);
  EXPECT_EQ(after.status, kRunning);
  EXPECT_EQ(after.progress, before.progress);
  EXPECT_EQ(after.message, before.message);
  EXPECT_EQ(after.lease_owner, "owner");
  EXPECT_EQ(after.finished, "");
  EXPECT_EQ(after.problem_json, "");
  EXPECT_EQ(store_->summary(id).status().code(), StatusCode::kNotFound);

  // The owner can; progress is clamped to 0..1, NaN refused.
  ASSERT_TRUE(store_->update_progress(id, "owner", 0.25, "quarter", at(500)).ok());
  EXPECT_EQ(get(id).progress, 0.25);
  EXPECT_EQ(get(id).message, "quarter");
  ASSERT_TRUE(store_->update_progress(id, "owner", 1.5, "over", at(500)).ok());
  EXPECT_EQ(get(id).progress, 1.0);
  EXPECT_EQ(store_->update_progress(id, "owner", std::nan(""), "nan", at(500)).code(),
            StatusCode::kInvalidArgument);

  EXPECT_EQ(store_->update_progress(id + 100, "owner", 0.5, "", at(500)).code(),
            StatusCode::kNotFound);

  const std::string problem = R"({"type":"run-failed","status":500})";
  ASSERT_TRUE(store_->fail(id, "owner", problem, "diverged", at(30)).ok());
  const JobRecord failed = get(id);
  EXPECT_EQ(failed.status, kFailed);
  EXPECT_EQ(failed.problem_json, problem);
  EXPECT_EQ(failed.message, "diverged");
  EXPECT_EQ(failed.finished, at(30));
  EXPECT_EQ(failed.lease_owner, "");
  // Finished: even the former owner can change nothing now.
  EXPECT_EQ(store_->complete(id, "owner", small_result(), at(31)).code(),
            StatusCode::kFailedPrecondition);
  EXPECT_EQ(get(id).status, kFailed);
  EXPECT_EQ(store_->summary(id).status().code(), StatusCode::kNotFound);
}

TEST_P(JobStoreConformance, DismissWinsOverTheWorker) {
  const int64_t running = create();
  const int64_t queued = create();
  claim("worker");

  auto d = store_->dismiss(running, at(40));
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d->status, kDismissed);
  EXPECT_EQ(d->finished, at(40));
  EXPECT_EQ(d->lease_owner, "");

  const Status progress = store_->update_progress(running, "worker", 0.9, "", at(500));
  EXPECT_EQ(progress.code(), StatusCode::kFailedPrecondition);
  const Status done = store_->complete(running, "worker", small_result(), at(41));
  EXPECT_EQ(done.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(done.message().find("dismissed"), std::string::npos) << done.message();
  EXPECT_EQ(get(running).status, kDismissed);
  EXPECT_EQ(store_->summary(running).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_->series(running).status().code(), StatusCode::kNotFound);

  // A dismissed accepted job leaves the queue.
  auto dq = store_->dismiss(queued, at(42));
  ASSERT_TRUE(dq.ok());
  EXPECT_EQ(dq->status, kDismissed);
  EXPECT_EQ(dq->started, "");
  auto none = store_->claim("worker", at(43), at(500));
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());

  // A finished job comes back unchanged.
  const int64_t finished = create();
  claim("worker");
  ASSERT_TRUE(store_->complete(finished, "worker", small_result(), at(50)).ok());
  auto df = store_->dismiss(finished, at(60));
  ASSERT_TRUE(df.ok());
  EXPECT_EQ(df->status, kSuccessful);
  EXPECT_EQ(df->finished, at(50));
  auto dd = store_->dismiss(running, at(61));  // already dismissed: unchanged too
  ASSERT_TRUE(dd.ok());
  EXPECT_EQ(dd->finished, at(40));

  EXPECT_EQ(store_->dismiss(finished + 100, at(62)).status().code(), StatusCode::kNotFound);
}

// ---- results ----

TEST_P(JobStoreConformance, ResultsAppearTogetherWithSuccessAndRoundTripBitExactly) {
  const int64_t id = create();
  claim("w");
  EXPECT_EQ(store_->summary(id).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_->series(id).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_->frame_count(id).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_->frame(id, 0).status().code(), StatusCode::kNotFound);

  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> special = {
      0.0,
      -0.0,
      1e-300,
      -1e-300,
      std::numeric_limits<double>::denorm_min(),
      std::numeric_limits<double>::max(),
      std::numeric_limits<double>::lowest(),
      inf,
      -inf,
      std::numeric_limits<double>::quiet_NaN(),
      std::bit_cast<double>(uint64_t{0x7ff0000000000123}),  // signalling NaN with a payload
      std::bit_cast<double>(uint64_t{0xfff8000000000abc}),  // negative quiet NaN, payload
      0.1,
      -1.0 / 3.0};
  std::vector<double> large(100000);
  uint64_t x = 0x9e3779b97f4a7c15ULL;
  for (double& v : large) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    v = std::bit_cast<double>(x);  // arbitrary bit patterns, NaNs and all
  }
  JobResult result;
  result.summary_json = R"({"max_load_N":1.5e6,"note":"ü"})";
  result.series = {{"special", special}, {"large", large}, {"empty", {}}, {"t_s", {0.0, 0.1}}};
  result.frames_svg = {"<svg id='0'/>", "<svg id='1'>\xc3\xbc</svg>", std::string(50000, 'x')};

  ASSERT_TRUE(store_->complete(id, "w", result, at(70)).ok());
  const JobRecord done = get(id);
  EXPECT_EQ(done.status, kSuccessful);
  EXPECT_EQ(done.progress, 1.0);
  EXPECT_EQ(done.finished, at(70));
  EXPECT_EQ(done.lease_owner, "");

  auto summary = store_->summary(id);
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  EXPECT_EQ(*summary, result.summary_json);

  auto series = store_->series(id);
  ASSERT_TRUE(series.ok()) << series.status().message();
  ASSERT_EQ(series->size(), result.series.size());
  for (size_t c = 0; c < series->size(); ++c) {
    const StoredChannel& got = (*series)[c];
    const StoredChannel& want = result.series[c];
    EXPECT_EQ(got.name, want.name);
    ASSERT_EQ(got.values.size(), want.values.size()) << want.name;
    size_t mismatches = 0;
    for (size_t i = 0; i < got.values.size(); ++i) {
      if (bits(got.values[i]) != bits(want.values[i])) ++mismatches;
    }
    EXPECT_EQ(mismatches, 0u) << want.name;
  }
  EXPECT_TRUE(std::signbit((*series)[0].values[1]));  // -0.0 stays negative

  auto n = store_->frame_count(id);
  ASSERT_TRUE(n.ok()) << n.status().message();
  EXPECT_EQ(*n, 3);
  for (int k = 0; k < 3; ++k) {
    auto f = store_->frame(id, k);
    ASSERT_TRUE(f.ok()) << f.status().message();
    EXPECT_EQ(*f, result.frames_svg[static_cast<size_t>(k)]);
  }
  EXPECT_EQ(store_->frame(id, 3).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_->frame(id, -1).status().code(), StatusCode::kNotFound);

  // The series blob is the documented format: 8 little-endian bytes per value.
  EXPECT_EQ(backend_->text("SELECT length(data) FROM job_series WHERE channel_index = 1"),
            "800000");
  EXPECT_EQ(backend_->text("SELECT " + backend_->hex("data") +
                           " FROM job_series WHERE channel_index = 3"),
            "0000000000000000"
            "9A9999999999B93F");  // 0.0, 0.1
}

TEST_P(JobStoreConformance, FrameSlicesConcatenateToTheWholeFrameBitForBit) {
  const int64_t id = create();
  claim("w");
  // Two-byte UTF-8 characters, so that slices of odd sizes cut characters apart: the
  // offsets are bytes, not characters. A NUL byte and bytes above 0x7f in the frame.
  std::string big;
  for (int i = 0; i < 30000; ++i)
    big += i % 7 == 0 ? "\xc3\xbc" : std::string(1, static_cast<char>('a' + i % 26));
  big += std::string(1, '\0') + "\xff<end/>";
  JobResult result;
  result.frames_svg = {"<svg/>", big};
  ASSERT_TRUE(store_->complete(id, "w", result, at(70)).ok());
  for (int k = 0; k < 2; ++k) {
    const auto whole = store_->frame(id, k);
    ASSERT_TRUE(whole.ok()) << whole.status().message();
    for (const int64_t slice_bytes : {int64_t{1}, int64_t{7}, int64_t{4096}, int64_t{1} << 20}) {
      if (slice_bytes == 1 && k == 1) continue;  // 30000 statements teach nothing more
      std::string joined;
      for (int64_t at_byte = 0;; at_byte += slice_bytes) {
        const auto part = store_->frame_slice(id, k, at_byte, slice_bytes);
        ASSERT_TRUE(part.ok()) << part.status().message();
        ASSERT_LE(static_cast<int64_t>(part->size()), slice_bytes);
        if (part->empty()) break;
        joined += *part;
      }
      EXPECT_EQ(joined.size(), whole->size()) << "frame " << k << ", slices of " << slice_bytes;
      EXPECT_TRUE(joined == *whole) << "frame " << k << ", slices of " << slice_bytes;
    }
  }
  // A slice from the middle is those bytes of the frame; past the end it is empty.
  const auto middle = store_->frame_slice(id, 1, 1001, 333);
  ASSERT_TRUE(middle.ok());
  EXPECT_EQ(*middle, big.substr(1001, 333));
  const auto past = store_->frame_slice(id, 1, static_cast<int64_t>(big.size()) + 5, 10);
  ASSERT_TRUE(past.ok());
  EXPECT_EQ(*past, "");
  EXPECT_EQ(store_->frame_slice(id, 2, 0, 10).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_->frame_slice(id + 999, 0, 0, 10).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_->frame_slice(id, 0, -1, 10).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(store_->frame_slice(id, 0, 0, 0).status().code(), StatusCode::kInvalidArgument);
}

TEST_P(JobStoreConformance, SuccessfulJobWithoutSeriesOrFramesHasEmptyResults) {
  const int64_t id = create();
  claim("w");
  JobResult r;
  r.summary_json = "{}";
  ASSERT_TRUE(store_->complete(id, "w", r, at(70)).ok());
  auto series = store_->series(id);
  ASSERT_TRUE(series.ok());
  EXPECT_TRUE(series->empty());
  auto n = store_->frame_count(id);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 0);
  EXPECT_EQ(store_->frame(id, 0).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_->summary(id + 100).status().code(), StatusCode::kNotFound);
}

TEST_P(JobStoreConformance, CompleteRollsBackEverythingWhenAWriteFails) {
  const int64_t id = create();
  claim("w");
  // Make the third frame's insert fail, after the status, summary, series and two
  // frames were written in the same transaction.
  backend_->fail_frame_inserts("boom");
  JobResult bad = small_result();
  bad.frames_svg.push_back("boom");
  const Status s = store_->complete(id, "w", bad, at(70));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("injected failure"), std::string::npos) << s.message();

  const JobRecord j = get(id);
  EXPECT_EQ(j.status, kRunning);
  EXPECT_EQ(j.lease_owner, "w");
  EXPECT_EQ(j.finished, "");
  EXPECT_EQ(store_->summary(id).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_->series(id).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(backend_->text("SELECT count(*) FROM job_series"), "0");
  EXPECT_EQ(backend_->text("SELECT count(*) FROM job_frames"), "0");

  // The store is usable afterwards and the owner can still complete.
  ASSERT_TRUE(store_->complete(id, "w", small_result(), at(71)).ok());
  EXPECT_EQ(get(id).status, kSuccessful);
  auto n = store_->frame_count(id);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 2);
}

// ---- requeue ----

TEST_P(JobStoreConformance, RequeueExpiredTakesOnlyExpiredLeasesWhoeverHoldsThem) {
  const int64_t early = create();
  const int64_t late = create();
  ASSERT_EQ(claim("this-process", at(100)).id, early);
  ASSERT_EQ(claim("this-process", at(300)).id, late);
  auto none = store_->requeue_expired(at(100));  // expiry 100 is not before 100
  ASSERT_TRUE(none.ok()) << none.status().message();
  EXPECT_EQ(*none, 0);
  auto one = store_->requeue_expired(at(200));
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(*one, 1);
  EXPECT_EQ(get(early).status, kAccepted);
  EXPECT_EQ(get(early).message, "requeued: the previous worker's lease ended");
  EXPECT_EQ(get(late).status, kRunning);
  // The requeued job is claimed again, first (it is the oldest), one attempt more.
  const JobRecord again = claim("this-process");
  EXPECT_EQ(again.id, early);
  EXPECT_EQ(again.attempts, 2);
  EXPECT_EQ(store_->requeue_expired("").status().code(), StatusCode::kInvalidArgument);
}

TEST_P(JobStoreConformance, RequeuesJobsOfDeadOwnersAndExpiredLeases) {
  const int64_t dead = create(), live = create(), expired = create(), idle = create();
  claim("old-process", at(3000));
  claim("this-process", at(3000));
  claim("this-process", at(50));  // expires before "now" below
  ASSERT_TRUE(store_->update_progress(dead, "old-process", 0.6, "step 60", at(3000)).ok());

  auto n = store_->requeue_abandoned("this-process", at(100));
  ASSERT_TRUE(n.ok()) << n.status().message();
  EXPECT_EQ(*n, 2);

  const JobRecord d = expect_back_in_queue(dead, 1);
  EXPECT_EQ(d.progress, 0.0);
  EXPECT_EQ(d.started, at(10));
  EXPECT_EQ(get(expired).status, kAccepted);
  EXPECT_EQ(get(live).status, kRunning);
  EXPECT_EQ(get(live).lease_owner, "this-process");
  EXPECT_EQ(get(idle).status, kAccepted);

  // The old owner lost the job: its late completion is refused.
  EXPECT_EQ(store_->complete(dead, "old-process", small_result(), at(101)).code(),
            StatusCode::kFailedPrecondition);

  // Requeued jobs are claimed again, oldest first, with one more attempt.
  auto again = store_->claim("this-process", at(200), at(3000));
  ASSERT_TRUE(again.ok() && again->has_value());
  EXPECT_EQ((*again)->id, dead);
  EXPECT_EQ((*again)->attempts, 2);
  EXPECT_EQ((*again)->started, at(10));  // first start kept
  EXPECT_EQ(claim("this-process").id, expired);
  EXPECT_EQ(get(expired).attempts, 2);
  EXPECT_EQ(claim("this-process").id, idle);

  // Nothing more to requeue while every lease is live and ours.
  auto none = store_->requeue_abandoned("this-process", at(200));
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(*none, 0);
}

// ---- durability, schema ----

TEST_P(JobStoreConformance, EverythingSurvivesReopening) {
  const int64_t done = create("{\"k\":\"done\"}");
  const int64_t failed = create();
  const int64_t dismissed = create();
  const int64_t running = create();
  const int64_t queued = create();
  claim("w");
  claim("w");
  claim("w");
  claim("w");
  ASSERT_TRUE(store_->complete(done, "w", small_result(), at(20)).ok());
  ASSERT_TRUE(store_->fail(failed, "w", "{\"status\":500}", "bad", at(21)).ok());
  ASSERT_TRUE(store_->dismiss(dismissed, at(22)).ok());
  ASSERT_TRUE(store_->create(new_job("{}", "key", "hash")).ok());

  reopen();

  EXPECT_EQ(get(done).status, kSuccessful);
  EXPECT_EQ(get(done).scenario_json, "{\"k\":\"done\"}");
  EXPECT_EQ(get(failed).status, kFailed);
  EXPECT_EQ(get(failed).problem_json, "{\"status\":500}");
  EXPECT_EQ(get(dismissed).status, kDismissed);
  EXPECT_EQ(get(running).status, kRunning);
  EXPECT_EQ(get(running).lease_owner, "w");
  EXPECT_EQ(get(queued).status, kAccepted);
  auto summary = store_->summary(done);
  ASSERT_TRUE(summary.ok());
  EXPECT_EQ(*summary, small_result().summary_json);
  auto series = store_->series(done);
  ASSERT_TRUE(series.ok());
  ASSERT_EQ(series->size(), 2u);
  EXPECT_EQ((*series)[1].name, "load_N");
  EXPECT_EQ((*series)[1].values, (std::vector<double>{1.0, -2.0, 3.25}));
  auto frame = store_->frame(done, 1);
  ASSERT_TRUE(frame.ok());
  EXPECT_EQ(*frame, "<svg>1</svg>");

  // The idempotency key is remembered, and ids keep increasing.
  auto replay = store_->create(new_job("{}", "key", "hash"));
  ASSERT_TRUE(replay.ok());
  EXPECT_TRUE(replay->replayed);
  EXPECT_GT(create(), replay->job.id);

  backend_->expect_current_schema();
}

TEST_P(JobStoreConformance, PurgeDeletesOnlyOldFinishedJobsWithTheirResults) {
  // Finished at t = 20 (successful, with results), 30 (failed), 40 (dismissed); one
  // running and one accepted job that are never touched however old.
  const int64_t done = create();
  const int64_t failed = create();
  const int64_t dismissed = store_->create(new_job("{}", "the-key", "h1"))->job.id;
  const int64_t running = create();
  const int64_t queued = create();
  ASSERT_EQ(claim("w").id, done);
  ASSERT_TRUE(store_->complete(done, "w", small_result(), at(20)).ok());
  ASSERT_EQ(claim("w").id, failed);
  ASSERT_TRUE(store_->fail(failed, "w", R"({"status":500})", "boom", at(30)).ok());
  ASSERT_TRUE(store_->dismiss(dismissed, at(40)).ok());
  ASSERT_EQ(claim("w").id, running);

  // Nothing finished before t = 20.
  auto none = store_->purge_finished(at(20), 100);
  ASSERT_TRUE(none.ok()) << none.status().message();
  EXPECT_EQ(*none, 0);
  // Oldest first, bounded by the limit.
  auto first = store_->purge_finished(at(50), 1);
  ASSERT_TRUE(first.ok());
  EXPECT_EQ(*first, 1);
  EXPECT_EQ(store_->get(done).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_->summary(done).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_->series(done).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_->frame(done, 0).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(get(failed).status, kFailed);
  auto rest = store_->purge_finished(at(50), 100);
  ASSERT_TRUE(rest.ok());
  EXPECT_EQ(*rest, 2);
  EXPECT_EQ(count(""), 2);
  EXPECT_EQ(get(running).status, kRunning);
  EXPECT_EQ(get(queued).status, kAccepted);
  // No orphaned results, and the freed key makes a new job (ids still grow).
  EXPECT_EQ(backend_->text("SELECT count(*) FROM job_series"), "0");
  EXPECT_EQ(backend_->text("SELECT count(*) FROM job_frames"), "0");
  EXPECT_EQ(backend_->text("SELECT count(*) FROM job_summaries"), "0");
  auto again = store_->create(new_job("{}", "the-key", "h2"));
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(again->replayed);
  EXPECT_GT(again->job.id, queued);

  EXPECT_EQ(store_->purge_finished("", 10).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(store_->purge_finished(at(50), 0).status().code(), StatusCode::kInvalidArgument);
}

TEST_P(JobStoreConformance, ListFiltersBySubmitterAndRecordsIt) {
  std::vector<int64_t> alice, bob;
  for (int k = 0; k < 6; ++k) {
    auto c = store_->create(by(k % 2 ? "bob" : "alice"));
    ASSERT_TRUE(c.ok()) << c.status().message();
    EXPECT_EQ(c->job.submitted_by, k % 2 ? "bob" : "alice");
    (k % 2 ? bob : alice).push_back(c->job.id);
  }
  claim("w");  // alice's first job is running
  ListQuery q;
  q.submitted_by = "alice";
  q.limit = 2;
  const Page p = list_page(q);
  EXPECT_EQ(p.ids, (std::vector<int64_t>{alice[2], alice[1]}));
  q.before_id = p.next_before_id;
  const Page rest = list_page(q);
  EXPECT_EQ(rest.ids, std::vector<int64_t>{alice[0]});
  EXPECT_EQ(rest.next_before_id, 0);

  ListQuery running;
  running.submitted_by = "bob";
  running.status = kRunning;
  ASSERT_TRUE(store_->list(running).ok());
  EXPECT_TRUE(store_->list(running)->jobs.empty());
  running.submitted_by = "alice";
  ASSERT_EQ(store_->list(running)->jobs.size(), 1u);

  ListQuery nobody;
  nobody.submitted_by = "";
  EXPECT_TRUE(store_->list(nobody)->jobs.empty());
  ListQuery everyone;
  EXPECT_EQ(store_->list(everyone)->jobs.size(), 6u);
}

TEST_P(JobStoreConformance, IdempotencyKeysAreScopedBySubmitter) {
  auto a = store_->create(by("alice", "k", "hash-a"));
  ASSERT_TRUE(a.ok());
  // Bob's "k" is another key: a new job, neither a replay of alice's nor a conflict.
  auto b = store_->create(by("bob", "k", "hash-b"));
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_FALSE(b->replayed);
  EXPECT_NE(b->job.id, a->job.id);
  auto b_again = store_->create(by("bob", "k", "hash-b"));
  ASSERT_TRUE(b_again.ok());
  EXPECT_TRUE(b_again->replayed);
  EXPECT_EQ(b_again->job.id, b->job.id);
  EXPECT_EQ(store_->create(by("alice", "k", "hash-b")).status().code(),
            StatusCode::kFailedPrecondition);
}

TEST_P(JobStoreConformance, QueueCapHoldsExactlyUnderSixteenRacingThreads) {
  constexpr int kThreads = 16, kPerThread = 10, kCap = 25;
  std::atomic<int> admitted{0}, full{0}, errors{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int k = 0; k < kPerThread; ++k) {
        NewJob j = by("user" + std::to_string(t));
        j.max_accepted = kCap;
        auto c = store_->create(j);
        if (!c.ok()) {
          ++errors;
        } else if (c->admission == Admission::kAdmitted) {
          ++admitted;
        } else if (c->admission == Admission::kQueueFull && c->counted == kCap) {
          ++full;
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(admitted.load(), kCap);
  EXPECT_EQ(full.load(), kThreads * kPerThread - kCap);
  EXPECT_EQ(count(kAccepted), kCap);
  // A claimed job leaves the queue: one more fits.
  claim("w");
  NewJob j = by("late");
  j.max_accepted = kCap;
  EXPECT_EQ(store_->create(j)->admission, Admission::kAdmitted);
}

TEST_P(JobStoreConformance, QuotaCountsASubmittersAcceptedAndRunningJobsOnly) {
  auto with_quota = [](const std::string& who, const std::string& key = "") {
    NewJob j = by(who, key, "h");
    j.max_owner_active = 2;
    return j;
  };
  ASSERT_EQ(store_->create(with_quota("alice"))->admission, Admission::kAdmitted);
  ASSERT_EQ(store_->create(with_quota("alice", "key"))->admission, Admission::kAdmitted);
  const JobRecord running = claim("w");  // running still counts
  auto third = store_->create(with_quota("alice"));
  ASSERT_TRUE(third.ok());
  EXPECT_EQ(third->admission, Admission::kQuotaExceeded);
  EXPECT_EQ(third->counted, 2);
  EXPECT_EQ(count(""), 2);  // nothing was stored
  // A replay adds nothing and is answered; another submitter is not affected.
  auto replay = store_->create(with_quota("alice", "key"));
  ASSERT_TRUE(replay.ok());
  EXPECT_EQ(replay->admission, Admission::kAdmitted);
  EXPECT_TRUE(replay->replayed);
  EXPECT_EQ(store_->create(with_quota("bob"))->admission, Admission::kAdmitted);
  // A finished job frees its place.
  ASSERT_TRUE(store_->complete(running.id, "w", small_result(), at(20)).ok());
  EXPECT_EQ(store_->create(with_quota("alice"))->admission, Admission::kAdmitted);
  NewJob bad = by("alice");
  bad.max_owner_active = -1;
  EXPECT_EQ(store_->create(bad).status().code(), StatusCode::kInvalidArgument);
}

// ---- damaged files ----

TEST_P(JobStoreConformance, WritersAndWorkersTogetherStayConsistent) {
  constexpr int kWriters = 4, kWorkers = 4, kJobsPerWriter = 25;
  constexpr int kJobs = kWriters * kJobsPerWriter;
  std::atomic<int> errors{0}, writers_left{kWriters};
  std::mutex mu;
  std::vector<int64_t> completed;
  std::vector<std::thread> threads;
  for (int w = 0; w < kWriters; ++w) {
    threads.emplace_back([&, w] {
      for (int k = 0; k < kJobsPerWriter; ++k) {
        // Two jobs in three carry a key and are sent twice (a client's retry).
        const std::string key =
            k % 3 == 0 ? std::string() : std::to_string(w) + "-" + std::to_string(k);
        auto c = store_->create(new_job("{}", key, "h"));
        if (!c.ok() || c->replayed) {
          ++errors;
          continue;
        }
        if (!key.empty()) {
          auto r = store_->create(new_job("{}", key, "h"));
          if (!r.ok() || !r->replayed || r->job.id != c->job.id) ++errors;
        }
      }
      --writers_left;
    });
  }
  for (int t = 0; t < kWorkers; ++t) {
    threads.emplace_back([&, t] {
      const std::string owner = std::to_string(t) + "-worker";
      while (true) {
        const bool writers_done = writers_left.load() == 0;
        auto c = store_->claim(owner, at(1), at(3000));
        if (!c.ok()) {
          ++errors;
          return;
        }
        if (!c->has_value()) {
          if (writers_done) return;
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
          continue;
        }
        const int64_t id = (*c)->id;
        if (!store_->update_progress(id, owner, 0.5, "half", at(3000)).ok()) ++errors;
        if (!store_->complete(id, owner, small_result(), at(2)).ok()) ++errors;
        (void)store_->list(ListQuery{});
        std::lock_guard<std::mutex> lock(mu);
        completed.push_back(id);
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(completed.size(), static_cast<size_t>(kJobs));
  EXPECT_EQ(std::set<int64_t>(completed.begin(), completed.end()).size(),
            static_cast<size_t>(kJobs));
  EXPECT_EQ(count(""), kJobs);
  EXPECT_EQ(count(kSuccessful), kJobs);
  EXPECT_EQ(count(kAccepted), 0);
  EXPECT_EQ(count(kRunning), 0);
  for (int64_t id : completed) {
    auto n = store_->frame_count(id);
    if (!n.ok() || *n != 2) ++errors;
  }
  EXPECT_EQ(errors.load(), 0);
}

// ---- studies ----

TEST_P(JobStoreConformance, AStudyIsStoredWithAllItsJobsAsOrdinaryQueuedJobs) {
  const int64_t before = create();
  auto made = store_->create_study(new_study(3, 2));
  ASSERT_TRUE(made.ok()) << made.status().message();
  ASSERT_EQ(made->admission, Admission::kAdmitted);
  const StudyRecord& study = made->study;
  EXPECT_GT(study.id, 0);
  EXPECT_EQ(study.name, "sweep");
  EXPECT_EQ(study.jobs, 6);
  EXPECT_EQ(study.created, at(1));
  auto again = store_->get_study(study.id);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->request_json, R"({"axes":[]})");
  EXPECT_EQ(again->tags_json, R"(["table3","c"])");

  auto rows = store_->study_jobs(study.id);
  ASSERT_TRUE(rows.ok()) << rows.status().message();
  ASSERT_EQ(rows->size(), 6u);
  for (size_t k = 0; k < rows->size(); ++k) {
    EXPECT_EQ((*rows)[k].point, static_cast<int64_t>(k / 2));
    EXPECT_EQ((*rows)[k].status, kAccepted);
    const JobRecord job = get((*rows)[k].job_id);
    EXPECT_EQ(job.study_id, study.id);
    EXPECT_EQ(job.study_point, static_cast<int64_t>(k / 2));
    EXPECT_EQ(job.name, "sweep");
    EXPECT_EQ(job.tags_json, R"(["table3","c"])");
    EXPECT_EQ(job.scenario_json,
              "{\"point\":" + std::to_string(k / 2) + ",\"seed\":" + std::to_string(k % 2) + "}");
  }
  // A plain job has no study.
  EXPECT_EQ(get(before).study_id, 0);
  EXPECT_EQ(get(before).study_point, -1);
  EXPECT_EQ(get(before).tags_json, "[]");
  // Its jobs queue behind the older job, in the study's order.
  EXPECT_EQ(claim("w").id, before);
  EXPECT_EQ(claim("w").id, (*rows)[0].job_id);
  EXPECT_EQ(count(kAccepted), 5);

  // The job list filters by study and by tag.
  ListQuery by_study;
  by_study.study_id = study.id;
  by_study.limit = 100;
  auto page = store_->list(by_study);
  ASSERT_TRUE(page.ok());
  EXPECT_EQ(page->jobs.size(), 6u);
  ListQuery by_tag;
  by_tag.tag = "c";
  by_tag.limit = 100;
  page = store_->list(by_tag);
  ASSERT_TRUE(page.ok()) << page.status().message();
  EXPECT_EQ(page->jobs.size(), 6u);
  by_tag.tag = "table";  // whole tags only
  EXPECT_EQ(store_->list(by_tag)->jobs.size(), 0u);
  by_study.study_id = study.id + 1;
  EXPECT_EQ(store_->list(by_study)->jobs.size(), 0u);
  by_study.study_id = -1;
  EXPECT_EQ(store_->list(by_study).status().code(), StatusCode::kInvalidArgument);

  EXPECT_EQ(store_->get_study(study.id + 1).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_->create_study(new_study(0, 0)).status().code(), StatusCode::kInvalidArgument);
}

// A caller that sets no tags at all (an empty string, not "[]") stores the empty list,
// for a job and for a study and its jobs alike: the list filter by tag reads them as JSON.
TEST_P(JobStoreConformance, EmptyTagsAreStoredAsTheEmptyList) {
  NewJob j = new_job(R"({"type":"moored"})");
  j.tags_json.clear();
  auto c = store_->create(j);
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(get(c->job.id).tags_json, "[]");

  NewStudy s = new_study(1, 2);
  s.tags_json.clear();
  auto made = store_->create_study(s);
  ASSERT_TRUE(made.ok()) << made.status().message();
  ASSERT_EQ(made->admission, Admission::kAdmitted);
  auto again = store_->get_study(made->study.id);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->tags_json, "[]");
  auto rows = store_->study_jobs(made->study.id);
  ASSERT_TRUE(rows.ok()) << rows.status().message();
  ASSERT_EQ(rows->size(), 2u);
  for (const auto& row : *rows) EXPECT_EQ(get(row.job_id).tags_json, "[]");

  // The filter by tag reads the stored lists as JSON: it finds the one job tagged "c"
  // among them, and none of the untagged.
  NewJob tagged = new_job(R"({"type":"moored"})");
  tagged.tags_json = R"(["c"])";
  auto t = store_->create(tagged);
  ASSERT_TRUE(t.ok()) << t.status().message();
  ListQuery by_tag;
  by_tag.tag = "c";
  by_tag.limit = 100;
  auto page = store_->list(by_tag);
  ASSERT_TRUE(page.ok()) << page.status().message();
  ASSERT_EQ(page->jobs.size(), 1u);
  EXPECT_EQ(page->jobs[0].id, t->job.id);
}

TEST_P(JobStoreConformance, AStudyTheQueueCannotHoldIsRefusedWholeAndStoresNothing) {
  create();
  create();
  NewStudy st = new_study(2, 2);  // 4 jobs
  st.max_accepted = 5;            // 2 queued + 4 > 5
  auto refused = store_->create_study(st);
  ASSERT_TRUE(refused.ok()) << refused.status().message();
  EXPECT_EQ(refused->admission, Admission::kQueueFull);
  EXPECT_EQ(refused->counted, 6);
  EXPECT_EQ(count(""), 2);
  EXPECT_TRUE(store_->list_studies({})->studies.empty());
  st.max_accepted = 6;
  st.submitted_by = "ann";
  st.max_owner_active = 3;
  refused = store_->create_study(st);
  ASSERT_TRUE(refused.ok());
  EXPECT_EQ(refused->admission, Admission::kQuotaExceeded);
  EXPECT_EQ(count(""), 2);
  st.max_owner_active = 4;
  auto admitted = store_->create_study(st);
  ASSERT_TRUE(admitted.ok());
  EXPECT_EQ(admitted->admission, Admission::kAdmitted);
  EXPECT_EQ(count(""), 6);
  EXPECT_EQ(get(store_->study_jobs(admitted->study.id)->front().job_id).submitted_by, "ann");
}

TEST_P(JobStoreConformance, AStudysIdempotencyKeyReplaysTheStudyAndIsApartFromJobKeys) {
  auto first = store_->create_study(new_study(1, 3, "k", "h"));
  ASSERT_TRUE(first.ok());
  auto replay = store_->create_study(new_study(1, 3, "k", "h"));
  ASSERT_TRUE(replay.ok());
  EXPECT_TRUE(replay->replayed);
  EXPECT_EQ(replay->study.id, first->study.id);
  EXPECT_EQ(count(""), 3);  // no second set of jobs
  auto clash = store_->create_study(new_study(1, 3, "k", "other"));
  EXPECT_EQ(clash.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(clash.status().message().find("study " + std::to_string(first->study.id)),
            std::string::npos)
      << clash.status().message();
  // A job may use the same key: another namespace.
  auto job = store_->create(new_job("{}", "k", "h"));
  ASSERT_TRUE(job.ok());
  EXPECT_FALSE(job->replayed);
  // Another submitter's key is another key.
  NewStudy bob = new_study(1, 1, "k", "other");
  bob.submitted_by = "bob";
  auto theirs = store_->create_study(bob);
  ASSERT_TRUE(theirs.ok());
  EXPECT_FALSE(theirs->replayed);
}

TEST_P(JobStoreConformance, DismissingAStudyStopsItsUnfinishedJobsOnly) {
  auto made = store_->create_study(new_study(2, 2));
  ASSERT_TRUE(made.ok());
  const auto rows = *store_->study_jobs(made->study.id);
  const int64_t other = create();
  const JobRecord done = claim("w");
  ASSERT_EQ(done.id, rows[0].job_id);
  ASSERT_TRUE(store_->complete(done.id, "w", small_result(), at(20)).ok());
  const JobRecord running = claim("w");
  ASSERT_EQ(running.id, rows[1].job_id);

  auto dismissed = store_->dismiss_study(made->study.id, at(30));
  ASSERT_TRUE(dismissed.ok()) << dismissed.status().message();
  EXPECT_EQ(*dismissed, (std::vector<int64_t>{rows[1].job_id, rows[2].job_id, rows[3].job_id}));
  EXPECT_EQ(get(done.id).status, kSuccessful);
  for (int k = 1; k < 4; ++k) {
    EXPECT_EQ(get(rows[k].job_id).status, kDismissed);
    EXPECT_EQ(get(rows[k].job_id).finished, at(30));
  }
  EXPECT_EQ(get(other).status, kAccepted);
  // The worker that held the running one has lost its lease.
  EXPECT_EQ(store_->complete(running.id, "w", small_result(), at(31)).code(),
            StatusCode::kFailedPrecondition);
  // Again: nothing left to dismiss.
  EXPECT_TRUE(store_->dismiss_study(made->study.id, at(40))->empty());
  EXPECT_EQ(store_->dismiss_study(made->study.id + 5, at(40)).status().code(),
            StatusCode::kNotFound);
}

TEST_P(JobStoreConformance, StudiesArePagedNewestFirstAndScopedBySubmitter) {
  std::vector<int64_t> ids;
  for (int k = 0; k < 5; ++k) {
    NewStudy st = new_study(1, 1);
    st.submitted_by = k % 2 ? "bob" : "ann";
    ids.push_back(store_->create_study(st)->study.id);
  }
  StudyListQuery q;
  q.limit = 2;
  auto page = store_->list_studies(q);
  ASSERT_TRUE(page.ok());
  ASSERT_EQ(page->studies.size(), 2u);
  EXPECT_EQ(page->studies[0].id, ids[4]);
  EXPECT_EQ(page->studies[1].id, ids[3]);
  EXPECT_EQ(page->next_before_id, ids[3]);
  q.before_id = page->next_before_id;
  q.limit = 10;
  page = store_->list_studies(q);
  ASSERT_TRUE(page.ok());
  EXPECT_EQ(page->studies.size(), 3u);
  EXPECT_EQ(page->next_before_id, 0);
  StudyListQuery bob;
  bob.submitted_by = "bob";
  page = store_->list_studies(bob);
  ASSERT_TRUE(page.ok());
  ASSERT_EQ(page->studies.size(), 2u);
  EXPECT_EQ(page->studies[0].id, ids[3]);
  q.limit = 0;
  EXPECT_EQ(store_->list_studies(q).status().code(), StatusCode::kInvalidArgument);
}

INSTANTIATE_TEST_SUITE_P(Backends, JobStoreConformance,
                         ::testing::Values(Backend::kSqlite, Backend::kPostgres),
                         test::backend_name);

}  // namespace
}  // namespace icedem::storage
