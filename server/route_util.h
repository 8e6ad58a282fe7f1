// What every route of the API shares: answering JSON and store errors, reading ids and
// cursors, the media type check, and who the request is (bearer tokens).
// Thread safety: pure functions (authorize reads the Authenticator only).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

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

// application/json, application/problem+json or any +json type (parameters ignored).
bool is_json_content_type(const std::string& ct);

// Who the request is, or nullopt after answering 401 (no or a wrong token) or 403 (a
// user on an admin-only route). With tokens off: the anonymous admin.
std::optional<Principal> authorize(const Authenticator& auth, const HttpRequest& req,
                                   HttpResponse& res, bool admin_only = false);

}  // namespace icedem::server
