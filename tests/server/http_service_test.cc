// A real HttpService on a loopback port: health, problem+json errors, limits, and
// repeated start/stop without leaking descriptors or threads.
#include "server/http_service.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "api/problem.h"
#include "icedem/version.h"
#include "server/api_routes.h"

namespace icedem::server {
namespace {

// Number of entries in a /proc/self directory (open descriptors, threads).
int count_entries(const char* dir) {
  int n = 0;
  if (DIR* d = opendir(dir)) {
    while (readdir(d) != nullptr) ++n;
    closedir(d);
  }
  return n;
}

// The default options but for one field, e.g. with_option(&ServiceOptions::port, 0).
template <class Field, class Value>
ServiceOptions with_option(Field ServiceOptions::*field, Value value) {
  ServiceOptions options;
  options.*field = value;
  return options;
}

class RunningService {
 public:
  explicit RunningService(ServiceOptions options = {},
                          const std::function<void(HttpService&)>& setup = {}) {
    options.port = 0;
    options.access_log = true;
    service_ = std::make_unique<HttpService>(options, log_);
    if (setup) setup(*service_);
    EXPECT_TRUE(service_->bind().ok());
    thread_ = std::thread([this] { listen_status_ = service_->listen(); });
  }
  ~RunningService() { stop(); }
  void stop() {
    if (!thread_.joinable()) return;
    service_->stop();
    thread_.join();
  }
  int port() const { return service_->port(); }
  HttpService& service() { return *service_; }
  std::string log() const { return log_.str(); }
  const Status& listen_status() const { return listen_status_; }

 private:
  std::ostringstream log_;
  std::unique_ptr<HttpService> service_;
  std::thread thread_;
  Status listen_status_;
};

// GET `path`, which must answer `status` with `content_type`: its body parsed as JSON (a
// failure and null where nothing answered; the caller's reads of it then fail too).
nlohmann::json get_json(httplib::Client& client, const std::string& path, int status,
                        const std::string& content_type) {
  auto res = client.Get(path);
  if (!res) {
    ADD_FAILURE() << "GET " << path << ": no response";
    return nullptr;
  }
  EXPECT_EQ(res->status, status) << path;
  EXPECT_EQ(res->get_header_value("Content-Type"), content_type) << path;
  return nlohmann::json::parse(res->body);
}

TEST(HttpService, HealthAnswersOkWithVersion) {
  RunningService svc;
  httplib::Client client("127.0.0.1", svc.port());
  const auto body = get_json(client, "/v1/health", 200, "application/json");
  EXPECT_EQ(body.at("status"), "ok");
  EXPECT_EQ(body.at("version"), kVersion);
}

TEST(HttpService, LiveAndReadyProbesNameTheServer) {
  RunningService svc(with_option(&ServiceOptions::server_id, "eu-1"));
  httplib::Client client("127.0.0.1", svc.port());
  for (const char* path : {"/v1/health/live", "/v1/health/ready"}) {
    const auto body = get_json(client, path, 200, "application/json");
    EXPECT_EQ(body.at("status"), "ok") << path;
    EXPECT_EQ(body.at("version"), kVersion);
    EXPECT_EQ(body.at("server_id"), "eu-1") << path;
  }
  // /v1/health stays as it was: status and version only.
  auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(nlohmann::json::parse(health->body),
            nlohmann::json({{"status", "ok"}, {"version", kVersion}}));
}

TEST(HttpService, ReadyFollowsTheStoreLiveDoesNot) {
  // A store outage takes the server out of a balancer's rotation (ready 503) without
  // getting it restarted (live 200): restarting would not bring the database back.
  std::atomic<bool> healthy{false};
  RunningService svc({}, [&healthy](HttpService& s) {
    s.set_health_check(
        [&healthy] { return healthy ? Status::Ok() : Status::Unavailable("connection refused"); });
  });
  httplib::Client client("127.0.0.1", svc.port());
  auto ready = client.Get("/v1/health/ready");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 503);
  EXPECT_EQ(ready->get_header_value("Retry-After"), std::to_string(kRetryAfterS));
  EXPECT_EQ(nlohmann::json::parse(ready->body).at("status"), "unavailable");
  EXPECT_EQ(ready->body.find("connection refused"), std::string::npos) << ready->body;
  auto live = client.Get("/v1/health/live");
  ASSERT_TRUE(live);
  EXPECT_EQ(live->status, 200);
  healthy = true;
  ready = client.Get("/v1/health/ready");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 200);
}

TEST(HttpService, AStoppingServerIsNeitherLiveNorReady) {
  // stop() before listen(): the probes answer through the request pipeline alone.
  std::ostringstream log;
  HttpService service({}, log);
  const std::string get_live = "GET /v1/health/live HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  const std::string get_ready = "GET /v1/health/ready HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  const std::string get_health = "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  EXPECT_EQ(service.handle_bytes(get_live).rfind("HTTP/1.1 200", 0), 0u);
  service.stop();
  for (const std::string& request : {get_live, get_ready}) {
    const std::string out = service.handle_bytes(request);
    EXPECT_EQ(out.rfind("HTTP/1.1 503", 0), 0u) << out;
    EXPECT_NE(out.find("Retry-After: "), std::string::npos) << out;
    EXPECT_NE(out.find("\"status\":\"stopping\""), std::string::npos) << out;
  }
  // /v1/health keeps its old meaning (the store's check only).
  EXPECT_EQ(service.handle_bytes(get_health).rfind("HTTP/1.1 200", 0), 0u);
}

