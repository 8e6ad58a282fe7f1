#include "server/route_util.h"

#include <charconv>

#include "api/field_paths.h"
#include "api/problem.h"

namespace icedem::server {

using nlohmann::json;

void send_status(HttpResponse& res, const Status& status) {
  send_problem(res, api::from_status(status));
  res.log_note = api::status_text(status);
}

void send_json(HttpResponse& res, const json& body, int status) {
  res.status = status;
  res.set_content(api::dump_json(body), "application/json");
}

std::optional<int64_t> parse_id(const std::string& s) {
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || end != s.data() + s.size() || v <= 0) return std::nullopt;
  return v;
}

std::optional<Principal> authorize(const Authenticator& auth, const HttpRequest& req,
                                   HttpResponse& res, bool admin_only) {
  const Authentication a = auth.authenticate(req.get_header_value("Authorization"));
  if (!a.principal) {
    res.set_header("WWW-Authenticate", a.token_presented
                                           ? R"(Bearer realm="icedem", error="invalid_token")"
                                           : R"(Bearer realm="icedem")");
    send_problem(res, api::unauthorized(a.token_presented
                                            ? "the bearer token is not valid"
                                            : "this service needs a token: send 'Authorization: "
                                              "Bearer <token>'"));
    return std::nullopt;
  }
  if (admin_only && !a.principal->admin()) {
    send_problem(res, api::forbidden("this resource is for admin tokens only"));
    return std::nullopt;
  }
  return a.principal;
}

std::string percent_encode(const std::string& value) {
  static const char* const kHex = "0123456789ABCDEF";
  std::string out;
  for (const char ch : value) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
        c == '.' || c == '_' || c == '~') {
      out += ch;
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

void read_page_params(const HttpRequest& req, int* limit, int64_t* before_id,
                      std::vector<api::FieldError>* errors) {
  if (req.has_param("limit")) {
    const auto v = parse_id(req.get_param_value("limit"));
    if (!v || *v > 1000) {
      errors->push_back({"limit", "must be an integer in [1, 1000]"});
    } else {
      *limit = static_cast<int>(*v);
    }
  }
  if (req.has_param("cursor")) {
    const auto v = decode_cursor(req.get_param_value("cursor"));
    if (!v) {
      errors->push_back({"cursor", "is not a cursor this service gave out"});
    } else {
      *before_id = *v;
    }
  }
}

api::Problem invalid_query(const std::vector<api::FieldError>& errors) {
  return api::Problem{400, "invalid-query", "Invalid query parameters",
                      errors[0].path + " " + errors[0].message, errors};
}

bool send_invalid_query(const std::vector<api::FieldError>& errors, HttpResponse& res) {
  if (errors.empty()) return false;
  send_problem(res, invalid_query(errors));
  return true;
}

bool is_json_content_type(const std::string& ct) {
  const std::string base = ct.substr(0, ct.find(';'));
  return base == "application/json" || base == "application/problem+json" ||
         (base.size() > 5 && base.compare(base.size() - 5, 5, "+json") == 0);
}

std::string encode_cursor(int64_t before) {
  std::string out = "b";  // (not "b" + ...: GCC 12 warns falsely of an overlap there)
  out += std::to_string(before);
  return out;
}

std::optional<int64_t> decode_cursor(const std::string& c) {
  if (c.size() < 2 || c[0] != 'b') return std::nullopt;
  return parse_id(c.substr(1));
}

namespace {

// find_job and find_study: the record `get` fetches by the id in the path.
template <class Record>
std::optional<Record> find_owned(const std::string& what,
                                 Result<Record> (storage::JobStore::*get)(int64_t),
                                 JobService& jobs, const Principal& who, const HttpRequest& req,
                                 HttpResponse& res) {
  const auto id = parse_id(req.matches[1]);
  if (!id) {
    send_problem(res, api::not_found("no " + what + " " + api::excerpt(req.matches[1])));
    return std::nullopt;
  }
  Result<Record> record = (jobs.store()->*get)(*id);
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

}  // namespace

std::optional<storage::JobRecord> find_job(JobService& jobs, const Principal& who,
                                           const HttpRequest& req, HttpResponse& res) {
  return find_owned("job", &storage::JobStore::get, jobs, who, req, res);
}

std::optional<storage::StudyRecord> find_study(JobService& jobs, const Principal& who,
                                               const HttpRequest& req, HttpResponse& res) {
  return find_owned("study", &storage::JobStore::get_study, jobs, who, req, res);
}

void install_collection(HttpService& http, JobService& jobs, const Authenticator& auth,
                        const std::string& path, const CollectionRoutes& routes,
                        const std::vector<std::pair<std::string, RouteHandle>>& parts) {
  const auto route = [&](const char* method, const std::string& pattern, RouteHandle handle) {
    http.route(method, pattern, [&jobs, &auth, handle](const HttpRequest& req, HttpResponse& res) {
      if (const auto who = authorize(auth, req, res)) handle(jobs, *who, req, res);
    });
  };
  const std::string item = path + R"(/([^/]+))";
  route("POST", path, routes.submit);
  route("GET", path, routes.list);
  route("GET", item, routes.get);
  route("DELETE", item, routes.dismiss);
  for (const auto& [part, handle] : parts) route("GET", item + part, handle);
}

bool check_json_body(const HttpRequest& req, HttpResponse& res, const std::string& what,
                     const std::string& hint) {
  const std::string type = req.get_header_value("Content-Type");
  if (is_json_content_type(type)) return true;
  send_problem(res, api::unsupported_media_type("send " + what + " as application/json (got '" +
                                                api::excerpt(type) + "')" + hint));
  return false;
}

bool send_refusal(const Submission& r, HttpResponse& res) {
  if (!r.problem) return false;
  if (r.retry_after_s > 0) res.set_header("Retry-After", std::to_string(r.retry_after_s));
  send_problem(res, *r.problem);
  res.log_note = r.cause;
  return true;
}

void set_created(HttpResponse& res, const std::string& location, bool replayed) {
  res.set_header("Location", location);
  if (replayed) res.set_header("Idempotent-Replayed", "true");
}

json page_links(const std::string& href_base, int64_t before_id, int64_t next_before_id) {
  const auto href = [&](int64_t before) {
    return before > 0 ? href_base + "&cursor=" + encode_cursor(before) : href_base;
  };
  json links = json::array({{{"rel", "self"}, {"href", href(before_id)}}});
  if (next_before_id > 0) links.push_back({{"rel", "next"}, {"href", href(next_before_id)}});
  return links;
}

}  // namespace icedem::server
