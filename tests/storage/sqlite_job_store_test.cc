// SQLite-only checks of SqliteJobStore: its file lock, its checks of the file at open,
// migrations from older files, the busy timeout. Everything the JobStore interface
// promises is in job_store_conformance_test.cc, for every backend.
#include "storage/sqlite_job_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "support/store_backends.h"
#include "support/store_requests.h"
#include "support/store_time.h"
#include "support/temp_dir.h"

namespace icedem::storage {
namespace {

using test::at;
using test::new_job;
using test::new_study;
using test::RawDb;

class SqliteJobStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::fresh_temp_dir("icedem-jobstore-test");
    store_ = open();
    ASSERT_NE(store_, nullptr);
  }
  void TearDown() override {
    store_.reset();
    std::filesystem::remove_all(dir_);
  }
  std::string path() const { return (dir_ / "jobs.db").string(); }
  std::unique_ptr<JobStore> open(const SqliteJobStoreOptions& options = {}) {
    auto s = SqliteJobStore::Open(path(), options);
    EXPECT_TRUE(s.ok()) << s.status().message();
    return s.ok() ? std::move(*s) : nullptr;
  }
  int64_t create(const std::string& scenario = "{}") {
    auto c = store_->create(new_job(scenario));
    EXPECT_TRUE(c.ok()) << c.status().message();
    return c.ok() ? c->job.id : 0;
  }
  JobRecord claim(const std::string& owner, const std::string& expiry = at(3000)) {
    auto c = store_->claim(owner, at(10), expiry);
    EXPECT_TRUE(c.ok()) << c.status().message();
    EXPECT_TRUE(c.ok() && c->has_value());
    return c.ok() && c->has_value() ? **c : JobRecord{};
  }
  JobRecord get(int64_t id) {
    auto j = store_->get(id);
    EXPECT_TRUE(j.ok()) << j.status().message();
    return j.ok() ? *j : JobRecord{};
  }
  int64_t count(const std::string& status) {
    auto n = store_->count(status);
    EXPECT_TRUE(n.ok()) << n.status().message();
    return n.ok() ? *n : -1;
  }

  std::filesystem::path dir_;
  std::unique_ptr<JobStore> store_;
};

// ---- create, get, list, count ----

TEST_F(SqliteJobStoreTest, ExclusiveOpenKeepsASecondServerOut) {
  SqliteJobStoreOptions exclusive;
  exclusive.exclusive = true;
  auto first = SqliteJobStore::Open(path(), exclusive);
  ASSERT_TRUE(first.ok()) << first.status().message();
  // flock locks belong to open file descriptions, so a second exclusive Open in this
  // process is refused just as another process's would be.
  auto second = SqliteJobStore::Open(path(), exclusive);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(second.status().message().find("in use by another process (pid " +
                                           std::to_string(getpid()) + ")"),
            std::string::npos)
      << second.status().message();
  // Non-exclusive users (tools, the fixture's store_) are not affected.
  EXPECT_NE(open(), nullptr);
  // The lock goes with the store.
  first->reset();
  auto third = SqliteJobStore::Open(path(), exclusive);
  EXPECT_TRUE(third.ok()) << third.status().message();
  // An unusable lock location is an error, not a silent skip.
  auto nowhere = SqliteJobStore::Open((dir_ / "missing" / "jobs.db").string(), exclusive);
  ASSERT_FALSE(nowhere.ok());
  EXPECT_EQ(nowhere.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(nowhere.status().message().find("jobs.db.lock"), std::string::npos);
}

TEST_F(SqliteJobStoreTest, AVersionOneFileIsMigratedWithItsJobs) {
  const int64_t id = create(R"({"type":"moored"})");
  store_.reset();
  {
    RawDb raw(path());
    raw.exec("DROP INDEX jobs_finished");
    raw.exec("DROP TABLE studies");  // migration 4's (its columns go with the rebuild of 3)
    raw.exec("PRAGMA user_version = 1");
  }
  store_ = open();
  ASSERT_NE(store_, nullptr);
  EXPECT_EQ(get(id).scenario_json, R"({"type":"moored"})");
  RawDb raw(path());
  EXPECT_EQ(raw.text("PRAGMA user_version"), "4");
  EXPECT_EQ(raw.text("SELECT name FROM sqlite_master WHERE name = 'jobs_finished'"),
            "jobs_finished");
  // (purge_finished names it with INDEXED BY, so without it every purge test fails.)
}

// The released version-2 schema, as a file written by the previous build holds it.
constexpr const char* kSchemaV2 = R"sql(
CREATE TABLE jobs (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  status TEXT NOT NULL
         CHECK (status IN ('accepted', 'running', 'successful', 'failed', 'dismissed')),
  progress REAL NOT NULL DEFAULT 0 CHECK (progress >= 0 AND progress <= 1),
  message TEXT NOT NULL DEFAULT '', created TEXT NOT NULL, started TEXT, finished TEXT,
  scenario_json TEXT NOT NULL, problem_json TEXT, attempts INTEGER NOT NULL DEFAULT 0,
  lease_owner TEXT, lease_expiry TEXT, idempotency_key TEXT UNIQUE, request_hash TEXT,
  CHECK ((status = 'running') = (lease_owner IS NOT NULL AND lease_expiry IS NOT NULL)));
CREATE INDEX jobs_status_id ON jobs (status, id);
CREATE TABLE job_summaries (job_id INTEGER PRIMARY KEY REFERENCES jobs (id) ON DELETE CASCADE,
                            summary_json TEXT NOT NULL);
CREATE TABLE job_series (job_id INTEGER NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
                         channel_index INTEGER NOT NULL, name TEXT NOT NULL,
                         data BLOB NOT NULL CHECK (length(data) % 8 = 0),
                         PRIMARY KEY (job_id, channel_index));
CREATE TABLE job_frames (job_id INTEGER NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
                         frame_index INTEGER NOT NULL, svg TEXT NOT NULL,
                         PRIMARY KEY (job_id, frame_index));
CREATE INDEX jobs_finished ON jobs (finished) WHERE status IN ('successful', 'failed', 'dismissed');
PRAGMA user_version = 2;
)sql";

