// What every route of the API shares: answering JSON and store errors, reading ids and
// cursors, the media type check, who the request is (bearer tokens), finding the
// caller's job or study, and answering a submission.
// Thread safety: pure functions (authorize reads the Authenticator only), but
// install_collection, which installs routes before the service listens.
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
#include "server/http_service.h"
#include "server/job_service.h"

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
// Sends invalid_query(errors) when there are errors: true then, false (nothing sent)
// when there are none.
bool send_invalid_query(const std::vector<api::FieldError>& errors, HttpResponse& res);

// application/json, application/problem+json or any +json type (parameters ignored).
bool is_json_content_type(const std::string& ct);

// Who the request is, or nullopt after answering 401 (no or a wrong token) or 403 (a
// user on an admin-only route). With tokens off: the anonymous admin.
std::optional<Principal> authorize(const Authenticator& auth, const HttpRequest& req,
                                   HttpResponse& res, bool admin_only = false);

// A route of the job or study API: called for an authorized request (authorize
// answers 401 and 403 itself) with who it is.
using RouteHandle = void (*)(JobService& jobs, const Principal& who, const HttpRequest& req,
                             HttpResponse& res);

// The routes of a collection of records (`path`: "/v1/jobs"), as the jobs and the
// studies have them: POST `path` submits, GET `path` lists, GET and DELETE
// "<path>/{id}" get and dismiss; then GET "<path>/{id}<part>" for each of `parts`.
struct CollectionRoutes {
  RouteHandle submit, list, get, dismiss;
};
// Installs them on `http` in that order (the first route that matches a path serves it).
// REQUIRES: `jobs` and `auth` outlive the routes.
void install_collection(HttpService& http, JobService& jobs, const Authenticator& auth,
                        const std::string& path, const CollectionRoutes& routes,
                        const std::vector<std::pair<std::string, RouteHandle>>& parts);

// The job or study a route's first path parameter ("/v1/jobs/{id}") names, or nullopt
// after the answer: 404 for an unknown id, and for another's when `who` is not an
// admin (exactly the same answer: no existence oracle); a store failure as send_status.
std::optional<storage::JobRecord> find_job(JobService& jobs, const Principal& who,
                                           const HttpRequest& req, HttpResponse& res);
std::optional<storage::StudyRecord> find_study(JobService& jobs, const Principal& who,
                                               const HttpRequest& req, HttpResponse& res);

// True when the request's Content-Type is JSON (is_json_content_type); else false
// after 415 "send <what> as application/json (got '<type>')<hint>".
bool check_json_body(const HttpRequest& req, HttpResponse& res, const std::string& what,
                     const std::string& hint);
// The answer to a refused submission (r.problem): the problem, with Retry-After when it
// gives one, and the store's words to the log; false, with nothing sent, when it was
// taken.
bool send_refusal(const Submission& r, HttpResponse& res);
// The headers of a 201 for a stored submission: where it is, and Idempotent-Replayed
// when an earlier request with the same Idempotency-Key stored it.
void set_created(HttpResponse& res, const std::string& location, bool replayed);

// The links of a page of a list: self, and next when there are older entries;
// `href_base` is the list's address with its query but no cursor.
nlohmann::json page_links(const std::string& href_base, int64_t before_id, int64_t next_before_id);

}  // namespace icedem::server