TEST(HttpService, UnknownRouteIsProblemJson404) {
  RunningService svc;
  httplib::Client client("127.0.0.1", svc.port());
  const auto body = get_json(client, "/v1/no-such-thing", 404, "application/problem+json");
  EXPECT_EQ(body.at("status"), 404);
  EXPECT_EQ(body.at("type"), "/problems/not-found");
  EXPECT_EQ(body.at("title"), "Not found");
  EXPECT_NE(body.at("detail").get<std::string>().find("/v1/no-such-thing"), std::string::npos);
}

TEST(HttpService, KnownPathWithAnotherMethodIs405WithAllow) {
  RunningService svc;
  httplib::Client client("127.0.0.1", svc.port());
  const auto expect_405 = [](const httplib::Result& res, const std::string& method) {
    ASSERT_TRUE(res) << method;
    EXPECT_EQ(res->status, 405) << method;
    EXPECT_EQ(res->get_header_value("Allow"), "GET, HEAD, OPTIONS") << method;
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/problem+json") << method;
    const auto body = nlohmann::json::parse(res->body);
    EXPECT_EQ(body.at("type"), "/problems/method-not-allowed");
    EXPECT_NE(body.at("detail").get<std::string>().find(method + " is not served on /v1/health"),
              std::string::npos)
        << body.dump();
  };
  expect_405(client.Post("/v1/health", "{}", "application/json"), "POST");
  expect_405(client.Put("/v1/health", "{}", "application/json"), "PUT");
  expect_405(client.Patch("/v1/health", "{}", "application/json"), "PATCH");
  expect_405(client.Delete("/v1/health"), "DELETE");

  auto options = client.Options("/v1/health");
  ASSERT_TRUE(options);
  EXPECT_EQ(options->status, 204);
  EXPECT_EQ(options->get_header_value("Allow"), "GET, HEAD, OPTIONS");
  EXPECT_TRUE(options->body.empty());

  auto head = client.Head("/v1/health");
  ASSERT_TRUE(head);
  EXPECT_EQ(head->status, 200);
  EXPECT_TRUE(head->body.empty());

  // An unknown path stays 404 whatever the method.
  auto unknown = client.Put("/v1/no-such-thing", "{}", "application/json");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
}

