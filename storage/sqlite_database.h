// SqliteDatabase: one SQLite connection configured the way every icedem connection
// must be (docs/storage.md, "Connection and pragmas"):
//   journal_mode=WAL        readers never block the writer, nor it them (":memory:"
//                           keeps SQLite's "memory" journal: there is no file);
//   synchronous=FULL        a committed transaction survives a power loss (NORMAL
//                           could roll the last ones back); the job store writes a
//                           few rows per job, so the extra fsync costs nothing we see;
//   busy_timeout=5000 ms    a second connection waits instead of failing at once;
//   foreign_keys=ON        (after the migrations, which run with it off).
// Schema migrations are numbered and recorded in PRAGMA user_version; Open applies
// the ones not yet applied, each in its own BEGIN IMMEDIATE transaction. Before that,
// Open refuses (FailedPrecondition, naming the file) a file that is not SQLite or
// fails PRAGMA quick_check (of the whole file, or of the tables named).
//
// Thread safety: a connection is used by one thread at a time (the caller serialises).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/status.h"

struct sqlite3;

namespace icedem::storage {

class SqliteDatabase {
 public:
  // Opens (creating when absent) the database file at `path` and applies
  // `migrations[k]` for every k >= the file's user_version.
  static Result<std::unique_ptr<SqliteDatabase>> Open(
      const std::string& path, const std::vector<std::string>& migrations,
      const std::vector<std::string>& check_tables = {});
  ~SqliteDatabase();
  SqliteDatabase(const SqliteDatabase&) = delete;
  SqliteDatabase& operator=(const SqliteDatabase&) = delete;

  // Runs SQL statements that return no rows.
  Status exec(const std::string& sql);
  // The first column of the first row of a query, as text ("" when no row).
  Result<std::string> query_text(const std::string& sql);
  int schema_version() const { return schema_version_; }
  sqlite3* handle() { return db_; }

 private:
  explicit SqliteDatabase(sqlite3* db) : db_(db) {}
  sqlite3* db_;
  int schema_version_ = 0;
};

}  // namespace icedem::storage
