// A real HttpService on a loopback port: health, problem+json errors, limits, and
// repeated start/stop without leaking descriptors or threads.
#include "server/http_service.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include <cstdlib>
#include <sstream>
#include <thread>

#include "icedem/version.h"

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

class RunningService {
 public:
  explicit RunningService(ServiceOptions options = {}) {
    options.port = 0;
    options.access_log = true;
    service_ = std::make_unique<HttpService>(options, log_);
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
  std::string log() const { return log_.str(); }
  const Status& listen_status() const { return listen_status_; }

 private:
  std::ostringstream log_;
  std::unique_ptr<HttpService> service_;
  std::thread thread_;
  Status listen_status_;
};

TEST(HttpService, HealthAnswersOkWithVersion) {
  RunningService svc;
  httplib::Client client("127.0.0.1", svc.port());
  auto res = client.Get("/v1/health");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
  const auto body = nlohmann::json::parse(res->body);
  EXPECT_EQ(body.at("status"), "ok");
  EXPECT_EQ(body.at("version"), kVersion);
}

TEST(HttpService, UnknownRouteIsProblemJson404) {
  RunningService svc;
  httplib::Client client("127.0.0.1", svc.port());
  auto res = client.Get("/v1/no-such-thing");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 404);
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/problem+json");
  const auto body = nlohmann::json::parse(res->body);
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
    return head.rfind("HTTP/1.1 ", 0) == 0 ? std::atoi(head.c_str() + 9) : -1;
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
};

TEST(HttpService, RefusedBodiesAreReadSoTheConnectionStaysInStep) {
  // A request refused for its method or its size must still have its body consumed:
  // a body left unread would be parsed as the next request on the connection (a
  // request smuggled past whatever sits in front of the service). The body is sent
  // after the headers, as a slow client or a proxy would, so that an answer given
  // before reading it really leaves it in the connection.
  ServiceOptions options;
  options.max_body_bytes = 1024;
  RunningService svc(options);
  const std::string smuggled = "GET /v1/smuggled HTTP/1.1\r\nHost: x\r\n\r\n";
  for (const auto& [body, refused] :
       {std::pair<std::string, int>{smuggled, 405}, {smuggled + std::string(2000, ' '), 413}}) {
    RawConnection c(svc.port());
    c.send_all("POST /v1/health HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
               "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    c.send_all(body);
    EXPECT_EQ(c.read_status(), refused);
    c.send_all("GET /v1/health HTTP/1.1\r\nHost: x\r\n\r\n");
    EXPECT_EQ(c.read_status(), 200) << "the refused body was read as a request";
  }
  svc.stop();
  EXPECT_EQ(svc.log().find("/v1/smuggled"), std::string::npos) << svc.log();
}

TEST(HttpService, OversizedBodyIs413Problem) {
  ServiceOptions options;
  options.max_body_bytes = 1024;
  RunningService svc(options);
  httplib::Client client("127.0.0.1", svc.port());
  auto res = client.Post("/v1/health", std::string(4096, 'x'), "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 413);
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/problem+json");
  EXPECT_EQ(nlohmann::json::parse(res->body).at("status"), 413);
}

TEST(HttpService, ChunkedBodyIsRefusedWith411) {
  RunningService svc;
  httplib::Client client("127.0.0.1", svc.port());
  auto res = client.Post(
      "/v1/health",
      [](size_t offset, httplib::DataSink& sink) {
        if (offset == 0) sink.write("{}", 2);
        sink.done();
        return true;
      },
      "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 411);
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/problem+json");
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
