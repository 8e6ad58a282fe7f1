#include "server/http_service.h"

#include <algorithm>
// Asio's scheduler trips GCC 12's -Wnull-dereference once inlined at -O2 (a pointer
// it checks on another path); the warning is about Boost's code, not ours.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#pragma GCC diagnostic pop
#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>
#include <utility>

#include "api/field_paths.h"
#include "api/problem.h"
#include "api/utf8.h"
#include "icedem/version.h"

namespace icedem::server {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = boost::beast::http;
using tcp = asio::ip::tcp;
using Parser = http::request_parser<http::string_body>;
using Clock = std::chrono::steady_clock;

namespace {

constexpr auto kStopGrace = std::chrono::seconds(1);   // stop(): then close everything
constexpr auto kLingerTime = std::chrono::seconds(1);  // draining after a refusal
constexpr size_t kLingerBytes = 1u << 20;

HttpResponse problem_response(const api::Problem& p) {
  HttpResponse res;
  send_problem(res, p);
  return res;
}

std::string utc_timestamp() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::ostringstream out;
  out << std::put_time(&tm, "%Y-%m-%dT%H:%M:%SZ");
  return out.str();
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// %XX decoding (and '+' as a space in a query); nullopt for a broken escape.
std::optional<std::string> percent_decode(std::string_view in, bool plus_is_space) {
  std::string out;
  out.reserve(in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i] == '%') {
      if (i + 2 >= in.size()) return std::nullopt;
      const int hi = hex_value(in[i + 1]), lo = hex_value(in[i + 2]);
      if (hi < 0 || lo < 0) return std::nullopt;
      out += static_cast<char>(hi * 16 + lo);
      i += 2;
    } else if (plus_is_space && in[i] == '+') {
      out += ' ';
    } else {
      out += in[i];
    }
  }
  return out;
}

// Whether If-None-Match (a list of entity tags, or "*") names `etag` (weak comparison,
// as RFC 9110 13.1.2 asks for this header).
bool none_match(std::string_view header, std::string_view etag) {
  auto opaque = [](std::string_view t) {
    t = trim(t);
    if (t.size() >= 2 && t[0] == 'W' && t[1] == '/') t.remove_prefix(2);
    return t;
  };
  const std::string_view mine = opaque(etag);
  while (!header.empty()) {
    const size_t comma = header.find(',');
    const std::string_view item = trim(header.substr(0, comma));
    if (item == "*" || (!item.empty() && opaque(item) == mine)) return true;
    if (comma == std::string_view::npos) break;
    header.remove_prefix(comma + 1);
  }
  return false;
}

// The refusal for a request the parser itself stopped on.
HttpResponse parse_refusal(const beast::error_code& ec, const Parser& parser, size_t max_body) {
  if (ec == http::error::header_limit) {
    // The request line is parsed (and kept) before the fields: without a target, the
    // limit was hit inside the request line.
    if (parser.get().target().empty()) {
      return problem_response(api::uri_too_long("the request line exceeds " +
                                                std::to_string(kMaxTargetBytes) + " bytes"));
    }
    return problem_response(api::header_fields_too_large(
        "the header section exceeds " + std::to_string(kMaxHeaderBytes) + " bytes"));
  }
  if (ec == http::error::body_limit) {
    return problem_response(
        api::payload_too_large("the request body exceeds " + std::to_string(max_body) + " bytes"));
  }
  if (ec == http::error::buffer_overflow) {
    return problem_response(
        api::bad_request("a chunk-size line or the trailer of the chunked body exceeds " +
                         std::to_string(kMaxSessionBufferBytes) + " bytes"));
  }
  return problem_response(api::bad_request("the request could not be parsed as HTTP/1.1"));
}

// Whether the error only means the peer went away or was too slow: nothing to answer.
bool silent_end(const beast::error_code& ec) {
  return ec == http::error::end_of_stream || ec == http::error::partial_message ||
         ec == beast::error::timeout || ec == asio::error::operation_aborted ||
         ec == asio::error::connection_reset || ec == asio::error::eof ||
         ec == asio::error::broken_pipe || ec == asio::error::bad_descriptor;
}

void fill_request(const http::request<http::string_body>& m, HttpRequest& req) {
  req.method = std::string(m.method_string());
  req.target = std::string(m.target());
  req.headers.clear();
  for (const auto& field : m) {
    req.headers.emplace_back(std::string(field.name_string()), std::string(field.value()));
  }
}

}  // namespace

// ---------------------------------------------------------------------------------
// The io_context, the acceptor and the set of live sessions.

struct HttpService::Impl {
  explicit Impl(int threads)
      : ioc(std::max(1, threads)),
        control(asio::make_strand(ioc)),
        acceptor(control),
        force_timer(control),
        retry_timer(control) {}
  asio::io_context ioc;
  asio::strand<asio::io_context::executor_type> control;  // acceptor and timers
  tcp::acceptor acceptor;
  asio::steady_timer force_timer;  // stop(): closes what is left after kStopGrace
  asio::steady_timer retry_timer;  // accept failed (out of descriptors): try again soon

  std::mutex lifecycle_mutex;
  bool stop_requested = false;
  bool running = false;

  std::mutex sessions_mutex;
  std::map<Session*, std::weak_ptr<Session>> sessions;
  std::atomic<int> active{0};  // sessions that count against max_connections
  std::atomic<bool> stopping{false};

