// HttpService: the icedem HTTP/1.1 front end, event-driven on Boost.Beast + Asio.
//
// A few io threads (ServiceOptions::http_threads) serve every connection; a
// connection holds no thread while it waits, so slow or idle clients cost a socket
// and a timer, not a thread. Each connection has deadlines (the whole request head,
// the body, each response write, the keep-alive idle time) and a request cap, and
// the service caps the number of connections (beyond it: 503 with Retry-After, then
// close). Route handlers run on the io threads: they must be short (SQLite reads).
//
// Every request is bounded before any handler runs (docs/api.md "Limits, timeouts and
// caching"): header section 16 KiB and 100 fields (431), target 8 KiB (414), body
// max_body_bytes (413, checked on Content-Length before reading, and while reading a
// chunked body), 64 query parameters (400), path and query valid UTF-8 once decoded
// (400), no Content-Encoding but identity (415, nothing is ever inflated), Host in the
// allowed set (421). Range is ignored (a full 200). `Expect: 100-continue` gets its
// 100 only once the head passed these checks.
//
// Every error leaves as application/problem+json; an unmatched path is a 404, a known
// path with a method it does not serve a 405 with Allow, OPTIONS a 204 with Allow,
// HEAD the GET answer without its body. An exception in a handler is logged and
// becomes a 500 that does not show its text. Every 503 carries Retry-After, every
// answer X-Content-Type-Options: nosniff; a 200 GET with an ETag gets a 304 when
// If-None-Match matches it. One access-log line per request goes to `log`.
//
// Lifecycle: construct, route(), bind() (port 0 picks a free one), then listen()
// blocks on the calling thread until stop() is called from any thread (stop() is
// thread safe, idempotent, and may come before listen() starts). stop() closes the
// listening socket and idle connections at once, lets requests being handled finish
// (their connections close after the answer), and closes whatever remains after 1 s.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>
#include <regex>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "server/http_message.h"

namespace icedem::server {

struct ServiceOptions {
  std::string host = "127.0.0.1";      // listen address; "0.0.0.0" to serve beyond loopback
  int port = 8080;                     // 0 = any free port (see HttpService::port())
  int http_threads = 4;                // io threads serving every connection
  int header_timeout_s = 10;           // the whole request head (request line and headers)
  int body_timeout_s = 30;             // the whole body, once the head is in
  int write_timeout_s = 10;            // each response write
  int keep_alive_timeout_s = 5;        // an idle keep-alive connection is closed after this
  int keep_alive_max_requests = 1000;  // requests per connection, then it is closed
  int max_connections = 1024;          // open connections; beyond it: 503 + Retry-After
  size_t max_body_bytes = 8u << 20;    // 8 MiB: a large explicit ice field fits
  // Host header values accepted (with or without ":port"); empty: derived from `host`
  // (loopback: 127.0.0.1, localhost, [::1]; 0.0.0.0 or ::: any; else `host` itself).
  std::vector<std::string> allowed_hosts;
  bool access_log = true;
  // This process's name among several servers on one store: in the health probes'
  // answers and in /metrics (icedem_server_info). "" when not given.
  std::string server_id;
  // Test seam: called on an io thread with each accepted socket's descriptor, after
  // the service has set its options (tests read them back with getsockopt).
  std::function<void(int native_socket)> on_accept;
};

// The fixed request limits (docs/api.md).
inline constexpr size_t kMaxHeaderBytes = 16 * 1024;
inline constexpr size_t kMaxHeaderFields = 100;
inline constexpr size_t kMaxTargetBytes = 8 * 1024;
inline constexpr size_t kMaxQueryParams = 64;
// A path segment longer than this matches no route (ids, names and frame files are
// short): it is answered 404 before any std::regex sees it, since libstdc++ matches
// by recursion, a few stack frames per character.
inline constexpr size_t kMaxPathSegmentBytes = 256;
// A connection's read buffer: a request head plus one read. The body's bytes move to
// the request as they are parsed, so only a chunk-size line or a trailer that never
// ends could fill it (400, connection closed) instead of growing without bound.
inline constexpr size_t kMaxSessionBufferBytes = kMaxHeaderBytes + 64 * 1024;
inline constexpr int kRetryAfterS = 5;  // Retry-After given to a 503 that has none

class HttpService {
 public:
  // `log` receives access-log lines; it must outlive the service.
  HttpService(ServiceOptions options, std::ostream& log);
  ~HttpService();
  HttpService(const HttpService&) = delete;
  HttpService& operator=(const HttpService&) = delete;