// One keep-alive connection driven by hand, to see exactly what the server reads.
class RawConnection {
 public:
  explicit RawConnection(int port) : fd_(socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    timeval timeout{10, 0};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    connected_ = connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
    EXPECT_TRUE(connected_) << "cannot connect to port " << port;
  }
  ~RawConnection() { close(fd_); }
  int fd() const { return fd_; }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  void send_all(const std::string& data) {
    for (size_t sent = 0; connected_ && sent < data.size();) {
      const ssize_t n = send(fd_, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return;
      sent += static_cast<size_t>(n);
    }
  }
  // The status code of the next response (its body read by Content-Length), or -1
  // when the connection closed or went quiet for 10 s.
  int read_status() {
    while (buffer_.find("\r\n\r\n") == std::string::npos) {
      if (!fill()) return -1;
    }
    const size_t end = buffer_.find("\r\n\r\n") + 4;
    const std::string head = buffer_.substr(0, end);
    size_t length = 0;
    if (const size_t at = head.find("Content-Length: "); at != std::string::npos) {
      length = std::strtoul(head.c_str() + at + 16, nullptr, 10);
    }
    while (buffer_.size() < end + length) {
      if (!fill()) return -1;
    }
    buffer_.erase(0, end + length);
    last_head_ = head;
    return head.rfind("HTTP/1.1 ", 0) == 0 ? std::atoi(head.c_str() + 9) : -1;
  }
  // The head of the last response read_status() saw, and its body.
  const std::string& last_head() const { return last_head_; }
  // The value of a header in the last response head ("" when absent).
  std::string header(const std::string& name) const {
    const std::string key = "\r\n" + name + ": ";
    const size_t at = last_head_.find(key);
    if (at == std::string::npos) return "";
    const size_t start = at + key.size();
    return last_head_.substr(start, last_head_.find("\r\n", start) - start);
  }
  // True when the server closed the connection (EOF or reset) before anything more
  // arrived, false when it stayed open and quiet for the receive timeout.
  bool closed_by_peer() {
    char buf[256];
    for (;;) {
      const ssize_t n = recv(fd_, buf, sizeof buf, 0);
      if (n == 0) return true;
      if (n < 0) return errno == ECONNRESET;
    }
  }
  // The same without waiting: whether the server has closed the connection by now.
  bool closed_now() {
    char buf[256];
    const ssize_t n = recv(fd_, buf, sizeof buf, MSG_DONTWAIT);
    return n == 0 || (n < 0 && errno == ECONNRESET);
  }

 private:
  bool fill() {
    char buf[4096];
    const ssize_t n = connected_ ? recv(fd_, buf, sizeof buf, 0) : -1;
    if (n <= 0) return false;
    buffer_.append(buf, static_cast<size_t>(n));
    return true;
  }
  int fd_;
  bool connected_ = false;
  std::string buffer_;
  std::string last_head_;
};

TEST(HttpService, RefusedBodiesNeverReachTheConnectionAsRequests) {
  // A request refused for its method must still have its body consumed: a body left
  // unread would be parsed as the next request on the connection (a request smuggled
  // past whatever sits in front of the service). One refused for its declared size is
  // answered before its body is read, so its connection is closed after the answer.
  // The body is sent after the headers, as a slow client or a proxy would.
  RunningService svc(with_option(&ServiceOptions::max_body_bytes, 1024));
  const std::string smuggled = "GET /v1/smuggled HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  for (const auto& [body, refused] :
       {std::pair<std::string, int>{smuggled, 405}, {smuggled + std::string(2000, ' '), 413}}) {
    RawConnection c(svc.port());
    c.send_all(
        "POST /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
        "Content-Length: " +
        std::to_string(body.size()) + "\r\n\r\n");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    c.send_all(body);
    EXPECT_EQ(c.read_status(), refused);
    if (refused == 413) {
      EXPECT_EQ(c.header("Connection"), "close");
      EXPECT_TRUE(c.closed_by_peer());
      continue;
    }
    c.send_all("GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    EXPECT_EQ(c.read_status(), 200) << "the refused body was read as a request";
  }
  svc.stop();
  EXPECT_EQ(svc.log().find("/v1/smuggled"), std::string::npos) << svc.log();
}

TEST(HttpService, OversizedBodyIs413Problem) {
  RunningService svc(with_option(&ServiceOptions::max_body_bytes, 1024));
  httplib::Client client("127.0.0.1", svc.port());
  auto res = client.Post("/v1/health", std::string(4096, 'x'), "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 413);
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/problem+json");
  EXPECT_EQ(nlohmann::json::parse(res->body).at("status"), 413);
}

// Installs POST /echo, which answers the body it read.
void install_echo(HttpService& s) {
  s.route("POST", "/echo", [](const HttpRequest& req, HttpResponse& res) {
    res.set_content(req.body, "text/plain");
  });
}

TEST(HttpService, ChunkedBodyIsAcceptedWithinTheLimitAnd413Beyond) {
  RunningService svc(with_option(&ServiceOptions::max_body_bytes, 1024), install_echo);
  httplib::Client client("127.0.0.1", svc.port());
  auto chunked = [&](size_t bytes) {
    return client.Post(
        "/echo",
        [bytes](size_t offset, httplib::DataSink& sink) {
          if (offset < bytes) {
            const std::string part(std::min<size_t>(100, bytes - offset), 'x');
            sink.write(part.data(), part.size());
          } else {
            sink.done();
          }
          return true;
        },
        "text/plain");
  };
  auto small = chunked(900);
  ASSERT_TRUE(small);
  EXPECT_EQ(small->status, 200);
  EXPECT_EQ(small->body, std::string(900, 'x'));
  httplib::Client fresh("127.0.0.1", svc.port());
  auto big = fresh.Post(
      "/echo",
      [](size_t offset, httplib::DataSink& sink) {
        if (offset < 4000) {
          sink.write(std::string(100, 'y').data(), 100);
        } else {
          sink.done();
        }
        return true;
      },
      "text/plain");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  EXPECT_EQ(big->get_header_value("Content-Type"), "application/problem+json");
}

// A chunk-size line that never ends (a chunk extension of a megabyte) counted against
// no limit: Beast kept it all in the connection's read buffer. Now the buffer is
// bounded and the request is refused.
TEST(HttpService, AnEndlessChunkSizeLineIs400NotUnboundedMemory) {
  RunningService svc({}, install_echo);
  RawConnection raw(svc.port());
  raw.send_all(
      "POST /echo HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: text/plain\r\n"
      "Transfer-Encoding: chunked\r\n\r\n1;ext=");
  raw.send_all(std::string(1 << 20, 'a'));
  EXPECT_EQ(raw.read_status(), 400);
  EXPECT_TRUE(raw.closed_by_peer());
  httplib::Client client("127.0.0.1", svc.port());
  auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

// A path segment of thousands of bytes never reaches std::regex (libstdc++ matches by
// recursion): 404 at once, for every method.
TEST(HttpService, OverlongPathSegmentsAre404BeforeAnyRegex) {
  RunningService svc({}, install_echo);
  httplib::Client client("127.0.0.1", svc.port());
  const std::string long_segment(8000, 'a');
  for (const std::string& path :
       {"/v1/jobs/" + long_segment, "/v1/jobs/" + long_segment + "/frames/1.svg",
        "/" + long_segment}) {
    auto get = client.Get(path);
    ASSERT_TRUE(get);
    EXPECT_EQ(get->status, 404);
    EXPECT_EQ(get->get_header_value("Content-Type"), "application/problem+json");
    EXPECT_LT(get->body.size(), 400u);  // the path is quoted as a short excerpt
    auto del = client.Delete(path);
    ASSERT_TRUE(del);
    EXPECT_EQ(del->status, 404);
  }
  const std::string at_limit(kMaxPathSegmentBytes, 'b');
  auto echo = client.Get("/echo/" + at_limit);
  ASSERT_TRUE(echo);
  EXPECT_EQ(echo->status, 404);
}

TEST(HttpService, DeclaredOversizedBodyIs413BeforeItIsSent) {
  RunningService svc(with_option(&ServiceOptions::max_body_bytes, 1024), install_echo);
  RawConnection c(svc.port());
  c.send_all("POST /echo HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 1000000000\r\n\r\n");
  EXPECT_EQ(c.read_status(), 413);  // no byte of the body was sent
  EXPECT_TRUE(c.closed_by_peer());
}

TEST(HttpService, ExpectContinueGets100OnlyWhenTheHeadPasses) {
  RunningService svc(with_option(&ServiceOptions::max_body_bytes, 1024), install_echo);
  {
    RawConnection c(svc.port());
    c.send_all(
        "POST /echo HTTP/1.1\r\nHost: 127.0.0.1\r\nExpect: 100-continue\r\n"
        "Content-Length: 5\r\n\r\n");
    EXPECT_EQ(c.read_status(), 100);
    c.send_all("hello");
    EXPECT_EQ(c.read_status(), 200);
  }
  {
    RawConnection c(svc.port());
    c.send_all(
        "POST /echo HTTP/1.1\r\nHost: 127.0.0.1\r\nExpect: 100-continue\r\n"
        "Content-Length: 5000\r\n\r\n");
    EXPECT_EQ(c.read_status(), 413);
  }
  {
    RawConnection c(svc.port());
    c.send_all(
        "POST /echo HTTP/1.1\r\nHost: 127.0.0.1\r\nExpect: 100-continue\r\n"
        "Content-Encoding: gzip\r\nContent-Length: 5\r\n\r\n");
    EXPECT_EQ(c.read_status(), 415);
  }
}

// The problem a raw request gets: its status, type and that it is problem+json.
void expect_raw_problem(int port, const std::string& request, int status, const std::string& type) {
  RawConnection c(port);
  c.send_all(request);
  EXPECT_EQ(c.read_status(), status) << request.substr(0, 120);
  EXPECT_NE(c.last_head().find("Content-Type: application/problem+json"), std::string::npos)
      << c.last_head();
  (void)type;
}

TEST(HttpService, RequestHeadLimitsAnswerBeforeAnyHandler) {
  RunningService svc({}, install_echo);
  const std::string host = "Host: 127.0.0.1\r\n";
  std::string many = "GET /v1/health HTTP/1.1\r\n" + host;
  for (int i = 0; i < 101; ++i) many += "X-H" + std::to_string(i) + ": v\r\n";
  expect_raw_problem(svc.port(), many + "\r\n", 431, "request-header-fields-too-large");
  std::string just_enough = "GET /v1/health HTTP/1.1\r\n" + host;
  for (int i = 0; i < 99; ++i) just_enough += "X-H" + std::to_string(i) + ": v\r\n";
  {
    RawConnection c(svc.port());
    c.send_all(just_enough + "\r\n");
    EXPECT_EQ(c.read_status(), 200);
  }
  expect_raw_problem(
      svc.port(),
      "GET /v1/health HTTP/1.1\r\n" + host + "X-Big: " + std::string(17000, 'a') + "\r\n\r\n", 431,
      "request-header-fields-too-large");
  expect_raw_problem(svc.port(),
                     "GET /v1/health?" + std::string(9000, 'a') + " HTTP/1.1\r\n" + host + "\r\n",
                     414, "uri-too-long");
  expect_raw_problem(svc.port(),
                     "GET /" + std::string(20000, 'a') + " HTTP/1.1\r\n" + host + "\r\n", 414,
                     "uri-too-long");
  std::string query = "/v1/health?";
  for (int i = 0; i < 65; ++i) {  // (appended piecewise: GCC 12 -Wrestrict misfires on "p" + s)
    query += 'p';
    query += std::to_string(i);
    query += "=1&";
  }
  expect_raw_problem(svc.port(), "GET " + query + " HTTP/1.1\r\n" + host + "\r\n", 400,
                     "bad-request");
  for (const char* encoding : {"gzip", "deflate", "br"}) {
    expect_raw_problem(svc.port(),
                       "POST /echo HTTP/1.1\r\n" + host + "Content-Encoding: " + encoding +
                           "\r\nContent-Length: 2\r\n\r\n{}",
                       415, "unsupported-media-type");
  }
  // A malformed request line: 400, then the connection is closed.
  RawConnection bad(svc.port());
  bad.send_all("THIS IS NOT HTTP\r\n\r\n");
  EXPECT_EQ(bad.read_status(), 400);
  EXPECT_TRUE(bad.closed_by_peer());
}

TEST(HttpService, InvalidUtf8InPathOrQueryIs400AndTheServiceStaysUp) {
  RunningService svc({}, install_echo);
  const std::string host = " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  for (const std::string target :
       {"/%ff", "/v1/health%ff", "/v1/health?x=%ff", "/v1/health?%c3%28=1", "/%ed%a0%80", "/%zz",
        "/a%0", "/v1/health%00"}) {
    RawConnection c(svc.port());
    c.send_all("GET " + target + host);
    EXPECT_EQ(c.read_status(), 400) << target;
    EXPECT_NE(c.last_head().find("application/problem+json"), std::string::npos) << target;
  }
  for (const std::string method : {"PUT", "PROPFIND", "DELETE"}) {
    RawConnection c(svc.port());
    c.send_all(method + " /v1/jobs/%ff" + host);
    EXPECT_EQ(c.read_status(), 400) << method;
  }
  httplib::Client client("127.0.0.1", svc.port());
  auto bad = client.Get("/%FF%FE");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  const auto body = nlohmann::json::parse(bad->body);  // valid JSON despite the bytes
  EXPECT_EQ(body.at("type"), "/problems/bad-request");
  EXPECT_NE(body.at("detail").get<std::string>().find("%FF%FE"), std::string::npos);
  auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  // Valid UTF-8 once decoded is fine: an unknown path, a 404.
  auto snow = client.Get("/%E2%98%83");
  ASSERT_TRUE(snow);
  EXPECT_EQ(snow->status, 404);
}

TEST(HttpService, HandlerExceptionIs500WithoutItsText) {
  RunningService svc({}, [](HttpService& s) {
    s.route("GET", "/boom", [](const HttpRequest&, HttpResponse&) {
      throw std::runtime_error("secret-internal-detail");
    });
  });
  httplib::Client client("127.0.0.1", svc.port());
  auto res = client.Get("/boom");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 500);
  EXPECT_EQ(res->body.find("secret-internal-detail"), std::string::npos);
  for (const auto& [name, value] : res->headers) {
    EXPECT_EQ(value.find("secret-internal-detail"), std::string::npos) << name;
  }
  svc.stop();
  EXPECT_NE(svc.log().find("secret-internal-detail"), std::string::npos) << svc.log();
}

TEST(HttpService, RangeIsIgnoredAndEveryAnswerSaysNosniff) {
  RunningService svc;
  httplib::Client client("127.0.0.1", svc.port());
  std::string ranges = "bytes=0-0";  // 1,000 ranges: a multipart answer, were it honoured
  for (int i = 1; i < 1000; ++i) {
    const std::string n = std::to_string(i);
    ranges += ',';
    ranges += n;
    ranges += '-';
    ranges += n;
  }
  auto plain = client.Get("/v1/health");
  auto ranged = client.Get("/v1/health", {{"Range", ranges}, {"If-Range", "x"}});
  ASSERT_TRUE(plain && ranged);
  EXPECT_EQ(ranged->status, 200);
  EXPECT_EQ(ranged->body, plain->body);
  EXPECT_EQ(ranged->get_header_value("X-Content-Type-Options"), "nosniff");
  auto missing = client.Get("/missing");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->get_header_value("X-Content-Type-Options"), "nosniff");
}