  std::vector<std::shared_ptr<Session>> live_sessions() {
    std::lock_guard<std::mutex> lock(sessions_mutex);
    std::vector<std::shared_ptr<Session>> out;
    for (auto& [ptr, weak] : sessions) {
      if (auto s = weak.lock()) out.push_back(std::move(s));
    }
    return out;
  }
};

// One request on its way through the service: the parser and its limits, the head's
// checks, 100 Continue, the body, the handler and the bytes to write, in this order
// for a connection's Session and for handle_bytes() alike. The caller only moves
// bytes (a socket under deadlines, or a string) and does what each step returns.
class HttpService::Exchange {
 public:
  enum class Next {
    close,                   // the peer went away or stopped sending: nothing to answer
    write_and_close,         // write out() (a refusal, or the connection's last answer)
    write_and_keep,          // write out(), then read the next request
    read_body,               // read the body into parser(), then after_body()
    continue_and_read_body,  // write kContinue first, then as read_body
    dispatch,                // no body left to read: after_body({}) now
  };
  static constexpr std::string_view kContinue = "HTTP/1.1 100 Continue\r\n\r\n";

  Exchange(HttpService& service, const std::string& remote_addr) : service_(service) {
    parser_.header_limit(static_cast<std::uint32_t>(kMaxHeaderBytes));
    parser_.body_limit(static_cast<std::uint64_t>(service.options_.max_body_bytes));
    req_.remote_addr = remote_addr;
  }

  Parser& parser() { return parser_; }
  std::string& out() { return out_; }

  // The head was read into parser() with `ec`.
  Next after_head(const beast::error_code& ec) {
    t0_ = Clock::now();
    if (ec) return refuse(ec, 11);
    fill_request(parser_.get(), req_);
    if (std::optional<HttpResponse> refusal = service_.check_head(req_)) {
      out_ = service_.answer(req_, *refusal, false, parser_.get().version(), elapsed_ms());
      return Next::write_and_close;
    }
    if (parser_.is_done()) return Next::dispatch;
    if (iequals(trim(req_.get_header_value("Expect")), "100-continue") &&
        parser_.get().version() >= 11) {
      return Next::continue_and_read_body;  // only once the head passed every check
    }
    return Next::read_body;
  }

  // The body was read with `ec`. `served` counts the connection's answered requests
  // (this one included once it is dispatched); `stopping`: the service is stopping.
  Next after_body(const beast::error_code& ec, int& served, bool stopping) {
    if (ec) return refuse(ec, parser_.get().version());
    req_.body = std::move(parser_.get().body());
    HttpResponse res = service_.dispatch(req_);
    ++served;
    const bool keep =
        parser_.keep_alive() && !stopping && served < service_.options_.keep_alive_max_requests;
    out_ = service_.answer(req_, res, keep, parser_.get().version(), elapsed_ms());
    source_ = std::move(res.body_source);  // answer() left it only for a chunked body
    return keep ? Next::write_and_keep : Next::write_and_close;
  }

  enum class Piece { none, more, error };
  // After out() was written: the next chunk of a streamed body into `out` (the last
  // chunk once the source ends), `none` when nothing is left to write, `error` when
  // the source failed (logged): the caller aborts the connection.
  Piece next_piece(std::string& out) {
    out.clear();
    if (!source_) return Piece::none;
    std::string chunk;
    for (;;) {
      Result<bool> more = Status::Internal("the body source threw");
      try {
        more = source_(&chunk);
      } catch (const std::exception& e) {
        more = Status::Internal(e.what());
      }
      if (!more.ok()) {
        source_ = nullptr;
        std::lock_guard<std::mutex> lock(service_.log_mutex_);
        service_.log_ << utc_timestamp() << " error streaming " << api::excerpt(req_.method) << " "
                      << api::excerpt(req_.path) << ": "
                      << api::excerpt(more.status().message(), 512) << "; connection aborted"
                      << std::endl;
        return Piece::error;
      }
      if (!chunk.empty()) {
        char size_hex[20];
        std::snprintf(size_hex, sizeof size_hex, "%zx\r\n", chunk.size());
        out.reserve(chunk.size() + 32);
        out += size_hex;
        out += chunk;
        out += "\r\n";
        if (!*more) out += "0\r\n\r\n";
      } else if (!*more) {
        out = "0\r\n\r\n";
      } else {
        continue;
      }
      if (!*more) source_ = nullptr;
      return Piece::more;
    }
  }

 private:
  // The parser stopped on `ec`: silence for a peer that went away, else the refusal.
  Next refuse(const beast::error_code& ec, unsigned version) {
    if (silent_end(ec)) return Next::close;
    HttpResponse res = parse_refusal(ec, parser_, service_.options_.max_body_bytes);
    out_ = service_.answer(req_, res, false, version, elapsed_ms());
    return Next::write_and_close;
  }

  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0_).count();
  }

  HttpService& service_;
  Parser parser_;
  HttpRequest req_;
  Clock::time_point t0_ = Clock::now();
  std::string out_;
  std::function<Result<bool>(std::string*)> source_;  // a chunked body still to send
};