TEST_F(SqliteJobStoreTest, AVersionTwoFileIsMigratedKeepingJobsResultsKeysAndIds) {
  store_.reset();
  std::filesystem::remove(path());
  {
    RawDb raw(path());
    raw.exec("PRAGMA journal_mode = WAL");
    raw.exec(kSchemaV2);
    raw.exec(
        "INSERT INTO jobs (id, status, created, finished, scenario_json, idempotency_key, "
        "request_hash, progress) VALUES (1, 'successful', '" +
        at(1) + "', '" + at(2) + "', '{\"n\":1}', 'key-1', 'hash-1', 1)");
    raw.exec("INSERT INTO job_summaries VALUES (1, '{\"peak_load_N\":1}')");
    raw.exec("INSERT INTO job_frames VALUES (1, 0, '<svg/>')");
    raw.exec("INSERT INTO jobs (id, status, created, scenario_json) VALUES (2, 'accepted', '" +
             at(3) + "', '{\"n\":2}')");
    // Job 7 was purged: its id must not come back.
    raw.exec("UPDATE sqlite_sequence SET seq = 7 WHERE name = 'jobs'");
  }
  store_ = open();
  ASSERT_NE(store_, nullptr);
  const JobRecord done = get(1);
  EXPECT_EQ(done.status, kSuccessful);
  EXPECT_EQ(done.submitted_by, "");  // no tokens before v3: nobody's
  EXPECT_EQ(get(2).scenario_json, "{\"n\":2}");
  // Results survived the table rebuild (no cascade from dropping the old table).
  auto summary = store_->summary(1);
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  EXPECT_EQ(*summary, "{\"peak_load_N\":1}");
  auto frames = store_->frame_count(1);
  ASSERT_TRUE(frames.ok()) << frames.status().message();
  EXPECT_EQ(*frames, 1);
  // The old key replays for its (anonymous) submitter; another submitter has its own.
  auto replay = store_->create(new_job("{}", "key-1", "hash-1"));
  ASSERT_TRUE(replay.ok()) << replay.status().message();
  EXPECT_TRUE(replay->replayed);
  EXPECT_EQ(replay->job.id, 1);
  NewJob other = new_job("{}", "key-1", "hash-other");
  other.submitted_by = "bob";
  auto fresh = store_->create(other);
  ASSERT_TRUE(fresh.ok()) << fresh.status().message();
  EXPECT_FALSE(fresh->replayed);
  EXPECT_GT(fresh->job.id, 7);
  // Foreign keys are back on: purging the finished job takes its results with it.
  auto purged = store_->purge_finished(at(100), 10);
  ASSERT_TRUE(purged.ok()) << purged.status().message();
  ASSERT_EQ(*purged, 1);
  EXPECT_EQ(store_->summary(1).status().code(), StatusCode::kNotFound);
  RawDb raw(path());
  EXPECT_EQ(raw.text("PRAGMA user_version"), "4");
  EXPECT_EQ(raw.text("SELECT count(*) FROM job_frames"), "0");
  EXPECT_EQ(raw.text("SELECT count(*) FROM sqlite_master WHERE name LIKE 'jobs_submitted_by%'"),
            "2");
  EXPECT_EQ(raw.text("PRAGMA foreign_key_check"), "");
}

