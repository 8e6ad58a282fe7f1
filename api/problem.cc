#include "api/problem.h"

#include <algorithm>
#include <utility>

#include "api/field_paths.h"

namespace icedem::api {

nlohmann::json Problem::to_json() const {
  nlohmann::json j = {{"type", type()}, {"title", title}, {"status", status}, {"detail", detail}};
  if (!errors.empty()) {
    auto& list = j["errors"] = nlohmann::json::array();
    for (const auto& e : errors) list.push_back({{"path", e.path}, {"message", e.message}});
  }
  return j;
}

std::string Problem::dump_json(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string excerpt(std::string_view input, size_t max_bytes) {
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  const size_t n = std::min(input.size(), max_bytes);
  out.reserve(n + 24);
  for (size_t k = 0; k < n; ++k) {
    const unsigned char c = static_cast<unsigned char>(input[k]);
    if (c >= 0x20 && c < 0x7f && c != '\\' && c != '"') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (input.size() > n) out += "... (" + std::to_string(input.size()) + " bytes)";
  return out;
}

namespace {
Problem make(int status, const char* slug, const char* title, std::string detail) {
  return Problem{status, slug, title, std::move(detail), {}};
}
}  // namespace

Problem not_found(std::string detail) {
  return make(404, "not-found", "Not found", std::move(detail));
}
Problem method_not_allowed(std::string detail) {
  return make(405, "method-not-allowed", "Method not allowed", std::move(detail));
}
Problem bad_request(std::string detail) {
  return make(400, "bad-request", "Bad request", std::move(detail));
}
Problem malformed_json(std::string detail) {
  return make(400, "malformed-json", "Malformed JSON", std::move(detail));
}
Problem payload_too_large(std::string detail) {
  return make(413, "payload-too-large", "Payload too large", std::move(detail));
}
Problem length_required(std::string detail) {
  return make(411, "length-required", "Length required", std::move(detail));
}
Problem unsupported_media_type(std::string detail) {
  return make(415, "unsupported-media-type", "Unsupported media type", std::move(detail));
}
Problem internal_error(std::string detail) {
  return make(500, "internal-error", "Internal server error", std::move(detail));
}

Problem unauthorized(std::string detail) {
  return make(401, "unauthorized", "Unauthorized", std::move(detail));
}
Problem forbidden(std::string detail) {
  return make(403, "forbidden", "Forbidden", std::move(detail));
}
Problem uri_too_long(std::string detail) {
  return make(414, "uri-too-long", "URI too long", std::move(detail));
}
Problem misdirected_request(std::string detail) {
  return make(421, "misdirected-request", "Misdirected request", std::move(detail));
}
Problem header_fields_too_large(std::string detail) {
  return make(431, "request-header-fields-too-large", "Request header fields too large",
              std::move(detail));
}
Problem over_capacity(std::string detail) {
  return make(503, "over-capacity", "Over capacity", std::move(detail));
}

Problem from_status(const Status& status) {
  switch (status.code()) {
    case StatusCode::kNotFound:
      return not_found(status.message());
    case StatusCode::kInvalidArgument:
    case StatusCode::kOutOfRange: {
      Problem p = make(422, "invalid-input", "Invalid input", status_text(status));
      if (!status.field().empty())
        p.errors.push_back({field_path(status.field()), status.message()});
      return p;
    }
    // The store's and the run's own failures carry a library's words (SQLite's
    // message): the answer says what happened in ours, the caller logs the Status.
    case StatusCode::kUnavailable:
      return make(503, "unavailable", "Service unavailable",
                  "the job store cannot be used just now (busy, full or failing); retry later");
    default:
      return internal_error("the service failed; the cause is in its log");
  }
}

}  // namespace icedem::api
