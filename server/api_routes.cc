#include "server/api_routes.h"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "api/field_paths.h"
#include "api/presets.h"
#include "api/result_json.h"
#include "api/scenario_json.h"
#include "api/series_text.h"
#include "api/study_json.h"
#include "api/study_results.h"
#include "icedem/version.h"
#include "server/route_util.h"
#include "server/study_routes.h"
#include "server/web_page.h"

namespace icedem::server {

namespace {

using nlohmann::json;

std::string job_href(int64_t id) {
  return "/v1/jobs/" + std::to_string(id);
}

json job_json(const storage::JobRecord& j, bool with_scenario) {
  auto stamp = [](const std::string& s) { return s.empty() ? json(nullptr) : json(s); };
  json out = {{"id", std::to_string(j.id)},
              {"status", j.status},
              {"progress", j.progress},
              {"created", stamp(j.created)},
              {"started", stamp(j.started)},
              {"finished", stamp(j.finished)},
              {"message", j.message},
              {"attempts", j.attempts},
              {"owner", j.submitted_by.empty() ? json(nullptr) : json(j.submitted_by)},
              {"name", j.name.empty() ? json(nullptr) : json(j.name)},
              {"study", j.study_id > 0 ? json(std::to_string(j.study_id)) : json(nullptr)}};
  const json tags = json::parse(j.tags_json, nullptr, false);
  out["tags"] = tags.is_array() ? tags : json::array();
  // The job's point in its study, by the study's own index (GET /v1/studies/{id}).
  if (j.study_id > 0) out["study_point"] = j.study_point;
  if (with_scenario) {
    json scenario = json::parse(j.scenario_json, nullptr, false);
    out["scenario"] = scenario.is_discarded() ? json(nullptr) : scenario;
  }
  if (!j.problem_json.empty()) {
    json problem = json::parse(j.problem_json, nullptr, false);
    if (!problem.is_discarded()) out["problem"] = problem;
  }
  const std::string self = job_href(j.id);
  json links = json::array({{{"rel", "self"}, {"href", self}}});
  if (j.status == storage::kSuccessful) {
    links.push_back({{"rel", "summary"}, {"href", self + "/summary"}});
    links.push_back({{"rel", "series"}, {"href", self + "/series"}});
    links.push_back({{"rel", "series-csv"}, {"href", self + "/series?format=csv"}});
    links.push_back({{"rel", "frame"}, {"href", self + "/frames/0.svg"}});
  }
  out["links"] = links;
  return out;
}

// The problem for a result asked of a job that has none.
api::Problem no_result(const storage::JobRecord& j) {
  if (j.status == storage::kAccepted || j.status == storage::kRunning) {
    return api::Problem{404,
                        "result-not-ready",
                        "Result not ready",
                        "job " + std::to_string(j.id) + " is " + j.status + " (progress " +
                            std::to_string(static_cast<int>(j.progress * 100)) + "%)",
                        {}};
  }
  return api::Problem{404,
                      "no-result",
                      "No result",
                      "job " + std::to_string(j.id) + " is " + j.status + " and has no result",
                      {}};
}

// Bytes of a frame read from the store per slice, and so held per request: the first
// slice (a frame smaller than it goes out whole), then each slice twice the last, up to
// the largest. Growing, because a store may find a slice's start by walking the value
// from its beginning (SQLite's overflow pages): with fixed slices a frame's cost would
// grow with the square of its size (a 200 MB frame: 1.5 MB/s at 256 KiB slices).
constexpr int64_t kFrameSliceBytes = int64_t{256} * 1024;
constexpr int64_t kMaxFrameSliceBytes = int64_t{8} * 1024 * 1024;

// find_job, and then a job that has results: otherwise nullopt after the answer
// (404 result-not-ready or no-result).

std::optional<storage::JobRecord> find_successful_job(JobService& jobs, const Principal& who,
                                                      const HttpRequest& req, HttpResponse& res) {
  auto job = find_job(jobs, who, req, res);
  if (job && job->status != storage::kSuccessful) {
    send_problem(res, no_result(*job));
    return std::nullopt;
  }
  return job;
}

std::optional<double> parse_double(const std::string& s) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v)) return std::nullopt;
    return v;
  } catch (...) {
    return std::nullopt;
  }
}

