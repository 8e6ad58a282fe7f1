#include "api/problem.h"

#include <utility>

namespace icedem::api {

nlohmann::json Problem::to_json() const {
  nlohmann::json j = {{"type", type()}, {"title", title}, {"status", status}, {"detail", detail}};
  if (!errors.empty()) {
    auto& list = j["errors"] = nlohmann::json::array();
    for (const auto& e : errors) list.push_back({{"path", e.path}, {"message", e.message}});
  }
  return j;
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

Problem from_status(const Status& status) {
  switch (status.code()) {
    case StatusCode::kNotFound:
      return not_found(status.message());
    case StatusCode::kInvalidArgument:
    case StatusCode::kOutOfRange: {
      Problem p = make(422, "invalid-input", "Invalid input", status.ToString());
      if (!status.path().empty()) p.errors.push_back({status.path(), status.message()});
      return p;
    }
    case StatusCode::kUnavailable:
      return make(503, "unavailable", "Service unavailable", status.message());
    default:
      return internal_error(status.message());
  }
}

}  // namespace icedem::api