namespace {

// The bytes of handle_bytes() as a Beast SyncReadStream: read_some hands out as much
// as the caller's buffer takes, then end of stream (a client that sent all it had).
class MemoryStream {
 public:
  explicit MemoryStream(std::string_view bytes) : rest_(bytes) {}
  template <class MutableBuffers>
  size_t read_some(const MutableBuffers& buffers, beast::error_code& ec) {
    if (rest_.empty()) {
      ec = asio::error::eof;
      return 0;
    }
    ec = {};
    const size_t n = asio::buffer_copy(buffers, asio::buffer(rest_.data(), rest_.size()));
    rest_.remove_prefix(n);
    return n;
  }
  template <class MutableBuffers>
  size_t read_some(const MutableBuffers& buffers) {
    beast::error_code ec;
    const size_t n = read_some(buffers, ec);
    if (ec) throw beast::system_error(ec);
    return n;
  }

 private:
  std::string_view rest_;
};

}  // namespace

// One connection: reads requests one at a time under the deadlines, answers each.
// Every step runs on the connection's strand.
class HttpService::Session : public std::enable_shared_from_this<HttpService::Session> {
 public:
  Session(HttpService& service, tcp::socket socket, bool reject)
      : service_(service), stream_(std::move(socket)), reject_(reject) {
    beast::error_code ec;
    const auto endpoint = stream_.socket().remote_endpoint(ec);
    if (!ec) remote_ = endpoint.address().to_string();
  }

  ~Session() {
    Impl& impl = *service_.impl_;
    bool cancel_force = false;
    {
      std::lock_guard<std::mutex> lock(impl.sessions_mutex);
      impl.sessions.erase(this);
      if (!reject_) --impl.active;
      cancel_force = impl.stopping && impl.sessions.empty();
    }
    if (cancel_force) asio::post(impl.control, [&impl] { impl.force_timer.cancel(); });
  }

  // Registers the session and starts it on its strand.
  void start() {
    Impl& impl = *service_.impl_;
    {
      std::lock_guard<std::mutex> lock(impl.sessions_mutex);
      impl.sessions[this] = weak_from_this();
      if (!reject_) ++impl.active;
    }
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] {
      if (self->reject_) {
        self->refuse_over_capacity();
      } else {
        self->read_head();
      }
    });
  }

  // stop(): an idle or half-read connection closes now; one being answered closes
  // after its answer.
  void on_stop() {
    if (state_ == State::idle || state_ == State::reading_head) close_now();
  }

  asio::any_io_executor stream_executor() { return stream_.get_executor(); }

  void close_now() {
    state_ = State::closed;
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
    stream_.close();
  }

 private:
  enum class State { idle, reading_head, reading_body, handling, writing, lingering, closed };

  const ServiceOptions& options() const { return service_.options_; }
  bool stopping() const { return service_.impl_->stopping; }

  void refuse_over_capacity() {
    HttpRequest req;
    req.method = "-";
    req.target = "-";
    req.remote_addr = remote_;
    HttpResponse res = problem_response(
        api::over_capacity("the service has " + std::to_string(options().max_connections) +
                           " open connections; retry shortly"));
    write(service_.answer(req, res, false, 11, 0.0), false);
  }

  // The next request: an idle wait (keep-alive deadline) when nothing is buffered yet
  // on a kept-alive connection, then the head under its own deadline.
  void read_head() {
    if (stopping()) return close_now();
    if (served_ > 0 && buffer_.size() == 0) {
      state_ = State::idle;
      stream_.expires_after(std::chrono::seconds(options().keep_alive_timeout_s));
      stream_.async_read_some(buffer_.prepare(4096),
                              [self = shared_from_this()](beast::error_code ec, size_t n) {
                                if (ec || self->state_ == State::closed) return self->close_now();
                                self->buffer_.commit(n);
                                self->start_head();
                              });
      return;
    }
    start_head();
  }

  void start_head() {
    state_ = State::reading_head;
    exchange_.emplace(service_, remote_);
    read_request(options().header_timeout_s, /*head_only=*/true,
                 [this](beast::error_code ec) { step(exchange_->after_head(ec)); });
  }

  // Reads the request's head, or the rest of it, into the exchange's parser under a
  // deadline of timeout_s; then `then(ec)`, unless the connection closed meanwhile
  // (the handler holds the connection, `then` may use `this`).
  template <typename Then>
  void read_request(int timeout_s, bool head_only, Then then) {
    stream_.expires_after(std::chrono::seconds(timeout_s));
    auto done = [self = shared_from_this(), then](beast::error_code ec, size_t) {
      if (self->state_ != State::closed) then(ec);
    };
    if (head_only) {
      http::async_read_header(stream_, buffer_, exchange_->parser(), std::move(done));
    } else {
      http::async_read(stream_, buffer_, exchange_->parser(), std::move(done));
    }
  }

  // Does what the exchange asks for next.
  void step(Exchange::Next next) {
    using Next = Exchange::Next;
    switch (next) {
      case Next::close:
        return close_now();
      case Next::write_and_close:
      case Next::write_and_keep:
        return write(std::move(exchange_->out()), next == Next::write_and_keep);
      case Next::dispatch:
        state_ = State::handling;
        return step(exchange_->after_body({}, served_, stopping()));
      case Next::read_body:
        state_ = State::reading_body;
        return read_body();
      case Next::continue_and_read_body:
        state_ = State::reading_body;
        stream_.expires_after(std::chrono::seconds(options().write_timeout_s));
        asio::async_write(stream_,
                          asio::buffer(Exchange::kContinue.data(), Exchange::kContinue.size()),
                          [self = shared_from_this()](beast::error_code ec2, size_t) {
                            if (ec2 || self->state_ == State::closed) return self->close_now();
                            self->read_body();
                          });
        return;
    }
  }

  void read_body() {
    read_request(options().body_timeout_s, /*head_only=*/false, [this](beast::error_code ec) {
      state_ = State::handling;
      step(exchange_->after_body(ec, served_, stopping()));
    });
  }

  void write(std::string bytes, bool keep) {
    state_ = State::writing;
    out_ = std::move(bytes);
    send(keep);
  }

  // Writes out_, then the chunks of a streamed body one at a time, each under the
  // write deadline, so a client that stops reading is dropped, not waited for.
  void send(bool keep) {
    stream_.expires_after(std::chrono::seconds(options().write_timeout_s));
    asio::async_write(stream_, asio::buffer(out_),
                      [self = shared_from_this(), keep](beast::error_code ec, size_t) {
                        if (ec || self->state_ == State::closed) return self->close_now();
                        self->out_.clear();
                        if (self->exchange_) {
                          using Piece = Exchange::Piece;
                          const Piece p = self->exchange_->next_piece(self->out_);
                          if (p == Piece::error) return self->close_now();
                          if (p == Piece::more) return self->send(keep);
                        }
                        if (keep && !self->stopping()) return self->read_head();
                        self->linger();
                      });
  }

  // A close after an answer: stop sending, then read (and drop) what the client still
  // sends for a moment, so that the answer is not lost to a reset when unread bytes
  // sit in our receive buffer at close.
  void linger() {
    state_ = State::lingering;
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    if (ec) return close_now();
    stream_.expires_after(kLingerTime);
    drain();
  }

  void drain() {
    stream_.async_read_some(
        asio::buffer(drain_buffer_), [self = shared_from_this()](beast::error_code ec, size_t n) {
          self->drained_ += n;
          if (ec || self->drained_ > kLingerBytes || self->state_ == State::closed) {
            return self->close_now();
          }
          self->drain();
        });
  }

  HttpService& service_;
  beast::tcp_stream stream_;
  bool reject_;
  std::string remote_;
  beast::flat_buffer buffer_{kMaxSessionBufferBytes};
  std::optional<Exchange> exchange_;  // the request being read or answered
  std::string out_;
  int served_ = 0;
  size_t drained_ = 0;
  char drain_buffer_[4096];
  State state_ = State::idle;
};