void handle_submit(JobService& jobs, const Principal& who, const HttpRequest& req,
                   HttpResponse& res) {
  if (!check_json_body(req, res, "the scenario",
                       "; with curl use -H 'Content-Type: application/json'")) {
    return;
  }
  const SubmitResult r = jobs.submit(req.body, req.get_header_value("Idempotency-Key"), who);
  if (send_refusal(r, res)) return;
  set_created(res, job_href(r.job->id), r.replayed);
  send_json(res, job_json(*r.job, true), 201);
}

void handle_list(JobService& jobs, const Principal& who, const HttpRequest& req,
                 HttpResponse& res) {
  storage::ListQuery q;
  std::vector<api::FieldError> errors;
  // A user lists its own jobs; an admin everyone's, or one owner's with ?owner=.
  if (!who.admin()) q.submitted_by = who.name;
  if (req.has_param("owner")) {
    const std::string owner = req.get_param_value("owner");
    if (!owner.empty() && !is_valid_token_name(owner)) {
      errors.push_back({"owner", "must be a token name (A-Z a-z 0-9 . _ - @, at most 64)"});
    } else if (!who.admin() && owner != who.name) {
      send_problem(res, api::forbidden("only an admin token may list another owner's jobs"));
      return;
    } else {
      q.submitted_by = owner;
    }
  }
  if (req.has_param("status")) {
    q.status = req.get_param_value("status");
    static const std::set<std::string> kStatuses = {"accepted", "running", "successful", "failed",
                                                    "dismissed"};
    if (!kStatuses.count(q.status)) {
      errors.push_back(
          {"status", "must be one of accepted, running, successful, failed, dismissed"});
    }
  }
  read_page_params(req, &q.limit, &q.before_id, &errors);
  if (req.has_param("study")) {
    const auto v = parse_id(req.get_param_value("study"));
    if (!v) {
      errors.push_back({"study", "must be a study id (a positive integer)"});
    } else {
      q.study_id = *v;
    }
  }
  if (req.has_param("tag")) {
    q.tag = req.get_param_value("tag");
    if (q.tag.empty() || q.tag.size() > api::study_limits::kMaxTagBytes) {
      errors.push_back({"tag", "must be a tag of 1 to " +
                                   std::to_string(api::study_limits::kMaxTagBytes) + " bytes"});
    }
  }
  if (send_invalid_query(errors, res)) return;
  Result<storage::ListPage> page = jobs.store()->list(q);
  if (!page.ok()) {
    send_status(res, page.status());
    return;
  }
  json list = json::array();
  for (const auto& j : page->jobs) list.push_back(job_json(j, false));
  std::string href = "/v1/jobs?limit=" + std::to_string(q.limit);
  if (!q.status.empty()) href += "&status=" + q.status;
  if (req.has_param("owner") && q.submitted_by) href += "&owner=" + *q.submitted_by;
  if (q.study_id > 0) href += "&study=" + std::to_string(q.study_id);
  if (!q.tag.empty()) href += "&tag=" + percent_encode(q.tag);
  send_json(res, {{"jobs", list}, {"links", page_links(href, q.before_id, page->next_before_id)}});
}

