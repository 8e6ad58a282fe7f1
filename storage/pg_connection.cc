#include "storage/pg_connection.h"

#include <charconv>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace icedem::storage {

namespace {

// libpq prints NOTICEs (e.g. "relation ... already exists, skipping") to stderr: the
// service's log is not the place for them. One kind matters: a FATAL that arrives while
// the connection is idle is the server saying goodbye (a restart, a failover,
// pg_terminate_backend), and libpq hands it here instead of closing the connection.
void on_notice(void* said_goodbye, const PGresult* r) {
  const char* severity = PQresultErrorField(r, PG_DIAG_SEVERITY_NONLOCALIZED);
  if (severity != nullptr &&
      (std::strcmp(severity, "FATAL") == 0 || std::strcmp(severity, "PANIC") == 0)) {
    *static_cast<bool*>(said_goodbye) = true;
  }
}

// The SQLSTATE classes that say "try again later" rather than "this is a bug"
// (PostgreSQL's Appendix A: errcodes).
bool transient_sqlstate(const std::string& code) {
  const std::string cls = code.substr(0, 2);
  return cls == "08" ||  // connection exception
         cls == "40" ||  // transaction rollback: serialization failure, deadlock
         cls == "53" ||  // insufficient resources: disk full, out of memory, too many connections
         cls ==
             "57" ||  // operator intervention: admin shutdown, crash shutdown, cannot connect now
         cls == "58" ||    // system error: I/O
         code == "55P03";  // lock not available
}

}  // namespace

PgValue PgValue::text(std::string s) {
  PgValue v;
  v.data = std::move(s);
  // Binary format, with its length: in text format libpq would stop at a NUL byte and
  // store the rest of the value silently cut; sent whole, PostgreSQL refuses a NUL (or
  // bad UTF-8) with SQLSTATE 22021, which is InvalidArgument.
  v.binary = true;
  return v;
}

PgValue PgValue::text_or_null(std::string s) {
  PgValue v = text(std::move(s));
  v.null = v.data.empty();
  return v;
}

PgValue PgValue::int8(int64_t n) {
  PgValue v;
  v.data = std::to_string(n);
  v.type_oid = 20;
  return v;
}

PgValue PgValue::float8(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  PgValue v;
  v.data.assign(buf, r.ptr);
  v.type_oid = 701;
  return v;
}

PgValue PgValue::bytes(const unsigned char* p, size_t n) {
  PgValue v;
  if (n > 0) v.data.assign(reinterpret_cast<const char*>(p), n);
  v.type_oid = 17;
  v.binary = true;
  return v;
}

PgResult& PgResult::operator=(PgResult&& o) noexcept {
  if (this != &o) {
    PQclear(r_);
    r_ = o.r_;
    o.r_ = nullptr;
  }
  return *this;
}

PgResult::~PgResult() {
  PQclear(r_);
}

int PgResult::rows() const {
  return r_ ? PQntuples(r_) : 0;
}

int64_t PgResult::affected() const {
  const char* n = r_ ? PQcmdTuples(r_) : "";
  return *n ? std::strtoll(n, nullptr, 10) : 0;
}

bool PgResult::is_null(int row, int col) const {
  return PQgetisnull(r_, row, col) != 0;
}

std::string PgResult::text(int row, int col) const {
  if (is_null(row, col)) return {};
  return std::string(PQgetvalue(r_, row, col), static_cast<size_t>(PQgetlength(r_, row, col)));
}

int64_t PgResult::int64(int row, int col) const {
  if (is_null(row, col)) return 0;
  return std::strtoll(PQgetvalue(r_, row, col), nullptr, 10);
}

double PgResult::real(int row, int col) const {
  if (is_null(row, col)) return 0.0;
  const char* p = PQgetvalue(r_, row, col);
  double v = 0.0;
  std::from_chars(p, p + PQgetlength(r_, row, col), v);
  return v;
}

std::string PgResult::bytea_at(int row, int col) const {
  if (is_null(row, col)) return {};
  size_t n = 0;
  unsigned char* bytes =
      PQunescapeBytea(reinterpret_cast<const unsigned char*>(PQgetvalue(r_, row, col)), &n);
  if (!bytes) return {};
  std::string out(reinterpret_cast<const char*>(bytes), n);
  PQfreemem(bytes);
  return out;
}

PgConnection::PgConnection(std::string url, std::string session_options)
    : url_(std::move(url)), session_options_(std::move(session_options)) {}

PgConnection::~PgConnection() {
  if (conn_) PQfinish(conn_);
}