namespace {

// The probes' answer once stop() was called (finalize() adds the Retry-After).
void answer_stopping(HttpResponse& res, const std::string& server_id) {
  res.status = 503;
  res.set_content(api::dump_json({{"status", "stopping"},
                                  {"version", kVersion},
                                  {"server_id", server_id},
                                  {"detail", "the server is shutting down"}}),
                  "application/json");
}

}  // namespace

// ---------------------------------------------------------------------------------

HttpService::HttpService(ServiceOptions options, std::ostream& log)
    : options_(std::move(options)),
      log_(log),
      impl_(std::make_unique<Impl>(options_.http_threads)) {
  port_ = options_.port;
  compute_allowed_hosts();
  // /v1/health as it always was (the store's check), and the two probes a load
  // balancer or Kubernetes wants apart: live (the process answers; restart it when
  // not) and ready (it can serve: route traffic to it when so).
  route("GET", "/v1/health",
        [this](const HttpRequest&, HttpResponse& res) { answer_health(res, false); });
  route("GET", "/v1/health/ready",
        [this](const HttpRequest&, HttpResponse& res) { answer_health(res, true); });
  route("GET", "/v1/health/live", [this](const HttpRequest&, HttpResponse& res) {
    if (shutting_down_.load()) return answer_stopping(res, options_.server_id);
    res.set_content(
        api::dump_json(
            {{"status", "ok"}, {"version", kVersion}, {"server_id", options_.server_id}}),
        "application/json");
  });
}

void HttpService::answer_health(HttpResponse& res, bool ready_probe) {
  std::function<Status()> check;
  {
    std::lock_guard<std::mutex> lock(health_mutex_);
    check = health_check_;
  }
  // A stopping server takes no more work: the ready probe says so, so that a balancer
  // stops sending before the socket closes.
  if (ready_probe && shutting_down_.load()) return answer_stopping(res, options_.server_id);
  const Status status = check ? check() : Status::Ok();
  nlohmann::json body = {{"status", status.ok() ? "ok" : "unavailable"}, {"version", kVersion}};
  if (ready_probe) body["server_id"] = options_.server_id;
  if (!status.ok()) {
    // The check's own words (SQLite's message, a file path) are for the operator: they
    // go to the access log; the client reads ours. finalize() adds the Retry-After.
    res.status = 503;
    res.log_note = api::status_text(status);
    body["detail"] = "the job store cannot answer just now; retry later";
  }
  res.set_content(api::dump_json(body), "application/json");
}

HttpService::~HttpService() {
  stop();
  beast::error_code ec;
  impl_->acceptor.close(ec);
}