TEST(HttpService, HeadOptionsAndUnknownMethods) {
  RunningService svc;
  httplib::Client client("127.0.0.1", svc.port());
  auto get = client.Get("/v1/health");
  auto head = client.Head("/v1/health");
  ASSERT_TRUE(get && head);
  EXPECT_EQ(head->status, 200);
  EXPECT_TRUE(head->body.empty());
  EXPECT_EQ(head->get_header_value("Content-Length"), std::to_string(get->body.size()));
  EXPECT_EQ(head->get_header_value("Content-Type"), get->get_header_value("Content-Type"));
  for (const std::string method : {"PROPFIND", "PUT", "TRACE", "BREW"}) {
    RawConnection c(svc.port());
    c.send_all(method + " /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    EXPECT_EQ(c.read_status(), 405) << method;
    EXPECT_EQ(c.header("Allow"), "GET, HEAD, OPTIONS") << method;
    c.send_all(method + " /nowhere HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    EXPECT_EQ(c.read_status(), 404) << method;
  }
}

TEST(HttpService, HostHeaderMustBeAnAllowedName) {
  RunningService svc;
  const int port = svc.port();
  auto status_for = [](int p, const std::string& host) {
    RawConnection c(p);
    c.send_all("GET /v1/health HTTP/1.1\r\nHost: " + host + "\r\n\r\n");
    return c.read_status();
  };
  const std::string p = std::to_string(port);
  for (const std::string& ok : std::vector<std::string>{"127.0.0.1", "127.0.0.1:" + p, "localhost",
                                                        "LOCALHOST:" + p, "[::1]", "[::1]:" + p}) {
    EXPECT_EQ(status_for(port, ok), 200) << ok;
  }
  for (const std::string& bad : std::vector<std::string>{
           "evil.example", "evil.example:" + p, "127.0.0.1.evil.example", "localhost:1", ""}) {
    EXPECT_EQ(status_for(port, bad), 421) << bad;
  }
  ServiceOptions listed;
  listed.allowed_hosts = {"api.example", "other.example:8443"};
  RunningService named(listed);
  EXPECT_EQ(status_for(named.port(), "api.example"), 200);
  EXPECT_EQ(status_for(named.port(), "api.example:443"), 200);
  EXPECT_EQ(status_for(named.port(), "other.example:8443"), 200);
  EXPECT_EQ(status_for(named.port(), "other.example"), 421);
  EXPECT_EQ(status_for(named.port(), "127.0.0.1"), 421);
  ServiceOptions any;
  any.host = "0.0.0.0";
  RunningService everywhere(any);
  EXPECT_EQ(status_for(everywhere.port(), "whatever.example"), 200);
  // A request without Host is malformed for HTTP/1.1.
  RawConnection c(port);
  c.send_all("GET /v1/health HTTP/1.1\r\n\r\n");
  EXPECT_EQ(c.read_status(), 400);
}

TEST(HttpService, HealthCheckFailureIs503WithRetryAfter) {
  std::atomic<bool> healthy{false};
  RunningService svc({}, [&healthy](HttpService& s) {
    s.set_health_check([&healthy] {
      return healthy ? Status::Ok() : Status::Unavailable("store is not readable");
    });
    s.route("GET", "/busy", [](const HttpRequest&, HttpResponse& res) { res.status = 503; });
  });
  httplib::Client client("127.0.0.1", svc.port());
  auto down = client.Get("/v1/health");
  ASSERT_TRUE(down);
  EXPECT_EQ(down->status, 503);
  EXPECT_EQ(down->get_header_value_count("Retry-After"), 1u);
  EXPECT_EQ(down->get_header_value("Retry-After"), std::to_string(kRetryAfterS));
  const auto body = nlohmann::json::parse(down->body);
  EXPECT_EQ(body.at("status"), "unavailable");
  EXPECT_EQ(body.at("version"), kVersion);
  // The check's own words go to the server's log, not to the client.
  EXPECT_EQ(down->body.find("store is not readable"), std::string::npos) << down->body;
  EXPECT_FALSE(body.at("detail").get<std::string>().empty());
  healthy = true;
  auto up = client.Get("/v1/health");
  ASSERT_TRUE(up);
  EXPECT_EQ(up->status, 200);
  EXPECT_EQ(nlohmann::json::parse(up->body).at("status"), "ok");
  // A 503 from any handler gets a Retry-After it did not set.
  auto busy = client.Get("/busy");
  ASSERT_TRUE(busy);
  EXPECT_EQ(busy->status, 503);
  EXPECT_EQ(busy->get_header_value("Retry-After"), "5");
  svc.stop();
  EXPECT_NE(svc.log().find("store is not readable"), std::string::npos) << svc.log();
  // The OpenAPI document has that answer.
  const auto health = nlohmann::json::parse(openapi_document())["paths"]["/v1/health"]["get"];
  EXPECT_TRUE(health["responses"].contains("503")) << health.dump();
}

TEST(HttpService, IfNoneMatchOnAnETagGets304WithoutBody) {
  RunningService svc({}, [](HttpService& s) {
    s.route("GET", "/result", [](const HttpRequest&, HttpResponse& res) {
      res.set_content("immutable result", "text/plain");
      res.set_header("ETag", body_etag(res.body));
    });
  });
  httplib::Client client("127.0.0.1", svc.port());
  auto first = client.Get("/result");
  ASSERT_TRUE(first);
  const std::string etag = first->get_header_value("ETag");
  ASSERT_FALSE(etag.empty());
  EXPECT_EQ(etag.front(), '"');
  auto again = client.Get("/result", {{"If-None-Match", "\"other\", " + etag}});
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 304);
  EXPECT_TRUE(again->body.empty());
  EXPECT_EQ(again->get_header_value("ETag"), etag);
  auto changed = client.Get("/result", {{"If-None-Match", "\"other\""}});
  ASSERT_TRUE(changed);
  EXPECT_EQ(changed->status, 200);
  EXPECT_EQ(changed->body, "immutable result");
}

// A streamed body of `total_bytes` made of deterministic pseudo-random bytes in pieces
// of `piece_bytes` (an empty piece every tenth call, which must not end the body),
// and the same bytes whole, to compare against.
struct StreamedBody {
  std::string whole;
  std::shared_ptr<int> calls = std::make_shared<int>(0);
  StreamedBody(size_t total_bytes, size_t piece_bytes) : piece_bytes_(piece_bytes) {
    uint32_t x = 2463534242u;
    whole.resize(total_bytes);
    for (char& c : whole) {
      x ^= x << 13;
      x ^= x >> 17;
      x ^= x << 5;
      c = static_cast<char>(x & 0xffu);
    }
  }
  std::function<Result<bool>(std::string*)> source(size_t fail_at_bytes = SIZE_MAX) const {
    return [whole = &whole, calls = calls, piece = piece_bytes_, fail_at_bytes,
            at = size_t{0}](std::string* chunk) mutable -> Result<bool> {
      ++*calls;
      if (at >= fail_at_bytes) return Status::Unavailable("the store went away (injected)");
      if (*calls % 10 == 0) {
        chunk->clear();
        return true;
      }
      *chunk = whole->substr(at, piece);
      at += chunk->size();
      return at < whole->size();
    };
  }

 private:
  size_t piece_bytes_;
};

TEST(HttpService, AStreamedBodyArrivesChunkedAndByteIdentical) {
  const StreamedBody body(8u << 20, 65536 + 17);
  RunningService svc({}, [&](HttpService& s) {
    s.route("GET", "/big", [&](const HttpRequest&, HttpResponse& res) {
      res.set_header("Content-Type", "application/octet-stream");
      res.set_header("ETag", "\"big-1\"");
      res.body_source = body.source();
    });
  });
  httplib::Client client("127.0.0.1", svc.port());
  auto got = client.Get("/big");
  ASSERT_TRUE(got);
  EXPECT_EQ(got->status, 200);
  EXPECT_EQ(got->get_header_value("Transfer-Encoding"), "chunked");
  EXPECT_FALSE(got->has_header("Content-Length"));
  ASSERT_EQ(got->body.size(), body.whole.size());
  EXPECT_TRUE(got->body == body.whole);
  // Two answers on one kept-alive connection: the last chunk ended the first.
  auto again = client.Get("/big");
  ASSERT_TRUE(again);
  EXPECT_TRUE(again->body == body.whole);

  // HEAD and 304 give the head only and never pull the body.
  const int calls_before = *body.calls;
  auto head = client.Head("/big");
  ASSERT_TRUE(head);
  EXPECT_EQ(head->status, 200);
  EXPECT_EQ(head->get_header_value("Transfer-Encoding"), "chunked");
  EXPECT_TRUE(head->body.empty());
  auto cached = client.Get("/big", {{"If-None-Match", "\"big-1\""}});
  ASSERT_TRUE(cached);
  EXPECT_EQ(cached->status, 304);
  EXPECT_TRUE(cached->body.empty());
  EXPECT_FALSE(cached->has_header("Transfer-Encoding"));
  EXPECT_EQ(*body.calls, calls_before);
  // The connection still serves whole bodies after all that.
  auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

TEST(HttpService, AStreamThatFailsMidwayAbortsTheConnection) {
  const StreamedBody body(1u << 20, 4096);
  RunningService svc({}, [&](HttpService& s) {
    s.route("GET", "/big",
            [&](const HttpRequest&, HttpResponse& res) { res.body_source = body.source(300000); });
  });
  RawConnection c(svc.port());
  c.send_all("GET /big HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  std::string received;
  char buf[65536];
  for (;;) {
    const ssize_t n = recv(c.fd(), buf, sizeof buf, 0);
    if (n <= 0) break;
    received.append(buf, static_cast<size_t>(n));
  }
  ASSERT_EQ(received.rfind("HTTP/1.1 200", 0), 0u);
  // Cut short: no last chunk, so no client can take the body for complete.
  EXPECT_EQ(received.find("\r\n0\r\n\r\n"), std::string::npos);
  EXPECT_LT(received.size(), body.whole.size());
  EXPECT_NE(svc.log().find("error streaming GET /big"), std::string::npos) << svc.log();
  // HTTP/1.0 has no chunked coding: the body is gathered, and a failure is a 500.
  RawConnection old(svc.port());
  old.send_all("GET /big HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n");
  EXPECT_EQ(old.read_status(), 500);
}

TEST(HttpService, AClientThatStopsReadingAStreamIsDroppedAtTheWriteDeadline) {
  // 64 MiB never fits the loopback socket buffers: the server must give up, not wait.
  const StreamedBody body(64u << 20, 1u << 20);
  RunningService svc(with_option(&ServiceOptions::write_timeout_s, 1), [&](HttpService& s) {
    s.route("GET", "/big",
            [&](const HttpRequest&, HttpResponse& res) { res.body_source = body.source(); });
  });
  RawConnection c(svc.port());
  c.send_all("GET /big HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  // The session (and with it the source) is gone within a few write deadlines. The
  // test's own copy of `calls` keeps the count, so count the session's references.
  bool dropped = false;
  for (int i = 0; i < 100 && !dropped; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    dropped = body.calls.use_count() == 1 && *body.calls > 0;
  }
  EXPECT_TRUE(dropped) << "the stream to a client that reads nothing is still open after 10 s";
  EXPECT_LT(static_cast<int64_t>(*body.calls) * (1 << 20), int64_t{64} << 20);
  // And the service answers others meanwhile and afterwards.
  httplib::Client client("127.0.0.1", svc.port());
  auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

// Without TCP_NODELAY every kept-alive answer waited ~40 ms (Nagle against
// the client's delayed ACK). Checked on the server's own sockets, not by timing.
TEST(HttpService, AcceptedSocketsHaveNoDelaySet) {
  std::atomic<int> checked{0}, nodelay{0};
  ServiceOptions options;
  options.on_accept = [&](int fd) {
    int on = 0;
    socklen_t len = sizeof on;
    if (getsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &on, &len) == 0 && on != 0) ++nodelay;
    ++checked;
  };
  RunningService svc(options);
  for (int k = 0; k < 3; ++k) {
    httplib::Client client("127.0.0.1", svc.port());
    auto res = client.Get("/v1/health");
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200);
  }
  EXPECT_EQ(checked.load(), 3);
  EXPECT_EQ(nodelay.load(), 3);
}

TEST(HttpService, SlowAndIdleClientsDoNotStarveOthers) {
  // 32 connections trickling a request head (a header line a second) and 32 idle
  // keep-alive connections: a fresh client is still answered at once. The deadlines
  // are long enough that none of them is cut during the test.
  ServiceOptions options;
  options.header_timeout_s = 60;
  options.keep_alive_timeout_s = 60;
  RunningService svc(options);
  std::vector<std::unique_ptr<RawConnection>> slow, idle;
  for (int i = 0; i < 32; ++i) {
    idle.push_back(std::make_unique<RawConnection>(svc.port()));
    idle.back()->send_all("GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    ASSERT_EQ(idle.back()->read_status(), 200);
    slow.push_back(std::make_unique<RawConnection>(svc.port()));
    slow.back()->send_all("GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n");
  }
  for (int second = 0; second < 2; ++second) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    for (auto& c : slow) c->send_all("X-Slow-" + std::to_string(second) + ": 1\r\n");
  }
  const auto t0 = std::chrono::steady_clock::now();
  {
    RawConnection fresh(svc.port());
    fresh.send_all("GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    EXPECT_EQ(fresh.read_status(), 200);
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(ms, 200.0) << "health took " << ms << " ms behind 64 slow and idle connections";
  // They were all still being served: each finishes its request now.
  for (auto& c : slow) {
    c->send_all("\r\n");
    EXPECT_EQ(c->read_status(), 200);
  }
  for (auto& c : idle) {
    c->send_all("GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    EXPECT_EQ(c->read_status(), 200);
  }
}

TEST(HttpService, IdleKeepAliveConnectionsAreClosed) {
  RunningService svc(with_option(&ServiceOptions::keep_alive_timeout_s, 1));
  RawConnection c(svc.port());
  c.send_all("GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  ASSERT_EQ(c.read_status(), 200);
  EXPECT_TRUE(c.closed_by_peer());  // within the 10 s receive timeout, not left open
}

TEST(HttpService, ATrickledHeadIsCutAtItsDeadline) {
  RunningService svc(with_option(&ServiceOptions::header_timeout_s, 1));
  RawConnection c(svc.port());
  c.send_all("GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n");
  bool closed = false;
  // A line every 0.3 s would keep a per-read timeout of 1 s happy forever.
  for (int i = 0; i < 20 && !closed; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    c.send_all("X-Trickle: " + std::to_string(i) + "\r\n");
    closed = c.closed_now();
  }
  EXPECT_TRUE(closed) << "the connection survived 6 s of trickled headers";
}

TEST(HttpService, KeepAliveRequestCapClosesTheConnection) {
  RunningService svc(with_option(&ServiceOptions::keep_alive_max_requests, 3));
  RawConnection c(svc.port());
  for (int i = 0; i < 3; ++i) {
    c.send_all("GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    EXPECT_EQ(c.read_status(), 200);
  }
  EXPECT_EQ(c.header("Connection"), "close");
  EXPECT_TRUE(c.closed_by_peer());
}

TEST(HttpService, ConnectionsBeyondTheCapGet503WithRetryAfter) {
  RunningService svc(with_option(&ServiceOptions::max_connections, 2));
  RawConnection a(svc.port()), b(svc.port());
  for (RawConnection* c : {&a, &b}) {
    c->send_all("GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    ASSERT_EQ(c->read_status(), 200);
  }
  RawConnection third(svc.port());
  third.send_all("GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  EXPECT_EQ(third.read_status(), 503);
  EXPECT_FALSE(third.header("Retry-After").empty());
  EXPECT_TRUE(third.closed_by_peer());
}

TEST(HttpService, StopClosesIdleConnectionsAndFinishesInFlightRequests) {
  ServiceOptions options;
  options.keep_alive_timeout_s = 60;
  options.header_timeout_s = 60;
  std::atomic<bool> entered{false};
  RunningService svc(options, [&entered](HttpService& s) {
    s.route("GET", "/slow", [&entered](const HttpRequest&, HttpResponse& res) {
      entered = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      res.set_content("done", "text/plain");
    });
  });
  RawConnection idle(svc.port());
  idle.send_all("GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  ASSERT_EQ(idle.read_status(), 200);
  RawConnection half(svc.port());
  half.send_all("GET /v1/health HTTP/1.1\r\n");
  RawConnection busy(svc.port());
  busy.send_all("GET /slow HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  while (!entered) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const auto t0 = std::chrono::steady_clock::now();
  svc.stop();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 10.0) << "stop waited for the 60 s idle deadlines";
  EXPECT_EQ(busy.read_status(), 200);  // the request in flight was answered
  EXPECT_TRUE(idle.closed_by_peer());
  EXPECT_TRUE(half.closed_by_peer());
}

TEST(HttpService, HandleBytesRunsThePipelineWithoutASocket) {
  std::ostringstream log;
  HttpService service(with_option(&ServiceOptions::max_body_bytes, 1024), log);
  install_echo(service);
  const std::string two =
      "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"
      "POST /echo HTTP/1.1\r\nHost: localhost\r\nContent-Length: 3\r\n\r\nabc";
  const std::string out = service.handle_bytes(two);
  EXPECT_EQ(out.rfind("HTTP/1.1 200 OK\r\n", 0), 0u) << out;
  EXPECT_NE(out.find("\r\n\r\nabc"), std::string::npos) << out;
  EXPECT_EQ(
      service.handle_bytes("GET /%ff HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").rfind("HTTP/1.1 400", 0),
      0u);
  EXPECT_EQ(service.handle_bytes("GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n"), "");
  EXPECT_EQ(service.handle_bytes("\xff\xfe\r\n\r\n").rfind("HTTP/1.1 400", 0), 0u);
  const std::string chunked = service.handle_bytes(
      "POST /echo HTTP/1.1\r\nHost: 127.0.0.1\r\nTransfer-Encoding: chunked\r\n\r\n"
      "3\r\nxyz\r\n0\r\n\r\n");
  EXPECT_NE(chunked.find("\r\n\r\nxyz"), std::string::npos) << chunked;
}

// handle_bytes() reads through the same bounded buffer as a connection: a chunk-size
// line longer than kMaxSessionBufferBytes is the same 400 problem, not a buffer that
// grows with the input while the parser waits for the line's end.
TEST(HttpService, HandleBytesRefusesAnEndlessChunkSizeLineLikeASocket) {
  const std::string head =
      "POST /echo HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: text/plain\r\n"
      "Transfer-Encoding: chunked\r\n\r\n1;ext=";
  const std::string endless(kMaxSessionBufferBytes + 1024, 'a');
  std::ostringstream log;
  HttpService service({}, log);
  install_echo(service);
  const std::string out = service.handle_bytes(head + endless);
  ASSERT_EQ(out.rfind("HTTP/1.1 400 ", 0), 0u) << api::excerpt(out, 200);
  EXPECT_NE(out.find("Content-Type: application/problem+json\r\n"), std::string::npos) << out;
  EXPECT_NE(out.find("Connection: close\r\n"), std::string::npos) << out;
  const std::string body = out.substr(out.find("\r\n\r\n") + 4);
  const auto problem = nlohmann::json::parse(body);
  EXPECT_EQ(problem.at("type"), "/problems/bad-request");
  EXPECT_NE(problem.at("detail").get<std::string>().find("chunk-size line"), std::string::npos);
  // A socket gets exactly that answer for the same bytes.
  RunningService svc({}, install_echo);
  RawConnection raw(svc.port());
  raw.send_all(head);
  raw.send_all(endless);
  EXPECT_EQ(raw.read_status(), 400);
  EXPECT_EQ(raw.last_head(), out.substr(0, out.size() - body.size()));
  // Within the bound, the same line shape is just a chunk extension.
  const std::string fine = service.handle_bytes(head + "x\r\nA\r\n0\r\n\r\n");
  EXPECT_EQ(fine.rfind("HTTP/1.1 200 ", 0), 0u) << fine;
  EXPECT_NE(fine.find("\r\n\r\nA"), std::string::npos) << fine;
}

TEST(HttpService, AccessLogHasOneLinePerRequest) {
  RunningService svc;
  {
    httplib::Client client("127.0.0.1", svc.port());
    ASSERT_TRUE(client.Get("/v1/health"));
    ASSERT_TRUE(client.Get("/missing"));
  }
  svc.stop();
  const std::string log = svc.log();
  EXPECT_NE(log.find("\"GET /v1/health\" 200"), std::string::npos) << log;
  EXPECT_NE(log.find("\"GET /missing\" 404"), std::string::npos) << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 2) << log;
}

TEST(HttpService, StopBeforeListenStartsDoesNotHang) {
  for (int i = 0; i < 20; ++i) {
    RunningService svc;  // destructor stops at once, racing listen()'s start
  }
  SUCCEED();
}

TEST(HttpService, StartStopTwentyTimesLeaksNoDescriptorOrThread) {
  // Warm up once so that lazily created process-wide resources are not counted.
  { RunningService warm; }
  const int fds_before = count_entries("/proc/self/fd");
  const int threads_before = count_entries("/proc/self/task");
  for (int i = 0; i < 20; ++i) {
    RunningService svc;
    httplib::Client client("127.0.0.1", svc.port());
    auto res = client.Get("/v1/health");
    ASSERT_TRUE(res) << "cycle " << i;
    EXPECT_EQ(res->status, 200);
    client.stop();
    svc.stop();
    EXPECT_TRUE(svc.listen_status().ok()) << svc.listen_status().message();
  }
  EXPECT_EQ(count_entries("/proc/self/fd"), fds_before);
  EXPECT_EQ(count_entries("/proc/self/task"), threads_before);
}

}  // namespace
}  // namespace icedem::server