// GET /v1/jobs/{id}/extremes?channel=&block_s=&exposure_s=: the Gumbel statistics of
// one run's block maxima (docs/studies.md, "Block maxima of one run").
void handle_extremes(JobService& jobs, const Principal& who, const HttpRequest& req,
                     HttpResponse& res) {
  const auto job = find_successful_job(jobs, who, req, res);
  if (!job) return;
  std::vector<api::FieldError> errors;
  const std::string channel =
      req.has_param("channel") ? req.get_param_value("channel") : "ice_global_n";
  double block_s = 0.0, exposure_s = api::study_limits::kDefaultExposureS;
  if (!req.has_param("block_s")) {
    errors.push_back({"block_s", "is required: the block length, s (e.g. 300)"});
  } else if (const auto v = parse_double(req.get_param_value("block_s")); !v || *v <= 0.0) {
    errors.push_back({"block_s", "must be a number > 0 (s)"});
  } else {
    block_s = *v;
  }
  if (req.has_param("exposure_s")) {
    const auto v = parse_double(req.get_param_value("exposure_s"));
    if (!v || *v <= 0.0 || *v > 1e10) {
      errors.push_back({"exposure_s", "must be a number in (0, 1e10] (s)"});
    } else {
      exposure_s = *v;
    }
  }
  if (send_invalid_query(errors, res)) return;
  Result<std::vector<storage::StoredChannel>> stored = jobs.store()->series(job->id);
  if (!stored.ok()) {
    send_status(res, stored.status());
    return;
  }
  const std::vector<double>* t = nullptr;
  const std::vector<double>* v = nullptr;
  std::string names;
  for (const auto& ch : *stored) {
    if (ch.name == "t_s") t = &ch.values;
    if (ch.name == channel) v = &ch.values;
    if (ch.name != "t_s") names += (names.empty() ? "" : ", ") + ch.name;
  }
  if (t == nullptr || v == nullptr || channel == "t_s") {
    send_problem(
        res, invalid_query({{"channel", "must be a channel of the job's series (" + names + ")"}}));
    return;
  }
  if (block_s > t->back() - t->front()) {
    send_problem(res,
                 invalid_query({{"block_s", "is longer than the run's series (" +
                                                std::to_string(t->back() - t->front()) + " s)"}}));
    return;
  }
  json body = api::block_extremes_json(*t, *v, block_s, exposure_s);
  body["job"] = std::to_string(job->id);
  body["channel"] = channel;
  send_json(res, body);
}