Status PgConnection::ensure_connected() {
  if (conn_ && PQstatus(conn_) == CONNECTION_OK && PQtransactionStatus(conn_) == PQTRANS_IDLE) {
    // An idle pooled connection still looks connected to libpq after the database
    // restarted or dropped it: the server's goodbye (a FATAL message, then EOF) waits
    // unread in the socket. Reading and parsing what is there (the socket is
    // non-blocking: this returns at once when nothing is) finds such a connection
    // *before* anything is sent on it, so it is replaced here and the caller's
    // statement runs on a fresh one instead of failing with a 503. Inside a transaction
    // nothing is replaced: a broken transaction must fail, never go on elsewhere.
    const bool read = PQconsumeInput(conn_) == 1;
    if (read) (void)PQisBusy(conn_);  // parses the input: a FATAL reaches on_notice
    if (read && !said_goodbye_ && PQstatus(conn_) == CONNECTION_OK) return Status::Ok();
  } else if (conn_ && PQstatus(conn_) == CONNECTION_OK) {
    return Status::Ok();
  }
  said_goodbye_ = false;
  if (conn_) {
    PQreset(conn_);  // same parameters, a fresh connection
  } else {
    // Defaults first, then the URL (expanded in place of dbname), so that the URL's
    // own settings win. Without these a database host that vanished without closing
    // its connections (a network cut, a failover) would hold a caller for the kernel's
    // TCP timeouts (minutes to hours): 5 s to connect, and an open connection found
    // dead within about 30 s (keepalives, and unacknowledged data after 30 s). The
    // caller's session settings go in `options`.
    const char* keys[] = {"connect_timeout",
                          "application_name",
                          "keepalives_idle",
                          "keepalives_interval",
                          "keepalives_count",
                          "tcp_user_timeout",
                          "options",
                          "dbname",
                          nullptr};
    const char* values[] = {
        "5", "icedem", "10", "5", "3", "30000", session_options_.c_str(), url_.c_str(), nullptr};
    conn_ = PQconnectdbParams(keys, values, 1);
  }
  if (!conn_) return Status::Unavailable("cannot connect to PostgreSQL: out of memory");
  if (PQstatus(conn_) != CONNECTION_OK) {
    std::string msg = PQerrorMessage(conn_);
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    return Status::Unavailable("cannot connect to PostgreSQL: " + msg);
  }
  PQsetNoticeReceiver(conn_, on_notice, &said_goodbye_);
  return Status::Ok();
}

Status PgConnection::result_status(PGresult* r, const std::string& what) {
  const ExecStatusType st = r ? PQresultStatus(r) : PGRES_FATAL_ERROR;
  if (st == PGRES_COMMAND_OK || st == PGRES_TUPLES_OK) return Status::Ok();
  std::string msg = r ? PQresultErrorMessage(r) : "";
  if (msg.empty()) msg = PQerrorMessage(conn_);
  while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
  const char* state = r ? PQresultErrorField(r, PG_DIAG_SQLSTATE) : nullptr;
  const std::string code = state ? state : "";
  msg = what + ": " + msg + (code.empty() ? "" : " (SQLSTATE " + code + ")");
  // A connection that broke has no SQLSTATE from the server; the next call reconnects.
  if (PQstatus(conn_) != CONNECTION_OK || code.empty() || transient_sqlstate(code)) {
    return Status::Unavailable(std::move(msg));
  }
  const std::string cls = code.substr(0, 2);
  if (cls == "22" || cls == "54") return Status::InvalidArgument(std::move(msg));
  return Status::Internal(std::move(msg));
}

Result<PgResult> PgConnection::exec(const std::string& sql, const std::vector<PgValue>& params,
                                    const std::string& what) {
  if (Status s = ensure_connected(); !s.ok()) return s;
  std::vector<Oid> types(params.size());
  std::vector<const char*> values(params.size());
  std::vector<int> lengths(params.size());
  std::vector<int> formats(params.size());
  for (size_t i = 0; i < params.size(); ++i) {
    types[i] = params[i].type_oid;
    values[i] = params[i].null ? nullptr : params[i].data.c_str();
    lengths[i] = static_cast<int>(params[i].data.size());
    formats[i] = params[i].binary ? 1 : 0;
  }
  PgResult r(PQexecParams(conn_, sql.c_str(), static_cast<int>(params.size()), types.data(),
                          values.data(), lengths.data(), formats.data(), 0));
  if (Status s = result_status(r.raw(), what); !s.ok()) return s;
  return r;
}

Status PgConnection::exec_script(const std::string& sql, const std::string& what) {
  if (Status s = ensure_connected(); !s.ok()) return s;
  PgResult r(PQexec(conn_, sql.c_str()));
  return result_status(r.raw(), what);
}

bool PgConnection::in_transaction() const {
  if (!conn_ || PQstatus(conn_) != CONNECTION_OK) return false;
  const PGTransactionStatusType t = PQtransactionStatus(conn_);
  return t == PQTRANS_INTRANS || t == PQTRANS_INERROR;
}

PgTransaction::~PgTransaction() {
  if (active_ && c_.in_transaction()) {
    // Best effort: if even this fails the connection is broken, and the server rolls
    // the transaction back when it notices.
    (void)c_.exec_script("ROLLBACK", "cannot roll back");
  }
}

Status PgTransaction::begin(const char* begin_sql) {
  if (Status s = c_.exec_script(begin_sql, "cannot start a transaction"); !s.ok()) return s;
  active_ = true;
  return Status::Ok();
}

Status PgTransaction::commit() {
  Status s = c_.exec_script("COMMIT", "cannot commit");
  active_ = false;
  return s;
}

PgPool::PgPool(std::string url, int size, const std::string& session_options) {
  for (int i = 0; i < size; ++i) {
    idle_.push_back(std::make_unique<PgConnection>(url, session_options));
  }
}

PgPool::Lease PgPool::acquire() {
  std::unique_lock<std::mutex> lock(mutex_);
  available_.wait(lock, [&] { return !idle_.empty(); });
  std::unique_ptr<PgConnection> c = std::move(idle_.back());
  idle_.pop_back();
  return Lease(this, std::move(c));
}

void PgPool::give_back(std::unique_ptr<PgConnection> c) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    idle_.push_back(std::move(c));
  }
  available_.notify_one();
}

PgPool::Lease::~Lease() {
  if (c_) pool_->give_back(std::move(c_));
}

}  // namespace icedem::storage