void HttpService::set_health_check(std::function<Status()> check) {
  std::lock_guard<std::mutex> lock(health_mutex_);
  health_check_ = std::move(check);
}

void HttpService::compute_allowed_hosts() {
  exact_hosts_.clear();
  any_port_hosts_.clear();
  allow_any_host_ = false;
  const std::string port = std::to_string(port_);
  auto exact = [&](const std::string& name) {
    exact_hosts_.push_back(name);
    exact_hosts_.push_back(name + ":" + port);
  };
  if (!options_.allowed_hosts.empty()) {
    for (const std::string& h : options_.allowed_hosts) {
      const std::string name = lower(trim(h));
      if (name.empty()) continue;
      // "name" allows every port; "name:port" (or "[v6]:port") only that one.
      const bool has_port = name.front() == '[' ? name.find("]:") != std::string::npos
                                                : std::count(name.begin(), name.end(), ':') == 1;
      if (has_port) {
        exact_hosts_.push_back(name);
      } else {
        any_port_hosts_.push_back(name);
      }
    }
    return;
  }
  const std::string host = lower(options_.host);
  if (host == "0.0.0.0" || host == "::" || host.empty()) {
    allow_any_host_ = true;
  } else if (host == "127.0.0.1" || host == "::1" || host == "localhost") {
    exact("127.0.0.1");
    exact("localhost");
    exact("[::1]");
  } else {
    exact(host.find(':') != std::string::npos ? "[" + host + "]" : host);
  }
}

bool HttpService::host_allowed(std::string_view host_value) const {
  if (allow_any_host_) return true;
  const std::string host = lower(trim(host_value));
  if (std::find(exact_hosts_.begin(), exact_hosts_.end(), host) != exact_hosts_.end()) {
    return true;
  }
  for (const std::string& name : any_port_hosts_) {
    if (host == name) return true;
    if (host.size() > name.size() + 1 && host.compare(0, name.size(), name) == 0 &&
        host[name.size()] == ':' &&
        host.find_first_not_of("0123456789", name.size() + 1) == std::string::npos) {
      return true;
    }
  }
  return false;
}

std::optional<HttpResponse> HttpService::check_head(HttpRequest& req) const {
  if (req.headers.size() > kMaxHeaderFields) {
    return problem_response(api::header_fields_too_large(
        "the request has " + std::to_string(req.headers.size()) + " header fields; at most " +
        std::to_string(kMaxHeaderFields) + " are accepted"));
  }
  if (req.target.size() > kMaxTargetBytes) {
    return problem_response(
        api::uri_too_long("the request target has " + std::to_string(req.target.size()) +
                          " bytes; at most " + std::to_string(kMaxTargetBytes) + " are accepted"));
  }
  // The target: origin form, or absolute form (its scheme and authority dropped).
  std::string_view target = req.target;
  if (target.rfind("http://", 0) == 0 || target.rfind("https://", 0) == 0) {
    target.remove_prefix(target.find("//") + 2);
    const size_t slash = target.find('/');
    target = slash == std::string_view::npos ? std::string_view("/") : target.substr(slash);
  }
  if (target.empty() || target[0] != '/') {
    return problem_response(api::bad_request("the request target must be a path starting with /"));
  }
  const size_t question = target.find('?');
  const std::string_view raw_path = target.substr(0, question);
  std::optional<std::string> path = percent_decode(raw_path, false);
  if (!path || !api::is_valid_utf8(*path) || path->find('\0') != std::string::npos) {
    return problem_response(api::bad_request(
        "the request path is not valid UTF-8 once percent-decoded: " + api::excerpt(raw_path)));
  }
  req.path = std::move(*path);
  req.params.clear();
  if (question != std::string_view::npos) {
    std::string_view query = target.substr(question + 1);
    while (!query.empty()) {
      const size_t amp = query.find('&');
      const std::string_view item = query.substr(0, amp);
      if (!item.empty()) {
        if (req.params.size() == kMaxQueryParams) {
          return problem_response(api::bad_request(
              "the query has more than " + std::to_string(kMaxQueryParams) + " parameters"));
        }
        const size_t eq = item.find('=');
        std::optional<std::string> key = percent_decode(item.substr(0, eq), true);
        std::optional<std::string> value = percent_decode(
            eq == std::string_view::npos ? std::string_view() : item.substr(eq + 1), true);
        if (!key || !value || !api::is_valid_utf8(*key) || !api::is_valid_utf8(*value)) {
          return problem_response(api::bad_request(
              "the query is not valid UTF-8 once percent-decoded: " + api::excerpt(item)));
        }
        req.params.emplace_back(std::move(*key), std::move(*value));
      }
      if (amp == std::string_view::npos) break;
      query.remove_prefix(amp + 1);
    }
  }
  if (!req.has_header("Host")) {
    return problem_response(api::bad_request("the request has no Host header"));
  }
  if (!host_allowed(req.get_header_value("Host"))) {
    return problem_response(api::misdirected_request("this service does not answer for host " +
                                                     api::excerpt(req.get_header_value("Host")) +
                                                     " (see icedem serve --allowed-hosts)"));
  }
  for (const auto& [name, value] : req.headers) {
    if (iequals(name, "Content-Encoding") && !iequals(trim(value), "identity")) {
      return problem_response(
          api::unsupported_media_type("request bodies are not accepted with Content-Encoding " +
                                      api::excerpt(value) + "; send them uncompressed"));
    }
    if (iequals(name, "Transfer-Encoding") && !iequals(trim(value), "chunked")) {
      return problem_response(api::bad_request("only Transfer-Encoding: chunked is accepted, got " +
                                               api::excerpt(value)));
    }
  }
  return std::nullopt;
}