void handle_series(JobService& jobs, const Principal& who, const HttpRequest& req,
                   HttpResponse& res) {
  const auto job = find_successful_job(jobs, who, req, res);
  if (!job) return;
  Result<std::vector<storage::StoredChannel>> stored = jobs.store()->series(job->id);
  if (!stored.ok()) {
    send_status(res, stored.status());
    return;
  }
  auto series = std::make_shared<Series>();
  for (auto& ch : *stored) {
    series->channels.push_back(ch.name);
    series->columns.push_back(std::move(ch.values));
  }
  api::SeriesQuery q;
  std::vector<api::FieldError> errors;
  // Both spellings are accepted and combined in order: a comma list (`channels=a,b`) and
  // the repeated parameter (`channels=a&channels=b`) that generated clients send for an
  // array; keeping only the first occurrence silently dropped the rest.
  for (const auto& [key, value] : req.params) {
    if (key != "channels") continue;
    std::stringstream list(value);
    for (std::string name; std::getline(list, name, ',');) {
      if (!name.empty()) q.channels.push_back(name);
    }
  }
  auto number_param = [&](const char* name, double* out) {
    if (!req.has_param(name)) return;
    const auto v = parse_double(req.get_param_value(name));
    if (!v) {
      errors.push_back({name, "must be a number"});
    } else {
      *out = *v;
    }
  };
  number_param("from_s", &q.from_s);
  number_param("to_s", &q.to_s);
  if (req.has_param("every")) {
    const auto v = parse_id(req.get_param_value("every"));
    if (!v || *v > 1000000) {
      errors.push_back({"every", "must be an integer >= 1"});
    } else {
      q.every = static_cast<int>(*v);
    }
  }
  std::string format = req.has_param("format") ? req.get_param_value("format") : "";
  if (format.empty()) {
    format = req.get_header_value("Accept").find("text/csv") != std::string::npos ? "csv" : "json";
  }
  if (format != "csv" && format != "json") errors.push_back({"format", "must be csv or json"});
  Result<std::vector<int>> channels = api::select_channels(*series, q);
  if (!channels.ok()) errors.push_back({"channels", channels.status().message()});
  std::string parameter;
  Result<std::vector<size_t>> rows = api::select_rows(*series, q, &parameter);
  if (!rows.ok()) errors.push_back({parameter, rows.status().message()});
  if (send_invalid_query(errors, res)) return;
  // Written a piece at a time: a series that fits one piece goes out whole (with
  // Content-Length and a tag hashing its bytes, as always); a longer one is streamed
  // (chunked), tagged by what names it, since its bytes are not all made yet: the job's
  // result never changes, so the job, its finish time, the format and the selection.
  const bool csv = format == "csv";
  std::string tag_text = "series\n" + std::to_string(job->id);
  tag_text += "\n" + job->finished + "\n" + format + "\n";
  for (int c : *channels) tag_text += std::to_string(c) + ",";
  // The rows are a stride over a window, so its size, ends and stride name them (not
  // every index: that string would grow with the series the streaming keeps out of
  // memory).
  tag_text += "\n" + std::to_string(rows->size());
  if (!rows->empty()) {
    tag_text += "," + std::to_string(rows->front()) + "," + std::to_string(rows->back()) + "," +
                std::to_string(q.every);
  }
  auto text =
      std::make_shared<api::SeriesText>(*series, std::move(*channels), std::move(*rows),
                                        csv ? api::SeriesFormat::kCsv : api::SeriesFormat::kJson);
  std::string first;
  const char* type = csv ? "text/csv" : "application/json";
  if (!text->next(&first)) {
    res.set_content(std::move(first), type);
    res.set_header("ETag", body_etag(res.body));  // results never change: 304 on a match
    return;
  }
  res.set_header("Content-Type", type);
  res.set_header("ETag", body_etag(tag_text));
  // The text reads the series: the source holds both.
  res.body_source = [series, text,
                     pending = std::move(first)](std::string* chunk) mutable -> Result<bool> {
    if (!pending.empty()) {
      *chunk = std::move(pending);
      pending.clear();
      return true;
    }
    return text->next(chunk);
  };
}

void handle_get(JobService& jobs, const Principal& who, const HttpRequest& req, HttpResponse& res) {
  if (const auto job = find_job(jobs, who, req, res)) send_json(res, job_json(*job, true));
}

void handle_dismiss(JobService& jobs, const Principal& who, const HttpRequest& req,
                    HttpResponse& res) {
  const auto job = find_job(jobs, who, req, res);
  if (!job) return;
  if (job->status != storage::kAccepted && job->status != storage::kRunning) {
    send_problem(res, api::Problem{409,
                                   "job-finished",
                                   "Job already finished",
                                   "job " + std::to_string(job->id) + " is " + job->status +
                                       "; only accepted or running jobs can be dismissed",
                                   {}});
    return;
  }
  Result<storage::JobRecord> dismissed = jobs.cancel(job->id);
  if (!dismissed.ok()) {
    send_status(res, dismissed.status());
    return;
  }
  send_json(res, job_json(*dismissed, true));
}

void handle_summary(JobService& jobs, const Principal& who, const HttpRequest& req,
                    HttpResponse& res) {
  const auto job = find_successful_job(jobs, who, req, res);
  if (!job) return;
  Result<std::string> summary = jobs.store()->summary(job->id);
  if (!summary.ok()) {
    send_status(res, summary.status());
    return;
  }
  res.set_content(*summary, "application/json");
  res.set_header("ETag", body_etag(res.body));
}

