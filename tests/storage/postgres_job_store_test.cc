// PostgreSQL-only checks of PostgresJobStore: migrations by several servers at once,
// reconnecting after the connection is lost, series and frames read in slices, two
// stores (two servers) on one database. Everything the JobStore interface promises is
// in job_store_conformance_test.cc, for every backend.
#include "storage/postgres_job_store.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "storage/pg_connection.h"
#include "support/store_backends.h"
#include "support/store_requests.h"
#include "support/store_time.h"

namespace icedem::storage {
namespace {

using test::at;
using test::new_job;

class PostgresJobStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    test::PgCluster* cluster = test::PgEnvironment::cluster(&why);
    if (!cluster) GTEST_SKIP() << "PostgreSQL tests skipped: " << why;
    backend_ = std::make_unique<test::PostgresBackend>(cluster);
  }
  std::unique_ptr<JobStore> open(const PostgresJobStoreOptions& options = {}) {
    auto s = PostgresJobStore::Open(backend_->url(), options);
    EXPECT_TRUE(s.ok()) << s.status().message();
    return s.ok() ? std::move(*s) : nullptr;
  }
  std::unique_ptr<test::PostgresBackend> backend_;
};

TEST_F(PostgresJobStoreTest, ServersStartingAtOnceApplyEachMigrationExactlyOnce) {
  // Eight "servers" open the empty database at the same moment: the advisory lock lets
  // one migrate while the others wait, then find the schema current.
  constexpr int kServers = 8;
  std::vector<std::thread> threads;
  std::atomic<int> opened{0};
  for (int k = 0; k < kServers; ++k) {
    threads.emplace_back([&] {
      auto s = PostgresJobStore::Open(backend_->url());
      if (s.ok())
        ++opened;
      else
        ADD_FAILURE() << s.status().message();
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(opened.load(), kServers);
  EXPECT_EQ(backend_->text("SELECT count(*) FROM icedem_schema"),
            std::to_string(PostgresJobStore::schema_version()));
  EXPECT_EQ(backend_->text("SELECT count(*) FROM pg_tables WHERE tablename = 'jobs'"), "1");
}

TEST_F(PostgresJobStoreTest, RefusesADatabaseWithANewerSchema) {
  ASSERT_NE(open(), nullptr);
  backend_->exec("INSERT INTO icedem_schema VALUES (" +
                 std::to_string(PostgresJobStore::schema_version() + 1) + ", 'later')");
  auto s = PostgresJobStore::Open(backend_->url());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(s.status().message().find("newer than this build"), std::string::npos);
}

TEST_F(PostgresJobStoreTest, AnUnreachableDatabaseIsUnavailableWithoutTheUrl) {
  auto s = PostgresJobStore::Open("postgresql://icedem:secret-pw@/nowhere?host=/nonexistent");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kUnavailable);
  EXPECT_EQ(s.status().message().find("secret-pw"), std::string::npos) << s.status().message();
}

TEST_F(PostgresJobStoreTest, ADroppedIdleConnectionIsReplacedBeforeUse) {
  // One connection, so that the one the server drops is the one the next call uses.
  auto store = open({.pool_size = 1});
  ASSERT_NE(store, nullptr);
  const int64_t id = store->create(new_job("{}"))->job.id;
  // What a database restart or a failover does to every open connection; then wait
  // until those backends have exited (so their goodbye is in our socket).
  backend_->text(
      "SELECT count(pg_terminate_backend(pid)) FROM pg_stat_activity "
      "WHERE datname = current_database() AND pid <> pg_backend_pid()");
  for (int k = 0; k < 500; ++k) {
    if (backend_->text("SELECT count(*) FROM pg_stat_activity WHERE datname = "
                       "current_database() AND pid <> pg_backend_pid()") == "0") {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // The dead connection is found before anything is sent on it: the call succeeds on a
  // fresh one (before, it failed once with Unavailable: a 503 right after a restart).
  auto after = store->get(id);
  ASSERT_TRUE(after.ok()) << after.status().message();
  EXPECT_EQ(after->status, kAccepted);
  EXPECT_TRUE(store->create(new_job("{}")).ok());
}

TEST_F(PostgresJobStoreTest, AStatementWaitsForALockNoLongerThanTheLockTimeout) {
  // Another session locks the jobs table and keeps it (a maintenance shell, a stuck
  // server's transaction): a store call gives up after the lock timeout with
  // Unavailable (a 503 the client may retry) instead of holding its caller, and works
  // again once the lock is gone.
  auto store = open({.pool_size = 1, .lock_timeout_ms = 300});
  ASSERT_NE(store, nullptr);
  const int64_t id = store->create(new_job("{}"))->job.id;
  PgConnection locker(backend_->url());
  ASSERT_TRUE(locker.exec_script("BEGIN; LOCK TABLE jobs IN ACCESS EXCLUSIVE MODE", "lock").ok());
  const auto start = std::chrono::steady_clock::now();
  auto held = store->get(id);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_FALSE(held.ok());
  EXPECT_EQ(held.status().code(), StatusCode::kUnavailable) << held.status().message();
  EXPECT_NE(held.status().message().find("lock timeout"), std::string::npos)
      << held.status().message();
  EXPECT_GE(waited, 0.25);
  EXPECT_LT(waited, 5.0);
  ASSERT_TRUE(locker.exec_script("ROLLBACK", "unlock").ok());
  auto after = store->get(id);
  ASSERT_TRUE(after.ok()) << after.status().message();
  EXPECT_EQ(after->status, kAccepted);
}

TEST_F(PostgresJobStoreTest, LongSeriesAndFramesAreReadInSlicesBitForBit) {
  // 24-byte slices: channels of 0, 1, 3 (one slice exactly), 4 and 1001 values, and a
  // frame of 1000 bytes, so that both paths (with the list, and sliced) and the slice
  // edges are crossed. Values include what text formats would lose.
  auto store = open({.pool_size = 1, .read_chunk_bytes = 24});
  ASSERT_NE(store, nullptr);
  const int64_t id = store->create(new_job("{}"))->job.id;
  ASSERT_TRUE(store->claim("w", at(1), at(3000)).ok());
  JobResult r;
  r.summary_json = "{}";
  std::vector<double> many(1001);
  for (size_t k = 0; k < many.size(); ++k) many[k] = std::sin(static_cast<double>(k)) * 1e-300;
  many[7] = -0.0;
  many[8] = std::numeric_limits<double>::infinity();
  many[9] = std::numeric_limits<double>::quiet_NaN();
  r.series = {
      {"empty", {}}, {"one", {0.1}}, {"three", {1, 2, 3}}, {"four", {1, 2, 3, 4}}, {"many", many}};
  std::string svg = "<svg>";
  while (svg.size() < 994) svg += static_cast<char>('a' + svg.size() % 26);
  svg += "</svg>";
  r.frames_svg = {svg, "<svg/>"};
  ASSERT_TRUE(store->complete(id, "w", r, at(2)).ok());

  auto series = store->series(id);
  ASSERT_TRUE(series.ok()) << series.status().message();
  ASSERT_EQ(series->size(), r.series.size());
  for (size_t c = 0; c < r.series.size(); ++c) {
    EXPECT_EQ((*series)[c].name, r.series[c].name);
    ASSERT_EQ((*series)[c].values.size(), r.series[c].values.size()) << r.series[c].name;
    for (size_t k = 0; k < r.series[c].values.size(); ++k) {
      EXPECT_EQ(std::bit_cast<uint64_t>((*series)[c].values[k]),
                std::bit_cast<uint64_t>(r.series[c].values[k]))
          << r.series[c].name << "[" << k << "]";
    }
  }
  auto frame = store->frame(id, 0);
  ASSERT_TRUE(frame.ok()) << frame.status().message();
  EXPECT_EQ(*frame, svg);
  EXPECT_EQ(*store->frame(id, 1), "<svg/>");
  EXPECT_EQ(store->frame(id, 2).status().code(), StatusCode::kNotFound);
  // Stored as bytea, uncompressed (so that a slice needs no decompression from the start).
  EXPECT_EQ(backend_->text("SELECT octet_length(data) FROM job_series WHERE name = 'many'"),
            "8008");
  EXPECT_EQ(backend_->text("SELECT attstorage FROM pg_attribute WHERE attrelid = "
                           "'job_series'::regclass AND attname = 'data'"),
            "e");
}

TEST_F(PostgresJobStoreTest, TextIsStoredWholeOrRefusedNeverCut) {
  // PostgreSQL text holds no NUL byte: a value with one is refused (InvalidArgument),
  // never stored cut short at the NUL. Any other byte of UTF-8 comes back as sent.
  auto store = open();
  ASSERT_NE(store, nullptr);
  NewJob j = new_job("{}");
  j.name = std::string("before\0after", 12);
  auto refused = store->create(j);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kInvalidArgument) << refused.status().message();
  EXPECT_EQ(*store->count(""), 0);
  j.name = "m\u00e4\u00e4r\u00e4 \U0001F9CA 'quoted' \\ $1";
  auto made = store->create(j);
  ASSERT_TRUE(made.ok()) << made.status().message();
  EXPECT_EQ(store->get(made->job.id)->name, j.name);
}

TEST_F(PostgresJobStoreTest, TwoServersOnOneDatabaseNeverClaimTheSameJob) {
  // Two stores are two servers; each claims from its own threads until the queue is
  // empty. SKIP LOCKED: every job goes to exactly one of them.
  auto a = open(), b = open();
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  constexpr int kJobs = 200;
  for (int k = 0; k < kJobs; ++k) ASSERT_TRUE(a->create(new_job("{}")).ok());
  std::mutex m;
  std::multiset<int64_t> claimed;
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    JobStore* store = t % 2 ? a.get() : b.get();
    threads.emplace_back([&, store, t] {
      for (;;) {
        auto c = store->claim("server-" + std::to_string(t % 2), at(1), at(3000));
        if (!c.ok()) {
          ADD_FAILURE() << c.status().message();
          return;
        }
        if (!c->has_value()) return;
        std::lock_guard<std::mutex> lock(m);
        claimed.insert((*c)->id);
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(claimed.size(), static_cast<size_t>(kJobs));
  EXPECT_EQ(std::set<int64_t>(claimed.begin(), claimed.end()).size(), claimed.size());
  EXPECT_EQ(*a->count(kRunning), kJobs);
  EXPECT_TRUE(a->shared_by_servers());
}

}  // namespace
}  // namespace icedem::storage
