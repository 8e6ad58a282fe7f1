// HttpService: the icedem HTTP front end on cpp-httplib 0.11.
//
// Owns the httplib::Server and every limit we set on it explicitly (the Debian
// build's defaults are an unlimited payload, 5 s timeouts, 5 keep-alive requests):
// see ServiceOptions. Every error leaves as application/problem+json; an unmatched
// route is a 404 problem; a known path asked with a method it does not serve is a 405
// problem with an Allow header, and OPTIONS on it a 204 with Allow; an exception in a handler becomes a 500 problem that does
// not leak e.what() into headers. One access-log line per request goes to `log`.
//
// Lifecycle: construct, bind() (port 0 picks a free one), then listen() blocks on the
// calling thread until stop() is called from any thread (stop() is thread safe and
// idempotent). listen() returns once in-flight requests have finished.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <regex>
#include <string>
#include <vector>

#include "core/status.h"

namespace httplib {
class Server;
struct Request;
struct Response;
}

namespace icedem::server {

struct ServiceOptions {
  std::string host = "127.0.0.1";  // listen address; "0.0.0.0" to serve beyond loopback
  int port = 8080;                 // 0 = any free port (see HttpService::port())
  int http_threads = 8;            // connection-handling threads (each keep-alive
                                   // connection holds one for its life)
  int read_timeout_s = 10;         // per read on a connection
  int write_timeout_s = 10;        // per write on a connection
  int keep_alive_timeout_s = 2;    // an idle keep-alive connection is closed after this;
                                   // it also bounds how long stop() waits for idle clients
  int keep_alive_max_requests = 100;
  size_t max_body_bytes = 8u << 20;  // 8 MiB: a large explicit ice field fits
  bool access_log = true;
};

class HttpService {
 public:
  // `log` receives access-log lines; it must outlive the service.
  HttpService(ServiceOptions options, std::ostream& log);
  ~HttpService();
  HttpService(const HttpService&) = delete;
  HttpService& operator=(const HttpService&) = delete;

  // Binds the listening socket. On success port() is the bound port.
  Status bind();
  // Serves until stop(). REQUIRES: bind() succeeded.
  Status listen();
  void stop();
  int port() const { return port_; }

  using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;
  // Installs `handler` for `method` ("GET", "POST" or "DELETE"; GET also answers HEAD)
  // on the paths that `pattern` (an httplib route regex) matches whole, and records
  // the pair so that other methods on those paths get 405 and OPTIONS its Allow list.
  // REQUIRES: before bind().
  void route(const std::string& method, const std::string& pattern, Handler handler);

  // The methods the installed routes serve for `path`, "GET, HEAD, POST, OPTIONS"
  // style, or "" when no route matches it.
  std::string allowed_methods(const std::string& path) const;
  // The installed routes: pattern and methods (HEAD after every GET), in install order.
  std::vector<std::pair<std::string, std::vector<std::string>>> routes() const;

  // Requests served so far, by route pattern (ids replaced by {id}) and status code.
  std::map<std::pair<std::string, int>, int64_t> request_counts() const;
  // The route label of a path: numeric segments become {id}, frame files {k}.svg.
  static std::string route_label(const std::string& path);

 private:
  void install_routes();
  void install_guards();

  struct RouteMethods {
    std::string pattern;
    std::regex regex;
    std::vector<std::string> methods;  // in the order installed
  };
  std::vector<RouteMethods> routes_;  // written before bind(), read-only afterwards

  ServiceOptions options_;
  std::ostream& log_;
  std::unique_ptr<httplib::Server> server_;
  int port_ = 0;
  mutable std::mutex counts_mutex_;
  std::map<std::pair<std::string, int>, int64_t> request_counts_;
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> listening_{false};
};

}  // namespace icedem::server
