// HttpRequest / HttpResponse: the request a route handler reads and the answer it
// fills in, independent of the HTTP library underneath (server/http_service.cc parses
// and writes them with Boost.Beast). Member names follow the cpp-httplib ones the
// routes were first written against.
//
// Every string a client sent arrives here already checked by HttpService: the path
// and the query are percent-decoded and valid UTF-8, the header section is at most
// 16 KiB and 100 fields, the body at most ServiceOptions::max_body_bytes and never
// content-encoded. Header values and bodies may still hold any bytes: quote them in
// messages only through api::excerpt().
//
// Thread safety: plain values.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "api/problem.h"
#include "core/status.h"

namespace icedem::server {

struct HttpRequest {
  std::string method;                // as sent, e.g. "GET", "PROPFIND"
  std::string target;                // the request target as sent (not decoded), for logs
  std::string path;                  // percent-decoded path, without the query
  std::string body;                  // the whole body (chunked bodies de-chunked)
  std::vector<std::string> matches;  // the route regex's match: [0] whole path, [i] captures
  std::string remote_addr;           // the peer's IP address
  std::vector<std::pair<std::string, std::string>> headers;  // in arrival order
  std::vector<std::pair<std::string, std::string>> params;   // decoded query, in order

  // Header names compare case-insensitively; the first field of that name wins.
  bool has_header(std::string_view name) const;
  std::string get_header_value(std::string_view name) const;  // "" when absent
  bool has_param(std::string_view name) const;
  std::string get_param_value(std::string_view name) const;  // first value; "" when absent
};

struct HttpResponse {
  int status = 200;
  std::string body;
  // Content-Length, Connection and Transfer-Encoding are the service's: set here,
  // they are ignored.
  std::vector<std::pair<std::string, std::string>> headers;
  // A body made piecewise, for answers too large to hold whole (a large frame). When
  // set, `body` is not sent: HttpService calls it until it returns false, each call
  // replacing *chunk with the next bytes (an empty chunk is skipped), and sends them
  // with Transfer-Encoding: chunked (to HTTP/1.0 clients: gathered, Content-Length).
  // Not called for HEAD and 304. An error after the head went out cannot become a
  // problem any more: it is logged and the connection is aborted, so a client sees a
  // truncated chunked body (no last chunk), never a wrong one.
  std::function<Result<bool>(std::string* chunk)> body_source;
  // Appended to the request's access-log line, never sent (a problem's cause).
  std::string log_note;

  // Replaces any header of that name (case-insensitive). CR and LF are dropped from
  // `value`, so a header built from client input cannot split the response.
  void set_header(std::string_view name, std::string_view value);
  bool has_header(std::string_view name) const;
  std::string get_header_value(std::string_view name) const;  // "" when absent
  void remove_header(std::string_view name);
  void set_content(std::string content, std::string_view content_type);
  void set_content(const char* data, size_t size, std::string_view content_type);
};

// Fills `res` with the problem: its status, its JSON body, application/problem+json.
// Every error answer of the service is made by this.
void send_problem(HttpResponse& res, const api::Problem& p);

// A strong entity tag for an immutable body ("\"<16 hex digits>-<length>\""): for
// answers that never change once they exist (job results), so that a repeated GET
// with If-None-Match gets 304 (HttpService compares it).
std::string body_etag(std::string_view body);

// ASCII case-insensitive equality (header names, tokens).
bool iequals(std::string_view a, std::string_view b);

}  // namespace icedem::server