TEST_F(SqliteJobStoreTest, RefusesAFileThatIsNotSqlite) {
  store_.reset();
  std::filesystem::remove(path());
  {
    std::FILE* f = std::fopen(path().c_str(), "wb");
    ASSERT_NE(f, nullptr);
    for (int k = 0; k < 4096; ++k) std::fputc((k * 131 + 7) & 0xff, f);
    std::fclose(f);
  }
  auto s = SqliteJobStore::Open(path());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(s.status().message().find(path()), std::string::npos) << s.status().message();
  EXPECT_NE(s.status().message().find("not a usable SQLite database"), std::string::npos)
      << s.status().message();
}

TEST_F(SqliteJobStoreTest, RefusesAFileWhosePagesWereOverwritten) {
  for (int k = 0; k < 40; ++k) {
    create("{\"pad\":\"" + std::string(2000, static_cast<char>('a' + k % 26)) + "\"}");
  }
  store_.reset();  // the last connection checkpoints the WAL into the file
  int root = 0, page_size = 0;
  {
    RawDb raw(path());
    root = std::stoi(raw.text("SELECT rootpage FROM sqlite_master WHERE name = 'jobs'"));
    page_size = std::stoi(raw.text("PRAGMA page_size"));
  }
  ASSERT_GT(root, 1);
  ASSERT_GT(std::filesystem::file_size(path()), static_cast<uintmax_t>(root + 2) * page_size);
  {
    std::FILE* f = std::fopen(path().c_str(), "r+b");
    ASSERT_NE(f, nullptr);
    // The jobs table's root page and the next two (pages count from 1); the header
    // (page 1) is left intact, so the file still looks like SQLite.
    ASSERT_EQ(std::fseek(f, static_cast<long>(root - 1) * page_size, SEEK_SET), 0);
    for (int k = 0; k < 3 * page_size; ++k) std::fputc((k * 97 + 13) & 0xff, f);
    std::fclose(f);
  }
  auto s = SqliteJobStore::Open(path());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(s.status().message().find(path()), std::string::npos) << s.status().message();
  EXPECT_NE(s.status().message().find("quick_check"), std::string::npos) << s.status().message();
}

TEST_F(SqliteJobStoreTest, RefusesAFileWithANewerSchema) {
  store_.reset();
  {
    RawDb raw(path());
    raw.exec("PRAGMA user_version = 99");
  }
  auto s = SqliteJobStore::Open(path());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kFailedPrecondition);
}

TEST_F(SqliteJobStoreTest, BusyBeyondTheTimeoutIsUnavailableAndRecoverable) {
  store_ = open(SqliteJobStoreOptions{.busy_timeout_ms = 50});
  ASSERT_NE(store_, nullptr);
  const int64_t id = create();
  {
    RawDb other(path());  // another process holding the write lock
    other.exec("BEGIN IMMEDIATE");
    auto c = store_->create(new_job("{}"));
    ASSERT_FALSE(c.ok());
    EXPECT_EQ(c.status().code(), StatusCode::kUnavailable);
    EXPECT_NE(c.status().message().find("locked"), std::string::npos) << c.status().message();
    EXPECT_EQ(store_->claim("w", at(1), at(100)).status().code(), StatusCode::kUnavailable);
    EXPECT_EQ(get(id).status, kAccepted);  // reads go on (WAL)
    other.exec("COMMIT");
  }
  EXPECT_EQ(claim("w").id, id);
  EXPECT_GT(create(), id);
}

// ---- concurrency ----

TEST_F(SqliteJobStoreTest, AVersionThreeFileGainsStudiesAndKeepsItsJobs) {
  const int64_t id = create(R"({"type":"moored"})");
  store_.reset();
  {
    // Back to the released version 3: no studies table, no job name, tags or study.
    RawDb raw(path());
    raw.exec("DROP INDEX jobs_study");
    raw.exec("DROP TABLE studies");
    for (const char* column : {"name", "tags_json", "study_id", "study_point"}) {
      raw.exec(std::string("ALTER TABLE jobs DROP COLUMN ") + column);
    }
    raw.exec("PRAGMA user_version = 3");
  }
  store_ = open();
  ASSERT_NE(store_, nullptr);
  const JobRecord job = get(id);
  EXPECT_EQ(job.scenario_json, R"({"type":"moored"})");
  EXPECT_EQ(job.name, "");
  EXPECT_EQ(job.tags_json, "[]");
  EXPECT_EQ(job.study_id, 0);
  EXPECT_EQ(job.study_point, -1);
  auto made = store_->create_study(new_study(1, 1));
  ASSERT_TRUE(made.ok()) << made.status().message();
  RawDb raw(path());
  EXPECT_EQ(raw.text("PRAGMA user_version"), "4");
}

}  // namespace
}  // namespace icedem::storage
