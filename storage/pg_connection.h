// PgConnection: one libpq connection to PostgreSQL, owned (RAII), that reconnects by
// itself; PgResult: one owned PGresult; PgPool: a few connections shared by threads.
// Used by PostgresJobStore (storage/postgres_job_store.h); nothing here knows jobs.
//
// Every statement goes through PQexecParams with typed parameters (PgValue), so values
// are never spliced into SQL text and a parameter a statement does not use is no error.
// Results come back in text format; bytea columns are decoded with bytea_at().
//
// Errors are Status values: a lost or refused connection, a server shutting down, a
// serialisation failure, a deadlock or a lack of resources is Unavailable (worth
// retrying; the server answers 503); a violated constraint or an SQL error is Internal
// (our bug); a value the server rejects (bad encoding, too large) is InvalidArgument.
// After a connection is lost the failing call returns Unavailable and the next call on
// the same PgConnection connects again (PQreset), so a restarted database is picked up
// without restarting the service.
//
// Thread safety: a PgConnection is used by one thread at a time (PgPool hands each
// caller its own); PgPool itself may be used from any thread.
#pragma once

#include <libpq-fe.h>

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"

namespace icedem::storage {

// One statement parameter: its text (or bytes) and PostgreSQL type.
struct PgValue {
  std::string data;
  unsigned int type_oid = 25;  // text
  bool null = false;
  bool binary = false;  // sent as raw bytes with a length (format 1): text and bytea

  static PgValue text(std::string s);
  static PgValue text_or_null(std::string s);  // "" = NULL (absent key, absent time stamp)
  static PgValue int8(int64_t v);
  static PgValue float8(double v);  // shortest text that reads back to the same double
  static PgValue bytes(const unsigned char* p, size_t size_bytes);
};

class PgResult {
 public:
  PgResult() = default;
  explicit PgResult(PGresult* r) : r_(r) {}
  PgResult(PgResult&& o) noexcept : r_(o.r_) { o.r_ = nullptr; }
  PgResult& operator=(PgResult&& o) noexcept;
  ~PgResult();
  PgResult(const PgResult&) = delete;
  PgResult& operator=(const PgResult&) = delete;

  PGresult* raw() const { return r_; }  // still owned by this
  int rows() const;
  // Rows an INSERT/UPDATE/DELETE touched.
  int64_t affected() const;
  bool is_null(int row, int col) const;
  std::string text(int row, int col) const;  // "" for NULL
  int64_t int64(int row, int col) const;     // 0 for NULL
  double real(int row, int col) const;       // exact: the server prints round-trip digits
  // A bytea column, decoded from the server's hex text.
  std::string bytea_at(int row, int col) const;

 private:
  PGresult* r_ = nullptr;
};

class PgConnection {
 public:
  // `url`: a postgres:// or postgresql:// URL or a libpq key=value string. Nothing is
  // connected until the first statement. `session_options`: libpq's `options` for the
  // session (server settings as "-c name=value ..."; the URL's own `options` wins).
  explicit PgConnection(std::string url, std::string session_options = "");
  ~PgConnection();
  PgConnection(const PgConnection&) = delete;
  PgConnection& operator=(const PgConnection&) = delete;

  // Connects when not connected (first use, or after the connection was lost).
  Status ensure_connected();
  // One statement with parameters $1..$n. `what` starts the error message.
  Result<PgResult> exec(const std::string& sql, const std::vector<PgValue>& params,
                        const std::string& what);
  // Statements without parameters, several separated by ';' (migrations, BEGIN, ...).
  Status exec_script(const std::string& sql, const std::string& what);
  // True while inside a transaction block that is not yet committed or rolled back.
  bool in_transaction() const;

 private:
  Status result_status(PGresult* r, const std::string& what);
  std::string url_;
  std::string session_options_;
  PGconn* conn_ = nullptr;
  bool said_goodbye_ = false;  // the server sent FATAL while idle (see ensure_connected)
};

// BEGIN ... COMMIT on one connection; rolls back when destroyed before commit() (any
// error path). A lost connection has rolled back already, on the server's side.
class PgTransaction {
 public:
  explicit PgTransaction(PgConnection& c) : c_(c) {}
  ~PgTransaction();
  PgTransaction(const PgTransaction&) = delete;
  PgTransaction& operator=(const PgTransaction&) = delete;
  // `begin_sql`: "BEGIN", or e.g. "BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY".
  Status begin(const char* begin_sql = "BEGIN");
  Status commit();

 private:
  PgConnection& c_;
  bool active_ = false;
};

// A fixed number of connections, each connected on first use. acquire() waits while
// every connection is in use, so at most `size` statements run at once per process.
class PgPool {
 public:
  PgPool(std::string url, int size, const std::string& session_options = "");

  class Lease {
   public:
    Lease(PgPool* pool, std::unique_ptr<PgConnection> c) : pool_(pool), c_(std::move(c)) {}
    Lease(Lease&&) = default;
    ~Lease();
    PgConnection& operator*() { return *c_; }
    PgConnection* operator->() { return c_.get(); }

   private:
    PgPool* pool_;
    std::unique_ptr<PgConnection> c_;
  };
  Lease acquire();

 private:
  void give_back(std::unique_ptr<PgConnection> c);
  std::mutex mutex_;
  std::condition_variable available_;
  std::vector<std::unique_ptr<PgConnection>> idle_;
};

}  // namespace icedem::storage
