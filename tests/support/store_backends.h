// The JobStore backends the conformance suites (tests/storage) run against: SQLite in a
// temporary file, and PostgreSQL in a database of its own on the test binary's one
// throwaway cluster (support/pg_cluster.h), started at the first PostgreSQL test and
// stopped when the binary ends. Each backend also gives a raw SQL connection beside
// the store (what another process, or an operator, would see) and the few things the
// suites must do differently per database (hex of a blob, injecting a failed insert).
//
// JobStoreSuite is the fixture: parameterised by backend, named "sqlite" and
// "postgres" in test names; without PostgreSQL the postgres instances are SKIPPED,
// saying why, never passed.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

#include "storage/job_store.h"
#include "storage/pg_connection.h"
#include "storage/postgres_job_store.h"
#include "storage/sqlite_job_store.h"
#include "support/pg_cluster.h"
#include "support/store_time.h"
#include "support/temp_dir.h"

namespace icedem::test {

enum class Backend { kSqlite, kPostgres };

inline std::string backend_name(const ::testing::TestParamInfo<Backend>& info) {
  return info.param == Backend::kSqlite ? "sqlite" : "postgres";
}
// For gtest's messages and CTest's test names.
inline void PrintTo(Backend b, std::ostream* os) {
  *os << (b == Backend::kSqlite ? "sqlite" : "postgres");
}

// A second, raw connection to an SQLite store's file.
class RawDb {
 public:
  explicit RawDb(const std::string& path) {
    if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) ADD_FAILURE() << sqlite3_errmsg(db_);
  }
  ~RawDb() { sqlite3_close(db_); }
  RawDb(const RawDb&) = delete;
  RawDb& operator=(const RawDb&) = delete;
  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      ADD_FAILURE() << sql << ": " << (err ? err : "?");
    }
    sqlite3_free(err);
  }
  // Column `column` of the first row, as text.
  std::string text(const std::string& sql, int column = 0) {
    sqlite3_stmt* s = nullptr;
    std::string out;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) == SQLITE_OK &&
        sqlite3_step(s) == SQLITE_ROW && sqlite3_column_text(s, column)) {
      out = reinterpret_cast<const char*>(sqlite3_column_text(s, column));
    }
    sqlite3_finalize(s);
    return out;
  }

 private:
  sqlite3* db_ = nullptr;
};

// The test binary's PostgreSQL cluster: started by the first caller, stopped by the
// global environment's TearDown at the end of the binary. nullptr (and *why) when
// PostgreSQL cannot run here.
class PgEnvironment : public ::testing::Environment {
 public:
  static PgCluster* cluster(std::string* why) {
    static std::once_flag once;
    std::call_once(once, [] {
      instance()->cluster_ = std::make_unique<PgCluster>();
      if (!instance()->cluster_->start(&instance()->why_)) instance()->cluster_.reset();
    });
    *why = instance()->why_;
    return instance()->cluster_.get();
  }
  void TearDown() override { cluster_.reset(); }
  static PgEnvironment* instance() {
    static PgEnvironment* env = new PgEnvironment;
    return env;
  }

 private:
  std::unique_ptr<PgCluster> cluster_;
  std::string why_;
};

// Registered before main (gtest owns it), so that its TearDown stops the cluster.
inline ::testing::Environment* const kPgEnvironment =
    ::testing::AddGlobalTestEnvironment(PgEnvironment::instance());

class StoreBackend {
 public:
  virtual ~StoreBackend() = default;
  // The test's store; every call opens the same data (a reopen).
  virtual std::unique_ptr<storage::JobStore> open() = 0;
  // The first column of the first row of `sql` on a raw connection ("" when none).
  virtual std::string text(const std::string& sql) = 0;
  virtual void exec(const std::string& sql) = 0;
  // SQL for the upper-case hex digits of blob column `column`.
  virtual std::string hex(const std::string& column) const = 0;
  // Makes every later insert of a frame whose svg is `svg` fail with "injected failure".
  virtual void fail_frame_inserts(const std::string& svg) = 0;
  // Checks the schema version the store recorded (and, for SQLite, its journal mode).
  virtual void expect_current_schema() = 0;
};