void handle_frame(JobService& jobs, const Principal& who, const HttpRequest& req,
                  HttpResponse& res) {
  const auto job = find_successful_job(jobs, who, req, res);
  if (!job) return;
  const std::string digits = req.matches[2];
  int k = -1;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), k);
  if (ec != std::errc{} || end != digits.data() + digits.size()) k = -1;
  // The first slice answers the route's errors before any byte is sent; a
  // frame larger than one slice streams the rest slice by slice.
  storage::JobStore* store = jobs.store();
  Result<std::string> first = store->frame_slice(job->id, k, 0, kFrameSliceBytes);
  // Only a frame that is not there is a 404; a store that cannot answer is
  // a 500/503 like on every other route, never "this job has 0 frames".
  if (!first.ok() && first.status().code() != StatusCode::kNotFound) {
    send_status(res, first.status());
    return;
  }
  if (!first.ok()) {
    Result<int> n = store->frame_count(job->id);
    if (!n.ok()) {
      send_status(res, n.status());
      return;
    }
    send_problem(res, api::not_found("job " + std::to_string(job->id) + " has " +
                                     std::to_string(*n) + " frames (0-based)"));
    return;
  }
  // A job's frames never change once it succeeded (its id is never reused):
  // the tag names the frame instead of hashing bytes not read yet.
  res.set_header("ETag", body_etag("frame\n" + std::to_string(job->id) + "\n" + job->finished +
                                   "\n" + std::to_string(k)));
  if (static_cast<int64_t>(first->size()) < kFrameSliceBytes) {
    res.set_content(std::move(*first), "image/svg+xml");
    return;
  }
  res.set_header("Content-Type", "image/svg+xml");
  res.body_source = [store, id = job->id, k, offset_bytes = int64_t{0},
                     slice_bytes = kFrameSliceBytes,
                     pending = std::move(*first)](std::string* chunk) mutable -> Result<bool> {
    if (!pending.empty()) {
      offset_bytes = static_cast<int64_t>(pending.size());
      *chunk = std::move(pending);
      pending.clear();
      return true;
    }
    slice_bytes = std::min(2 * slice_bytes, kMaxFrameSliceBytes);
    Result<std::string> part = store->frame_slice(id, k, offset_bytes, slice_bytes);
    if (!part.ok()) return part.status();
    offset_bytes += static_cast<int64_t>(part->size());
    *chunk = std::move(*part);
    return static_cast<int64_t>(chunk->size()) == slice_bytes;
  };
}

void handle_metrics(HttpService& http, JobService& jobs, HttpResponse& res) {
  std::ostringstream out;
  out << "# HELP icedem_jobs Jobs in the store by state.\n# TYPE icedem_jobs gauge\n";
  for (const char* s : {storage::kAccepted, storage::kRunning, storage::kSuccessful,
                        storage::kFailed, storage::kDismissed}) {
    Result<int64_t> n = jobs.store()->count(s);
    out << "icedem_jobs{state=\"" << s << "\"} " << (n.ok() ? *n : 0) << "\n";
  }
  const JobMetrics m = jobs.metrics();
  out << "# HELP icedem_job_run_seconds Wall time of finished job runs.\n"
         "# TYPE icedem_job_run_seconds histogram\n";
  for (size_t b = 0; b < m.run_seconds_bounds.size(); ++b) {
    out << "icedem_job_run_seconds_bucket{le=\"" << m.run_seconds_bounds[b] << "\"} "
        << m.run_seconds_buckets[b] << "\n";
  }
  out << "icedem_job_run_seconds_bucket{le=\"+Inf\"} " << m.run_seconds_count << "\n"
      << "icedem_job_run_seconds_sum " << m.run_seconds_sum << "\n"
      << "icedem_job_run_seconds_count " << m.run_seconds_count << "\n";
  out << "# HELP icedem_job_runs_total Job runs by outcome.\n# TYPE icedem_job_runs_total counter\n"
      << "icedem_job_runs_total{outcome=\"successful\"} " << m.completed << "\n"
      << "icedem_job_runs_total{outcome=\"failed\"} " << m.failed << "\n"
      << "icedem_job_runs_total{outcome=\"cancelled\"} " << m.cancelled << "\n";
  out << "# HELP icedem_jobs_purged_total Finished jobs deleted by retention (--retain-days).\n"
         "# TYPE icedem_jobs_purged_total counter\n"
      << "icedem_jobs_purged_total " << m.purged << "\n";
  out << "# HELP icedem_jobs_requeued_total Running jobs requeued because their lease "
         "expired (a result that could not be written, or a stalled worker).\n"
         "# TYPE icedem_jobs_requeued_total counter\n"
      << "icedem_jobs_requeued_total " << m.requeued << "\n";
  out << "# HELP icedem_http_requests_total HTTP requests by route and status code.\n"
         "# TYPE icedem_http_requests_total counter\n";
  for (const auto& [key, n] : http.request_counts()) {
    out << "icedem_http_requests_total{route=\"" << key.first << "\",code=\"" << key.second
        << "\"} " << n << "\n";
  }
  // Several servers on one store each answer for their own process here (runs,
  // requests, workers) and for the shared store (icedem_jobs): the info gauge names
  // the process, for a scrape that reaches it through a balancer.
  out << "# HELP icedem_server_info This server: its id (--server-id, or host name and pid) "
         "and version.\n# TYPE icedem_server_info gauge\n"
      << "icedem_server_info{server_id=\"" << http.server_id() << "\",version=\"" << kVersion
      << "\"} 1\n";
  out << "# HELP icedem_workers Simulation worker threads.\n# TYPE icedem_workers gauge\n"
      << "icedem_workers " << jobs.workers() << "\n";
  out << "# HELP icedem_job_threads Threads the running jobs step on (their shares of "
         "--cores).\n# TYPE icedem_job_threads gauge\n"
      << "icedem_job_threads " << jobs.job_threads() << "\n";
  res.set_content(out.str(), "text/plain; version=0.0.4");
}

}  // namespace

