// `icedem serve --db :memory:`: the SQLite store in memory, for other teams' tests that
// want no file. The exclusive lock (a "<path>.lock" file) and WAL (a "-wal" file next to
// the database) are file things: in memory neither applies, and nothing may be written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "storage/sqlite_job_store.h"
#include "support/store_time.h"
#include "support/temp_dir.h"

namespace icedem::storage {
namespace {

using test::at;

class MemoryStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::fresh_temp_dir("icedem-memory-store-test");
    old_cwd_ = std::filesystem::current_path();
    // A relative ":memory:.lock" or ":memory:-wal" would land here.
    std::filesystem::current_path(dir_);
  }
  void TearDown() override {
    std::filesystem::current_path(old_cwd_);
    std::filesystem::remove_all(dir_);
  }
  static std::unique_ptr<JobStore> open_exclusive() {
    SqliteJobStoreOptions options;
    options.exclusive = true;  // as `icedem serve` opens its store
    auto s = SqliteJobStore::Open(":memory:", options);
    EXPECT_TRUE(s.ok()) << s.status().message();
    return s.ok() ? std::move(*s) : nullptr;
  }
  std::filesystem::path dir_, old_cwd_;
};

NewJob job(const std::string& scenario) {
  NewJob j;
  j.scenario_json = scenario;
  j.created = at(0);
  return j;
}

TEST_F(MemoryStoreTest, ServesTheWholeJobLifeAndWritesNoFile) {
  auto store = open_exclusive();
  ASSERT_NE(store, nullptr);
  auto created = store->create(job(R"({"type":"moored"})"));
  ASSERT_TRUE(created.ok()) << created.status().message();
  const int64_t id = created->job.id;
  auto claimed = store->claim("w", at(1), at(100));
  ASSERT_TRUE(claimed.ok() && claimed->has_value());
  EXPECT_EQ((*claimed)->id, id);
  JobResult r;
  r.summary_json = R"({"peak_load_N":2.5})";
  r.series = {{"t_s", {0.0, 0.5}}, {"load_N", {1.0, -0.0}}};
  r.frames_svg = {"<svg/>"};
  ASSERT_TRUE(store->complete(id, "w", r, at(2)).ok());
  EXPECT_EQ(store->get(id)->status, kSuccessful);
  EXPECT_EQ(*store->summary(id), r.summary_json);
  auto series = store->series(id);
  ASSERT_TRUE(series.ok());
  ASSERT_EQ(series->size(), 2u);
  EXPECT_EQ((*series)[1].values, r.series[1].values);
  EXPECT_EQ(*store->frame_count(id), 1);
  // Nothing on disk: no database, lock, WAL or journal file under any name.
  EXPECT_TRUE(std::filesystem::is_empty(dir_));
}

TEST_F(MemoryStoreTest, TwoExclusiveStoresInOneProcessAreSeparate) {
  // A file store refuses a second exclusive open; two in-memory stores share nothing,
  // so both open, and a job in one is not in the other.
  auto a = open_exclusive();
  auto b = open_exclusive();
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  ASSERT_TRUE(a->create(job("{}")).ok());
  EXPECT_EQ(*a->count(""), 1);
  EXPECT_EQ(*b->count(""), 0);
  EXPECT_TRUE(std::filesystem::is_empty(dir_));
}

TEST_F(MemoryStoreTest, AFileStoreStillInsistsOnWal) {
  // The "memory" journal is accepted for ":memory:" only: a file keeps WAL.
  auto s = SqliteJobStore::Open((dir_ / "jobs.db").string());
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_TRUE(std::filesystem::exists(dir_ / "jobs.db-wal"));
}

}  // namespace
}  // namespace icedem::storage