  // Binds the listening socket (backlog SOMAXCONN). On success port() is the bound port.
  Status bind();
  // Serves until stop(). REQUIRES: bind() succeeded.
  Status listen();
  void stop();
  int port() const { return port_; }
  const std::string& server_id() const { return options_.server_id; }

  using Handler = std::function<void(const HttpRequest&, HttpResponse&)>;
  // Installs `handler` for `method` (any token: "GET", "POST", "DELETE", "PUT"...; GET
  // also answers HEAD) on the decoded paths that `pattern` (a std::regex) matches
  // whole, with the match in req.matches. The first installed route that matches path
  // and method serves; other methods on a matching path get 405, OPTIONS its Allow.
  // REQUIRES: before listen().
  void route(const std::string& method, const std::string& pattern, Handler handler);

  // /v1/health and /v1/health/ready answer 503 {"status": "unavailable", ...} while
  // `check` fails (with a detail in our words; the Status itself goes to the access
  // log), 200 {"status": "ok", ...} otherwise; ready is also 503 {"status":
  // "stopping"} once stop() was called. /v1/health/live is 200 unless stopping: it
  // does not ask the store, since a store outage is no reason to restart the process.
  // `check` must be cheap and thread safe.
  void set_health_check(std::function<Status()> check);

  // The methods the installed routes serve for `path`, "GET, HEAD, POST, OPTIONS"
  // style, or "" when no route matches it.
  std::string allowed_methods(const std::string& path) const;
  // The installed routes: pattern and methods (HEAD after every GET), in install order.
  std::vector<std::pair<std::string, std::vector<std::string>>> routes() const;

  // Requests served so far, by route pattern (ids replaced by {id}) and status code.
  std::map<std::pair<std::string, int>, int64_t> request_counts() const;
  // The route label of a path: numeric segments become {id}, frame files {k}.svg.
  static std::string route_label(const std::string& path);

  // The whole request pipeline without a socket (for the fuzz target and tests):
  // reads `raw` as the bytes a client sent on one connection through the same read
  // buffer (kMaxSessionBufferBytes), parser settings, checks, routes and steps as a
  // connection, and returns the bytes the service would write back (pipelined
  // requests answered in turn; nothing more for an incomplete request, which a
  // connection would wait for until its deadline). Thread safe; needs no bind().
  std::string handle_bytes(std::string_view raw, const std::string& remote_addr = "fuzz");

 private:
  class Exchange;
  class Session;
  struct Impl;
  friend class Session;

  struct RouteEntry {
    std::string pattern;
    std::regex regex;
    std::vector<std::string> methods;  // in the order installed
    std::vector<std::pair<std::string, Handler>> handlers;
  };

  // The request steps, run in their order by Exchange for the sessions and handle_bytes
  // alike (server/http_service.cc): the head's checks (fills req.path and req.params;
  // the refusal when one fails), routing and the handler, then the common headers, the
  // log line and the bytes.
  std::optional<HttpResponse> check_head(HttpRequest& req) const;
  HttpResponse dispatch(HttpRequest& req);
  void finalize(const HttpRequest& req, HttpResponse& res) const;
  std::string answer(const HttpRequest& req, HttpResponse& res, bool keep_alive, unsigned version,
                     double elapsed_ms);
  void record(const HttpRequest& req, const HttpResponse& res, double elapsed_ms);
  // Pulls a streamed body whole into res.body (for an HTTP/1.0 client); a problem 500
  // if the source fails.
  void gather_body(const HttpRequest& req, HttpResponse& res);
  bool host_allowed(std::string_view host) const;
  void answer_health(HttpResponse& res, bool ready_probe);
  void compute_allowed_hosts();
  void accept_next();
  void begin_shutdown();

  std::vector<RouteEntry> routes_;  // written before listen(), read-only afterwards
  ServiceOptions options_;
  std::ostream& log_;
  std::mutex log_mutex_;
  std::vector<std::string> exact_hosts_;     // Host values accepted as they are (lower case)
  std::vector<std::string> any_port_hosts_;  // names accepted alone or with any ":port"
  bool allow_any_host_ = false;
  mutable std::mutex health_mutex_;
  std::function<Status()> health_check_;
  std::atomic<bool> shutting_down_{false};  // stop() was called
  int port_ = 0;
  mutable std::mutex counts_mutex_;
  std::map<std::pair<std::string, int>, int64_t> request_counts_;
  std::unique_ptr<Impl> impl_;  // the io_context, acceptor and live sessions
};

}  // namespace icedem::server
