// Problem: an RFC 9457 problem-details error, the one error format of the public API.
//
//   {"type", "title", "status", "detail", "errors": [{"path", "message"}]}
//
// `type` is a relative URI reference "/problems/<slug>" (documented in docs/api.md);
// `errors` lists every invalid input field as a JSON Pointer. The CLI prints the same
// object, so a script sees identical text whether it ran a job locally or over HTTP.
//
// Thread safety: plain values.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"

namespace icedem::api {

inline constexpr const char* kProblemContentType = "application/problem+json";

struct FieldError {
  std::string path;     // JSON Pointer into the request body, e.g. "/ice/concentration"
  std::string message;  // the rule the value broke, e.g. "must be between 0 and 1"
};

struct Problem {
  int status = 500;    // HTTP status code
  std::string slug;    // short machine name: "not-found", "invalid-scenario", ...
  std::string title;   // short human summary, the same for every instance of this slug
  std::string detail;  // this occurrence, in words
  std::vector<FieldError> errors;

  std::string type() const { return "/problems/" + slug; }
  nlohmann::json to_json() const;
  // The JSON text to send: never throws, whatever bytes the fields hold (see dump_json).
  std::string body() const { return dump_json(to_json()); }
  std::string to_string() const { return dump_json(to_json(), 2); }

  // dump() that cannot throw: invalid UTF-8 in any string becomes U+FFFD instead of a
  // json::type_error (which, escaping a handler, used to take the process down).
  static std::string dump_json(const nlohmann::json& j, int indent = -1);
};

// Every answer goes out through this: JSON text for `j` that never throws.
inline std::string dump_json(const nlohmann::json& j, int indent = -1) {
  return Problem::dump_json(j, indent);
}

// A short, printable excerpt of client input for an error message: at most `max_bytes`
// bytes of it, with every byte outside printable ASCII (and the backslash and quote)
// written as \xNN, and a note of the full length when it was cut. Error details quote
// client input only through this, so they never reflect a large or binary value back.
std::string excerpt(std::string_view input, size_t max_bytes = 48);

// The problems the service answers with; each names its HTTP status.
Problem not_found(std::string detail);
Problem method_not_allowed(std::string detail);
Problem bad_request(std::string detail);
// 400 malformed-json: a body that is not JSON this service accepts (scenario or study).
Problem malformed_json(std::string detail);
Problem payload_too_large(std::string detail);
Problem length_required(std::string detail);
Problem unsupported_media_type(std::string detail);
Problem internal_error(std::string detail);
// The refusals of the HTTP front end and of the token check (docs/api.md).
Problem unauthorized(std::string detail);             // 401
Problem forbidden(std::string detail);                // 403
Problem uri_too_long(std::string detail);             // 414
Problem misdirected_request(std::string detail);      // 421
Problem header_fields_too_large(std::string detail);  // 431
Problem over_capacity(std::string detail);            // 503
// A Status that failed on user input, as a 422 listing its path (when it has one).
// Unavailable (503) and internal (500) failures carry a library's words (SQLite's
// message): their detail says what happened in ours, and the caller logs
// status.ToString() where it has a log.
Problem from_status(const Status& status);

}  // namespace icedem::api
