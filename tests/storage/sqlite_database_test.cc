#include "storage/sqlite_database.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "support/temp_dir.h"

namespace icedem::storage {
namespace {

class SqliteDatabaseTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::fresh_temp_dir("icedem-db-test"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path() const { return (dir_ / "store.db").string(); }
  std::filesystem::path dir_;
};

TEST_F(SqliteDatabaseTest, OpensInWalWithFullSyncBusyTimeoutAndForeignKeys) {
  auto db = SqliteDatabase::Open(path(), {});
  ASSERT_TRUE(db.ok()) << db.status().message();
  EXPECT_EQ(*(*db)->query_text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(*(*db)->query_text("PRAGMA synchronous"), "2");  // FULL
  EXPECT_EQ(*(*db)->query_text("PRAGMA busy_timeout"), "5000");
  EXPECT_EQ(*(*db)->query_text("PRAGMA foreign_keys"), "1");
}

TEST_F(SqliteDatabaseTest, AppliesOnlyMigrationsNotYetApplied) {
  const std::vector<std::string> v1 = {"CREATE TABLE a (x INTEGER)"};
  const std::vector<std::string> v2 = {"CREATE TABLE a (x INTEGER)", "CREATE TABLE b (y INTEGER)"};
  {
    auto db = SqliteDatabase::Open(path(), v1);
    ASSERT_TRUE(db.ok()) << db.status().message();
    EXPECT_EQ((*db)->schema_version(), 1);
    ASSERT_TRUE((*db)->exec("INSERT INTO a VALUES (7)").ok());
  }
  {
    // Re-running migration 1 would fail (table exists): only 2 may run.
    auto db = SqliteDatabase::Open(path(), v2);
    ASSERT_TRUE(db.ok()) << db.status().message();
    EXPECT_EQ((*db)->schema_version(), 2);
    EXPECT_EQ(*(*db)->query_text("PRAGMA user_version"), "2");
    EXPECT_EQ(*(*db)->query_text("SELECT x FROM a"), "7");
    EXPECT_EQ(*(*db)->query_text("SELECT count(*) FROM b"), "0");
  }
}

TEST_F(SqliteDatabaseTest, RefusesADatabaseNewerThanTheBuild) {
  ASSERT_TRUE(SqliteDatabase::Open(path(), {"CREATE TABLE a (x)", "CREATE TABLE b (y)"}).ok());
  auto db = SqliteDatabase::Open(path(), {"CREATE TABLE a (x)"});
  ASSERT_FALSE(db.ok());
  EXPECT_NE(db.status().message().find("newer than this build"), std::string::npos);
}

TEST_F(SqliteDatabaseTest, FailedMigrationRollsBackAndReports) {
  auto db = SqliteDatabase::Open(path(), {"CREATE TABLE a (x)", "THIS IS NOT SQL"});
  ASSERT_FALSE(db.ok());
  EXPECT_NE(db.status().message().find("migration 2 failed"), std::string::npos);
  auto again = SqliteDatabase::Open(path(), {"CREATE TABLE a (x)"});
  ASSERT_TRUE(again.ok()) << again.status().message();
  EXPECT_EQ((*again)->schema_version(), 1);
}

TEST_F(SqliteDatabaseTest, UnopenablePathIsAnError) {
  auto db = SqliteDatabase::Open((dir_ / "missing-dir" / "x.db").string(), {});
  ASSERT_FALSE(db.ok());
  EXPECT_NE(db.status().message().find("cannot open database"), std::string::npos);
}

}  // namespace
}  // namespace icedem::storage