class SqliteBackend : public StoreBackend {
 public:
  SqliteBackend() : dir_(fresh_temp_dir("icedem-jobstore-test")) {}
  ~SqliteBackend() override { std::filesystem::remove_all(dir_); }
  std::string path() const { return (dir_ / "jobs.db").string(); }
  std::unique_ptr<storage::JobStore> open() override {
    auto s = storage::SqliteJobStore::Open(path());
    EXPECT_TRUE(s.ok()) << s.status().message();
    return s.ok() ? std::move(*s) : nullptr;
  }
  std::string text(const std::string& sql) override { return RawDb(path()).text(sql); }
  void exec(const std::string& sql) override { RawDb(path()).exec(sql); }
  std::string hex(const std::string& column) const override { return "hex(" + column + ")"; }
  void fail_frame_inserts(const std::string& svg) override {
    exec("CREATE TRIGGER inject_failure BEFORE INSERT ON job_frames WHEN NEW.svg = '" + svg +
         "' BEGIN SELECT RAISE(ABORT, 'injected failure'); END");
  }
  void expect_current_schema() override {
    EXPECT_EQ(text("PRAGMA user_version"),
              std::to_string(storage::SqliteJobStore::schema_version()));
    EXPECT_EQ(storage::SqliteJobStore::schema_version(), 4);
    EXPECT_EQ(text("PRAGMA journal_mode"), "wal");
  }

 private:
  std::filesystem::path dir_;
};

class PostgresBackend : public StoreBackend {
 public:
  // A fresh database on the shared cluster.
  explicit PostgresBackend(PgCluster* cluster) : cluster_(cluster), admin_(cluster->url()) {
    static std::atomic<int> counter{0};
    // Appended piece by piece: GCC 12 at -O2 warns falsely (-Wrestrict) on a
    // "literal" + std::string chain here.
    db_ = "t";
    db_ += std::to_string(getpid());
    db_ += '_';
    db_ += std::to_string(counter++);
    admin_exec("DROP DATABASE IF EXISTS " + db_);
    admin_exec("CREATE DATABASE " + db_);
    raw_ = std::make_unique<storage::PgConnection>(url());
  }
  ~PostgresBackend() override {
    raw_.reset();
    // FORCE: a store a test leaked would otherwise keep the database.
    admin_exec("DROP DATABASE IF EXISTS " + db_ + " WITH (FORCE)");
  }
  std::string url() const { return cluster_->url(db_); }
  std::unique_ptr<storage::JobStore> open() override {
    auto s = storage::PostgresJobStore::Open(url());
    EXPECT_TRUE(s.ok()) << s.status().message();
    return s.ok() ? std::move(*s) : nullptr;
  }
  std::string text(const std::string& sql) override {
    auto r = raw_->exec(sql, {}, "raw query");
    EXPECT_TRUE(r.ok()) << sql << ": " << r.status().message();
    return r.ok() && r->rows() > 0 ? r->text(0, 0) : std::string();
  }
  void exec(const std::string& sql) override {
    const Status s = raw_->exec_script(sql, "raw statement");
    EXPECT_TRUE(s.ok()) << sql << ": " << s.message();
  }
  std::string hex(const std::string& column) const override {
    return "upper(encode(" + column + ", 'hex'))";
  }
  void fail_frame_inserts(const std::string& svg) override {
    exec(
        "CREATE FUNCTION inject_failure() RETURNS trigger LANGUAGE plpgsql AS $$ BEGIN "
        "IF NEW.svg = convert_to('" +
        svg +
        "', 'UTF8') THEN RAISE EXCEPTION 'injected failure'; "
        "END IF; RETURN NEW; END $$; "
        "CREATE TRIGGER inject_failure BEFORE INSERT ON job_frames FOR EACH ROW "
        "EXECUTE FUNCTION inject_failure()");
  }
  void expect_current_schema() override {
    EXPECT_EQ(text("SELECT max(version) FROM icedem_schema"),
              std::to_string(storage::PostgresJobStore::schema_version()));
    EXPECT_EQ(text("SELECT count(*) FROM icedem_schema"),
              std::to_string(storage::PostgresJobStore::schema_version()));
  }

