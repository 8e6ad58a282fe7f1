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

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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
  std::string to_string() const { return to_json().dump(2); }
};

// The problems the service answers with; each names its HTTP status.
Problem not_found(std::string detail);
Problem method_not_allowed(std::string detail);
Problem bad_request(std::string detail);
Problem payload_too_large(std::string detail);
Problem length_required(std::string detail);
Problem unsupported_media_type(std::string detail);
Problem internal_error(std::string detail);
// A Status that failed on user input, as a 422 listing its path (when it has one).
Problem from_status(const Status& status);

}  // namespace icedem::api
