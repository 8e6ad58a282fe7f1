#include "storage/sqlite_database.h"

#include <sqlite3.h>

#include <string>

namespace icedem::storage {

namespace {
Status sqlite_error(sqlite3* db, const std::string& what) {
  return Status::Unavailable(what + ": " + (db ? sqlite3_errmsg(db) : "out of memory"));
}
}  // namespace

Result<std::unique_ptr<SqliteDatabase>> SqliteDatabase::Open(
    const std::string& path, const std::vector<std::string>& migrations,
    const std::vector<std::string>& check_tables) {
  sqlite3* raw = nullptr;
  const int rc =
      sqlite3_open_v2(path.c_str(), &raw,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr);
  std::unique_ptr<SqliteDatabase> db(new SqliteDatabase(raw));
  if (rc != SQLITE_OK) return sqlite_error(raw, "cannot open database '" + path + "'");
  sqlite3_extended_result_codes(raw, 1);

  // journal_mode answers with the mode in force: check that WAL took. This is also the
  // first read of the file, where one that is not SQLite at all is found out.
  Result<std::string> mode = db->query_text("PRAGMA journal_mode=WAL");
  if (!mode.ok()) {
    return Status::FailedPrecondition("database '" + path + "' is not a usable SQLite database (" +
                                      sqlite3_errmsg(raw) + ")");
  }
  // An in-memory database has no file to journal to: SQLite keeps it in "memory"
  // mode, which is all it can be (it is gone with the process anyway).
  const bool in_memory = path == ":memory:";
  if (*mode != (in_memory ? "memory" : "wal")) {
    return Status::Unavailable("database '" + path + "' refused WAL mode (got '" + *mode +
                               "'); is it on a network filesystem?");
  }
  // Foreign keys stay off until the migrations are done: a migration that rebuilds a
  // table (SQLite's only way to change a constraint) must be able to drop the old one
  // without cascading to its children. The pragma is a no-op inside a transaction,
  // hence here.
  if (Status s = db->exec("PRAGMA synchronous=FULL; PRAGMA busy_timeout=5000;"
                          " PRAGMA foreign_keys=OFF;");
      !s.ok()) {
    return s;
  }

  // A damaged file (pages overwritten, truncated) would otherwise open fine and fail
  // every later query. quick_check walks b-tree pages (not index contents, which
  // integrity_check also compares): linear in what it checks, so `check_tables`
  // bounds it to the tables every call needs (docs/storage.md has the figures).
  std::vector<std::string> checks;
  if (check_tables.empty()) checks.push_back("PRAGMA quick_check(1)");
  for (const std::string& table : check_tables) {
    Result<std::string> exists = db->query_text(
        "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = '" + table + "'");
    if (exists.ok() && *exists == "1") checks.push_back("PRAGMA quick_check(" + table + ")");
  }
  for (const std::string& sql : checks) {
    Result<std::string> check = db->query_text(sql);
    if (!check.ok() || *check != "ok") {
      return Status::FailedPrecondition(
          "database '" + path + "' is damaged (" + sql + ": " +
          (check.ok() ? *check : check.status().message()) +
          "); restore it from a backup, or move it away to start an empty store");
    }
  }

  Result<std::string> version = db->query_text("PRAGMA user_version");
  if (!version.ok()) return version.status();
  int current = std::stoi(*version);
  if (current > static_cast<int>(migrations.size())) {
    return Status::FailedPrecondition("database '" + path + "' has schema version " +
                                      std::to_string(current) + ", newer than this build's " +
                                      std::to_string(migrations.size()));
  }
  for (int k = current; k < static_cast<int>(migrations.size()); ++k) {
    const std::string sql = "BEGIN IMMEDIATE; " + migrations[static_cast<size_t>(k)] +
                            "; PRAGMA user_version=" + std::to_string(k + 1) + "; COMMIT;";
    if (Status s = db->exec(sql); !s.ok()) {
      (void)db->exec("ROLLBACK");
      return Status::Unavailable("migration " + std::to_string(k + 1) + " failed: " + s.message());
    }
  }
  if (Status s = db->exec("PRAGMA foreign_keys=ON;"); !s.ok()) return s;
  db->schema_version_ = static_cast<int>(migrations.size());
  return db;
}

SqliteDatabase::~SqliteDatabase() {
  sqlite3_close_v2(db_);
}

Status SqliteDatabase::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    return Status::Unavailable(msg);
  }
  return Status::Ok();
}

Result<std::string> SqliteDatabase::query_text(const std::string& sql) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    return sqlite_error(db_, "prepare failed");
  }
  std::string out;
  const int rc = sqlite3_step(stmt);
  if (rc == SQLITE_ROW) {
    const unsigned char* text = sqlite3_column_text(stmt, 0);
    if (text) out = reinterpret_cast<const char*>(text);
  }
  sqlite3_finalize(stmt);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) return sqlite_error(db_, "query failed");
  return out;
}

}  // namespace icedem::storage