 private:
  void admin_exec(const std::string& sql) {
    const Status s = admin_.exec_script(sql, "admin statement");
    EXPECT_TRUE(s.ok()) << sql << ": " << s.message();
  }
  PgCluster* cluster_;
  storage::PgConnection admin_;
  std::string db_;
  std::unique_ptr<storage::PgConnection> raw_;
};

// The fixture of the conformance suites: store_ is the backend's store, open.
class JobStoreSuite : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    if (GetParam() == Backend::kSqlite) {
      backend_ = std::make_unique<SqliteBackend>();
    } else {
      std::string why;
      PgCluster* cluster = PgEnvironment::cluster(&why);
      if (!cluster) GTEST_SKIP() << "PostgreSQL tests skipped: " << why;
      backend_ = std::make_unique<PostgresBackend>(cluster);
    }
    store_ = backend_->open();
    ASSERT_NE(store_, nullptr);
  }
  void TearDown() override {
    store_.reset();
    backend_.reset();
  }
  void reopen() {
    store_.reset();
    store_ = backend_->open();
    ASSERT_NE(store_, nullptr);
  }

  int64_t create(const std::string& scenario = "{}") {
    storage::NewJob j;
    j.scenario_json = scenario;
    j.created = at(0);
    auto c = store_->create(j);
    EXPECT_TRUE(c.ok()) << c.status().message();
    return c.ok() ? c->job.id : 0;
  }
  storage::JobRecord claim(const std::string& owner, const std::string& expiry = at(3000)) {
    auto c = store_->claim(owner, at(10), expiry);
    EXPECT_TRUE(c.ok()) << c.status().message();
    EXPECT_TRUE(c.ok() && c->has_value());
    return c.ok() && c->has_value() ? **c : storage::JobRecord{};
  }
  storage::JobRecord get(int64_t id) {
    auto j = store_->get(id);
    EXPECT_TRUE(j.ok()) << j.status().message();
    return j.ok() ? *j : storage::JobRecord{};
  }
  int64_t count(const std::string& status) {
    auto n = store_->count(status);
    EXPECT_TRUE(n.ok()) << n.status().message();
    return n.ok() ? *n : -1;
  }
  // One page of a listing: the ids in the order listed, and the cursor to the next page
  // (0: none).
  struct Page {
    std::vector<int64_t> ids;
    int64_t next_before_id = -1;
  };
  Page list_page(const storage::ListQuery& q) {
    auto p = store_->list(q);
    EXPECT_TRUE(p.ok()) << p.status().message();
    Page page;
    if (!p.ok()) return page;
    for (const storage::JobRecord& j : p->jobs) page.ids.push_back(j.id);
    page.next_before_id = p->next_before_id;
    return page;
  }
  // Job `id` back in the queue (accepted, owned by nobody) after `attempts` counted runs;
  // its record, for the caller's further checks.
  storage::JobRecord expect_back_in_queue(int64_t id, int attempts) {
    const storage::JobRecord j = get(id);
    EXPECT_EQ(j.status, storage::kAccepted) << "job " << id;
    EXPECT_EQ(j.lease_owner, "") << "job " << id;
    EXPECT_EQ(j.attempts, attempts) << "job " << id;
    return j;
  }

  std::unique_ptr<StoreBackend> backend_;
  std::unique_ptr<storage::JobStore> store_;
};

}  // namespace icedem::test