namespace {
bool has_overlong_segment(const std::string& path) {
  size_t run = 0;
  for (const char c : path) {
    run = c == '/' ? 0 : run + 1;
    if (run > kMaxPathSegmentBytes) return true;
  }
  return false;
}
}  // namespace

HttpResponse HttpService::dispatch(HttpRequest& req) {
  const std::string method = req.method == "HEAD" ? "GET" : req.method;
  if (has_overlong_segment(req.path)) {
    return problem_response(
        api::not_found("no route for " + api::excerpt(req.method) + " " + api::excerpt(req.path)));
  }
  const Handler* handler = nullptr;
  bool path_known = false;
  try {
    std::smatch match;
    for (const RouteEntry& r : routes_) {
      if (!std::regex_match(req.path, match, r.regex)) continue;
      path_known = true;
      for (const auto& [m, h] : r.handlers) {
        if (m == method) {
          handler = &h;
          break;
        }
      }
      if (handler != nullptr) {
        req.matches.clear();
        for (const auto& sub : match) req.matches.push_back(sub.str());
        break;
      }
    }
  } catch (const std::exception& e) {  // std::regex_error (complexity) on odd paths
    std::lock_guard<std::mutex> lock(log_mutex_);
    log_ << utc_timestamp() << " error routing " << api::excerpt(req.path) << ": " << e.what()
         << std::endl;
    return problem_response(api::internal_error("the server failed while routing the request"));
  }
  if (handler == nullptr) {
    if (!path_known) {
      return problem_response(api::not_found("no route for " + api::excerpt(req.method) + " " +
                                             api::excerpt(req.path)));
    }
    const std::string allow = allowed_methods(req.path);
    HttpResponse res;
    if (req.method == "OPTIONS") {
      res.status = 204;
    } else {
      res =
          problem_response(api::method_not_allowed(api::excerpt(req.method) + " is not served on " +
                                                   api::excerpt(req.path) + "; allowed: " + allow));
    }
    res.set_header("Allow", allow);
    return res;
  }
  HttpResponse res;
  try {
    (*handler)(req, res);
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(log_mutex_);
    log_ << utc_timestamp() << " error " << api::excerpt(req.method) << " "
         << api::excerpt(req.path) << ": " << e.what() << std::endl;
    res = problem_response(api::internal_error("the server failed while handling the request"));
  } catch (...) {
    res = problem_response(api::internal_error("the server failed while handling the request"));
  }
  return res;
}

void HttpService::finalize(const HttpRequest& req, HttpResponse& res) const {
  if (res.status < 200 || res.status > 599) {
    res = problem_response(api::internal_error("the handler gave no valid HTTP status"));
  }
  if (res.status == 503 && !res.has_header("Retry-After")) {
    res.set_header("Retry-After", std::to_string(kRetryAfterS));
  }
  if (res.status == 200 && (req.method == "GET" || req.method == "HEAD") &&
      res.has_header("ETag") && req.has_header("If-None-Match") &&
      none_match(req.get_header_value("If-None-Match"), res.get_header_value("ETag"))) {
    res.status = 304;
    res.body.clear();
    res.body_source = nullptr;
    res.remove_header("Content-Type");
  }
  res.set_header("X-Content-Type-Options", "nosniff");
}

std::string HttpService::answer(const HttpRequest& req, HttpResponse& res, bool keep_alive,
                                unsigned version, double elapsed_ms) {
  finalize(req, res);
  const bool no_body = res.status == 204 || res.status == 304;
  if (res.body_source && !no_body && version < 11) gather_body(req, res);  // no chunking
  // HEAD answers the head a GET would get: chunked, without the chunks.
  const bool chunked = res.body_source && !no_body;
  if (req.method == "HEAD") res.body_source = nullptr;
  record(req, res, elapsed_ms);
  std::string reason(http::obsolete_reason(static_cast<http::status>(res.status)));
  if (reason.empty() || reason[0] == '<') reason = "Status";
  std::string out = "HTTP/1.1 " + std::to_string(res.status) + " " + reason + "\r\n";
  for (const auto& [name, value] : res.headers) {
    if (iequals(name, "Content-Length") || iequals(name, "Connection") ||
        iequals(name, "Transfer-Encoding") || name.find_first_of(":\r\n ") != std::string::npos) {
      continue;
    }
    out += name + ": " + value + "\r\n";
  }
  if (chunked) {
    out += "Transfer-Encoding: chunked\r\n";  // the body follows in Exchange::next_piece
  } else if (!no_body) {
    out += "Content-Length: " + std::to_string(res.body.size()) + "\r\n";
  }
  if (!keep_alive) {
    out += "Connection: close\r\n";
  } else if (version < 11) {
    out += "Connection: keep-alive\r\n";
  }
  out += "\r\n";
  if (!no_body && req.method != "HEAD") out += res.body;
  return out;
}