void install_api_routes(HttpService& http, JobService& jobs) {
  static const Authenticator kOpen;  // no tokens: everyone is the anonymous admin
  install_api_routes(http, jobs, kOpen);
}

void install_api_routes(HttpService& http, JobService& jobs, const Authenticator& auth) {
  HttpService& s = http;
  install_collection(http, jobs, auth, "/v1/jobs",
                     {handle_submit, handle_list, handle_get, handle_dismiss},
                     {{"/summary", handle_summary},
                      {"/extremes", handle_extremes},
                      {"/series", handle_series},
                      {R"(/frames/(\d+)\.svg)", handle_frame}});
  install_study_routes(http, jobs, auth);
  s.route("GET", "/v1/presets", [](const HttpRequest&, HttpResponse& res) {
    json list = json::array();
    for (const auto& p : api::preset_list()) {
      list.push_back({{"name", p.name},
                      {"type", p.type},
                      {"description", p.description},
                      {"href", "/v1/presets/" + p.name}});
    }
    send_json(res, {{"presets", list}});
  });
  s.route("GET", R"(/v1/presets/([a-z0-9_-]+))", [](const HttpRequest& req, HttpResponse& res) {
    const std::string name = req.matches[1];
    const json* doc = api::find_preset(name);
    if (doc == nullptr) {
      send_problem(res, api::not_found("no preset named " + name));
      return;
    }
    const api::ParsedScenario parsed =
        api::parse_scenario({{"type", (*doc)["type"]}, {"preset", name}});
    send_json(res, parsed.resolved);
  });
  s.route("GET", "/", [](const HttpRequest&, HttpResponse& res) {
    const std::string_view page = web_page_html();
    res.set_header("Cache-Control", "no-cache");
    res.set_header("Content-Security-Policy", web_page_csp());
    res.set_header("Referrer-Policy", "no-referrer");
    res.set_content(page.data(), page.size(), "text/html; charset=utf-8");
  });
  s.route("GET", "/v1/openapi.json", [](const HttpRequest&, HttpResponse& res) {
    res.set_content(openapi_document(), "application/json");
  });
  s.route("GET", "/metrics", [&http, &jobs, &auth](const HttpRequest& req, HttpResponse& res) {
    if (!authorize(auth, req, res, /*admin_only=*/true)) return;
    handle_metrics(http, jobs, res);
  });
}

}  // namespace icedem::server
