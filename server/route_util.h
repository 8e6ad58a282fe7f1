// What every route of the API shares: answering JSON and store errors, reading ids and
// cursors, the media type check, and who the request is (bearer tokens).
// Thread safety: pure functions (authorize reads the Authenticator only).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "api/problem.h"
#include "core/status.h"
#include "server/auth.h"
#include "server/http_message.h"

namespace icedem::server {

// The problem for a failed store call; the Status (SQLite's words) goes to the log only.
void send_status(HttpResponse& res, const Status& status);
void send_json(HttpResponse& res, const nlohmann::json& body, int status = 200);

// A positive decimal id ("12"), or nullopt.
std::optional<int64_t> parse_id(const std::string& s);

// Page cursors: "b<id>" = entries older than id.
std::string encode_cursor(int64_t before);
std::optional<int64_t> decode_cursor(const std::string& c);

// A query parameter value for a link: RFC 3986 unreserved bytes as they are, every
// other byte as %XX.
std::string percent_encode(const std::string& value);

// ?limit= (1..1000) and ?cursor= of a paged list, into *limit and *before_id when
// given and valid; each bad one adds an error naming it.
void read_page_params(const HttpRequest& req, int* limit, int64_t* before_id,
                      std::vector<api::FieldError>* errors);
// 400 invalid-query listing `errors` (not empty).
api::Problem invalid_query(const std::vector<api::FieldError>& errors);

// application/json, application/problem+json or any +json type (parameters ignored).
bool is_json_content_type(const std::string& ct);

// Who the request is, or nullopt after answering 401 (no or a wrong token) or 403 (a
// user on an admin-only route). With tokens off: the anonymous admin.
std::optional<Principal> authorize(const Authenticator& auth, const HttpRequest& req,
                                   HttpResponse& res, bool admin_only = false);

// The record a route's first path parameter ("/v1/<what>s/{id}") names, fetched with
// `fetch(id)` (a Result<Record>), or nullopt after the answer: 404 for an unknown id,
// and for another's record when `who` is not an admin (exactly the same answer: no
// existence oracle); a store failure as send_status.
template <class Record, class Fetch>
std::optional<Record> find_owned(const std::string& what, Fetch fetch, const Principal& who,
                                 const HttpRequest& req, HttpResponse& res) {
  const auto id = parse_id(req.matches[1]);
  if (!id) {
    send_problem(res, api::not_found("no " + what + " " + api::excerpt(req.matches[1])));
    return std::nullopt;
  }
  Result<Record> record = fetch(*id);
  if (record.ok() && !who.admin() && record->submitted_by != who.name) {
    record = Status::NotFound("not " + who.name + "'s");
  }
  if (!record.ok()) {
    if (record.status().code() == StatusCode::kNotFound) {
      send_problem(res, api::not_found("no " + what + " " + std::to_string(*id)));
    } else {
      send_status(res, record.status());
    }
    return std::nullopt;
  }
  return std::move(*record);
}

}  // namespace icedem::server