void HttpService::gather_body(const HttpRequest& req, HttpResponse& res) {
  std::string chunk;
  for (;;) {
    Result<bool> more = Status::Internal("the body source threw");
    try {
      more = res.body_source(&chunk);
    } catch (const std::exception& e) {
      more = Status::Internal(e.what());
    }
    if (!more.ok()) {
      {
        std::lock_guard<std::mutex> lock(log_mutex_);
        log_ << utc_timestamp() << " error streaming " << api::excerpt(req.method) << " "
             << api::excerpt(req.path) << ": " << api::excerpt(more.status().message(), 512)
             << std::endl;
      }
      res = problem_response(api::internal_error("the server failed while reading the answer"));
      return;
    }
    res.body += chunk;
    if (!*more) break;
  }
  res.body_source = nullptr;
}

void HttpService::record(const HttpRequest& req, const HttpResponse& res, double elapsed_ms) {
  {
    std::lock_guard<std::mutex> lock(counts_mutex_);
    ++request_counts_[{route_label(req.path), res.status}];
  }
  if (!options_.access_log) return;
  std::ostringstream line;
  line << utc_timestamp() << " " << (req.remote_addr.empty() ? "-" : req.remote_addr) << " \""
       << (req.method.empty() ? "-" : api::excerpt(req.method, 32)) << " "
       << (req.target.empty() ? "-" : api::excerpt(req.target, 1024)) << "\" " << res.status << " "
       << res.body.size() << " " << std::fixed << std::setprecision(1) << elapsed_ms << "ms";
  if (!res.log_note.empty()) line << " cause: " << api::excerpt(res.log_note, 512);
  std::lock_guard<std::mutex> lock(log_mutex_);
  log_ << line.str() << std::endl;
}

std::string HttpService::handle_bytes(std::string_view raw, const std::string& remote_addr) {
  MemoryStream input(raw);
  beast::flat_buffer buffer{kMaxSessionBufferBytes};  // the same bound as a connection's
  std::string out;
  for (int served = 0;;) {
    Exchange exchange(*this, remote_addr);
    beast::error_code ec;
    http::read_header(input, buffer, exchange.parser(), ec);
    for (Exchange::Next next = exchange.after_head(ec);;) {
      using Next = Exchange::Next;
      if (next == Next::close) return out;  // a connection would wait for its deadline
      if (next == Next::write_and_close || next == Next::write_and_keep) {
        out += exchange.out();
        std::string piece;
        for (;;) {
          const Exchange::Piece p = exchange.next_piece(piece);
          if (p == Exchange::Piece::error) return out;  // a connection is aborted here
          if (p == Exchange::Piece::none) break;
          out += piece;
        }
        if (next == Next::write_and_close) return out;
        break;
      }
      if (next == Next::dispatch) {
        next = exchange.after_body({}, served, false);
        continue;
      }
      if (next == Next::continue_and_read_body) out += Exchange::kContinue;
      ec = {};
      http::read(input, buffer, exchange.parser(), ec);
      next = exchange.after_body(ec, served, false);
    }
  }
}

// ---------------------------------------------------------------------------------
// Routes.

std::map<std::pair<std::string, int>, int64_t> HttpService::request_counts() const {
  std::lock_guard<std::mutex> lock(counts_mutex_);
  return request_counts_;
}

std::string HttpService::route_label(const std::string& path) {
  // Known shapes only, so that a client cannot blow up the label set with odd paths.
  std::string out;
  size_t start = 1;
  int segments = 0;
  while (start <= path.size()) {
    size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    std::string seg = path.substr(start, end - start);
    if (!seg.empty() && seg.find_first_not_of("0123456789") == std::string::npos) {
      seg = "{id}";
    } else if (segments == 2 && out == "/v1/presets") {
      seg = "{name}";
    } else if (seg.size() > 4 && seg.compare(seg.size() - 4, 4, ".svg") == 0) {
      seg = "{k}.svg";
    }
    out += "/" + seg;
    if (++segments > 6) return "other";
    start = end + 1;
  }
  static const char* const kKnown[] = {"/v1/health",
                                       "/v1/health/live",
                                       "/v1/health/ready",
                                       "/v1/jobs",
                                       "/v1/jobs/{id}",
                                       "/v1/jobs/{id}/summary",
                                       "/v1/jobs/{id}/series",
                                       "/v1/jobs/{id}/frames/{k}.svg",
                                       "/v1/openapi.json",
                                       "/metrics",
                                       "/",
                                       "/v1/presets",
                                       "/v1/presets/{name}"};
  for (const char* k : kKnown) {
    if (out == k) return out;
  }
  return "other";
}

void HttpService::route(const std::string& method, const std::string& pattern, Handler handler) {
  auto it = std::find_if(routes_.begin(), routes_.end(),
                         [&](const RouteEntry& r) { return r.pattern == pattern; });
  if (it == routes_.end()) {
    routes_.push_back({pattern, std::regex(pattern), {}, {}});
    it = routes_.end() - 1;
  }
  it->methods.push_back(method);
  if (method == "GET") it->methods.push_back("HEAD");
  it->handlers.emplace_back(method, std::move(handler));
}

std::vector<std::pair<std::string, std::vector<std::string>>> HttpService::routes() const {
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  for (const RouteEntry& r : routes_) out.emplace_back(r.pattern, r.methods);
  return out;
}

std::string HttpService::allowed_methods(const std::string& path) const {
  if (has_overlong_segment(path)) return {};
  std::vector<std::string> methods;
  for (const RouteEntry& r : routes_) {
    if (!std::regex_match(path, r.regex)) continue;
    for (const std::string& m : r.methods) {
      if (std::find(methods.begin(), methods.end(), m) == methods.end()) methods.push_back(m);
    }
  }
  if (methods.empty()) return {};
  std::string out;
  for (const std::string& m : methods) out += m + ", ";
  return out + "OPTIONS";
}

// ---------------------------------------------------------------------------------
// Lifecycle.

Status HttpService::bind() {
  Impl& impl = *impl_;
  beast::error_code ec;
  std::string host = options_.host;
  if (host == "localhost") host = "127.0.0.1";
  asio::ip::address address = asio::ip::make_address(host, ec);
  if (ec) {
    tcp::resolver resolver(impl.ioc);
    const auto results = resolver.resolve(host, "", ec);
    if (ec || results.empty()) return Status::Unavailable("cannot resolve " + options_.host);
    address = results.begin()->endpoint().address();
  }
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(options_.port));
  const std::string where = options_.host + ":" + std::to_string(options_.port);
  impl.acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl.acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) impl.acceptor.bind(endpoint, ec);
  if (!ec) impl.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    beast::error_code ignored;
    impl.acceptor.close(ignored);
    return Status::Unavailable("cannot bind to " + where + " (in use?)");
  }
  port_ = impl.acceptor.local_endpoint(ec).port();
  compute_allowed_hosts();
  return Status::Ok();
}

void HttpService::accept_next() {
  Impl& impl = *impl_;
  impl.acceptor.async_accept(
      asio::make_strand(impl.ioc),
      asio::bind_executor(impl.control, [this](beast::error_code ec, tcp::socket socket) {
        Impl& im = *impl_;
        if (ec == asio::error::operation_aborted || !im.acceptor.is_open() || im.stopping) return;
        if (ec) {
          // Out of descriptors, most likely: try again shortly instead of spinning.
          im.retry_timer.expires_after(std::chrono::milliseconds(50));
          im.retry_timer.async_wait(asio::bind_executor(im.control, [this](beast::error_code e) {
            if (!e && !impl_->stopping) accept_next();
          }));
          return;
        }
        beast::error_code ignored;
        // Without it a kept-alive answer waits ~40 ms for the client's delayed ACK
        // (Nagle): 23 requests a second per connection.
        socket.set_option(tcp::no_delay(true), ignored);
        if (options_.on_accept) options_.on_accept(static_cast<int>(socket.native_handle()));
        const bool reject = im.active.load() >= options_.max_connections;
        // Accept the next one first: should the session not be made (bad_alloc, a
        // closed peer), accepting must not stop with it.
        accept_next();
        try {
          std::make_shared<Session>(*this, std::move(socket), reject)->start();
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(log_mutex_);
          log_ << utc_timestamp() << " error accepting a connection: " << e.what() << std::endl;
        }
      }));
}

void HttpService::begin_shutdown() {
  Impl& impl = *impl_;
  bool any = false;
  {
    std::lock_guard<std::mutex> lock(impl.sessions_mutex);
    impl.stopping = true;
    any = !impl.sessions.empty();
  }
  beast::error_code ec;
  impl.acceptor.close(ec);
  impl.retry_timer.cancel();
  for (const auto& s : impl.live_sessions()) {
    asio::post(s->stream_executor(), [s] { s->on_stop(); });
  }
  if (!any) return;
  impl.force_timer.expires_after(kStopGrace);
  impl.force_timer.async_wait(asio::bind_executor(impl.control, [this](beast::error_code e) {
    if (e) return;
    for (const auto& s : impl_->live_sessions()) {
      asio::post(s->stream_executor(), [s] { s->close_now(); });
    }
  }));
}

Status HttpService::listen() {
  Impl& impl = *impl_;
  {
    std::lock_guard<std::mutex> lock(impl.lifecycle_mutex);
    if (impl.stop_requested) {
      beast::error_code ec;
      impl.acceptor.close(ec);
      return Status::Ok();
    }
    if (!impl.acceptor.is_open()) return Status::FailedPrecondition("listen() before bind()");
    impl.running = true;
  }
  asio::post(impl.control, [this] { accept_next(); });
  auto run = [this] {
    for (;;) {
      try {
        impl_->ioc.run();
        return;
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(log_mutex_);
        log_ << utc_timestamp() << " error in the HTTP loop: " << e.what() << std::endl;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int i = 1; i < std::max(1, options_.http_threads); ++i) threads.emplace_back(run);
  run();
  for (std::thread& t : threads) t.join();
  {
    std::lock_guard<std::mutex> lock(impl.lifecycle_mutex);
    impl.running = false;
  }
  return Status::Ok();
}

void HttpService::stop() {
  Impl& impl = *impl_;
  std::lock_guard<std::mutex> lock(impl.lifecycle_mutex);
  shutting_down_.store(true);
  if (impl.stop_requested) return;
  impl.stop_requested = true;
  if (impl.running) asio::post(impl.control, [this] { begin_shutdown(); });
}

}  // namespace icedem::server
