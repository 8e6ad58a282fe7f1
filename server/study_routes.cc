#include "server/study_routes.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "api/study_json.h"
#include "api/study_results.h"
#include "server/clock.h"
#include "server/route_util.h"

namespace icedem::server {

namespace {

using nlohmann::json;

std::string study_href(int64_t id) {
  return "/v1/studies/" + std::to_string(id);
}

// A study's state from its jobs' (the job statuses): finished when every job is,
// then successful only if all are, failed if any failed, else dismissed; running once
// any job has started; accepted before.
std::string study_status(const std::map<std::string, int64_t>& counts, int64_t total) {
  const auto n = [&](const char* s) {
    const auto it = counts.find(s);
    return it == counts.end() ? int64_t{0} : it->second;
  };
  const int64_t finished = n(storage::kSuccessful) + n(storage::kFailed) + n(storage::kDismissed);
  if (finished == total) {
    if (n(storage::kSuccessful) == total) return storage::kSuccessful;
    return n(storage::kFailed) > 0 ? storage::kFailed : storage::kDismissed;
  }
  return n(storage::kAccepted) == total ? storage::kAccepted : storage::kRunning;
}

json study_json(const storage::StudyRecord& st, const std::vector<storage::StudyJobRow>& rows,
                int workers, double now_s, bool with_definition) {
  std::map<std::string, int64_t> counts = {{storage::kAccepted, 0},
                                           {storage::kRunning, 0},
                                           {storage::kSuccessful, 0},
                                           {storage::kFailed, 0},
                                           {storage::kDismissed, 0}};
  double progress = 0.0, remaining = 0.0, run_s = 0.0;
  int runs = 0;
  for (const auto& r : rows) {
    ++counts[r.status];
    const bool finished = r.status != storage::kAccepted && r.status != storage::kRunning;
    progress += finished ? 1.0 : r.progress;
    if (r.status == storage::kAccepted) remaining += 1.0;
    if (r.status == storage::kRunning) remaining += 1.0 - r.progress;
    const auto t0 = iso8601_seconds(r.started), t1 = iso8601_seconds(r.finished);
    if (r.status == storage::kSuccessful && t0 && t1) {
      run_s += *t1 - *t0;
      ++runs;
    } else if (runs == 0 && r.status == storage::kRunning && t0 && r.progress > 0.05) {
      // No run finished yet: a running job's pace stands in.
      run_s += (now_s - *t0) / r.progress;
      ++runs;
    }
  }
  // Jobs purged by retention count as finished.
  const int64_t total = st.jobs;
  const auto present = static_cast<int64_t>(rows.size());
  progress += static_cast<double>(total - present);
  json eta = nullptr;
  if (remaining == 0.0) {
    eta = 0.0;
  } else if (runs > 0) {
    eta = run_s / runs * remaining / std::max(1, workers);
  }
  json tags = json::parse(st.tags_json, nullptr, false);
  json out = {{"id", std::to_string(st.id)},
              {"name", st.name.empty() ? json(nullptr) : json(st.name)},
              {"tags", tags.is_array() ? tags : json::array()},
              {"status", study_status(counts, present)},
              {"counts", counts},
              {"jobs", total},
              {"progress", total > 0 ? progress / static_cast<double>(total) : 1.0},
              {"eta_s", eta},
              {"created", st.created},
              {"owner", st.submitted_by.empty() ? json(nullptr) : json(st.submitted_by)}};
  json definition = json::parse(st.request_json, nullptr, false);
  if (with_definition && !definition.is_discarded()) out["definition"] = definition;
  const std::string self = study_href(st.id);
  json links = json::array({{{"rel", "self"}, {"href", self}},
                            {{"rel", "jobs"}, {"href", "/v1/jobs?study=" + std::to_string(st.id)}},
                            {{"rel", "results"}, {"href", self + "/results"}},
                            {{"rel", "results-csv"}, {"href", self + "/results?format=csv"}}});
  if (!definition.is_discarded() && definition.contains("fields") &&
      !definition["fields"].empty()) {
    links.push_back({{"rel", "plot"},
                     {"href", self + "/plot.svg?x=" + definition["fields"][0].get<std::string>() +
                                  "&y=ice_load_n"}});
  }
  out["links"] = links;
  return out;
}

// Now on the wall clock, in the seconds of iso8601_seconds (the jobs' stamps).
double now_s() {
  static RealClock clock;
  return iso8601_seconds(iso8601(clock.now())).value_or(0.0);
}

void send_study(JobService& jobs, const storage::StudyRecord& st, HttpResponse& res, int status) {
  Result<std::vector<storage::StudyJobRow>> rows = jobs.store()->study_jobs(st.id);
  if (!rows.ok()) {
    send_status(res, rows.status());
    return;
  }
  send_json(res, study_json(st, *rows, jobs.workers(), now_s(), true), status);
}

// The results table of a study from its jobs' summaries.
Result<json> study_results(JobService& jobs, const storage::StudyRecord& st,
                           const json& definition) {
  Result<std::vector<storage::StudyJobRow>> rows = jobs.store()->study_jobs(st.id);
  if (!rows.ok()) return rows.status();
  std::vector<api::StudyJobOutcome> outcomes;
  for (const auto& r : *rows) {
    api::StudyJobOutcome o;
    o.job_id = r.job_id;
    o.point = static_cast<std::size_t>(r.point);
    o.status = r.status;
    Result<storage::JobRecord> job = jobs.store()->get(r.job_id);
    if (!job.ok()) {
      if (job.status().code() == StatusCode::kNotFound) continue;  // purged meanwhile
      return job.status();
    }
    const json scenario = json::parse(job->scenario_json, nullptr, false);
    if (!scenario.is_discarded()) {
      o.seed = scenario.value("seed", std::uint64_t{0});
      o.duration_s = scenario.value("duration_s", 0.0);
    }
    if (r.status == storage::kSuccessful) {
      Result<std::string> summary = jobs.store()->summary(r.job_id);
      if (!summary.ok() && summary.status().code() != StatusCode::kNotFound) {
        return summary.status();
      }
      if (summary.ok()) {
        json s = json::parse(*summary, nullptr, false);
        if (!s.is_discarded()) o.summary = std::move(s);
      }
    }
    outcomes.push_back(std::move(o));
  }
  return api::study_results_json(definition, outcomes);
}

// The stored study's definition and its results table, or nullopt after the answer.
std::optional<std::pair<json, json>> definition_and_results(JobService& jobs,
                                                            const storage::StudyRecord& st,
                                                            HttpResponse& res) {
  json definition = json::parse(st.request_json, nullptr, false);
  if (definition.is_discarded()) {
    send_problem(res, api::internal_error("the stored study cannot be read"));
    return std::nullopt;
  }
  Result<json> results = study_results(jobs, st, definition);
  if (!results.ok()) {
    send_status(res, results.status());
    return std::nullopt;
  }
  return std::make_pair(std::move(definition), std::move(*results));
}

bool wants_csv(const HttpRequest& req) {
  if (req.has_param("format")) return req.get_param_value("format") == "csv";
  return req.get_header_value("Accept").find("text/csv") != std::string::npos;
}

void handle_submit(JobService& jobs, const Principal& who, const HttpRequest& req,
                   HttpResponse& res) {
  if (!check_json_body(req, res, "the study", "")) return;
  const StudySubmitResult r =
      jobs.submit_study(req.body, req.get_header_value("Idempotency-Key"), who);
  if (send_refusal(r, res)) return;
  set_created(res, study_href(r.study->id), r.replayed);
  send_study(jobs, *r.study, res, 201);
}

void handle_list(JobService& jobs, const Principal& who, const HttpRequest& req,
                 HttpResponse& res) {
  storage::StudyListQuery q;
  if (!who.admin()) q.submitted_by = who.name;
  std::vector<api::FieldError> errors;
  read_page_params(req, &q.limit, &q.before_id, &errors);
  if (send_invalid_query(errors, res)) return;
  Result<storage::StudyListPage> page = jobs.store()->list_studies(q);
  if (!page.ok()) {
    send_status(res, page.status());
    return;
  }
  const double now = now_s();
  json list = json::array();
  for (const auto& st : page->studies) {
    Result<std::vector<storage::StudyJobRow>> rows = jobs.store()->study_jobs(st.id);
    if (!rows.ok()) {
      send_status(res, rows.status());
      return;
    }
    list.push_back(study_json(st, *rows, jobs.workers(), now, false));
  }
  const std::string href = "/v1/studies?limit=" + std::to_string(q.limit);
  send_json(res,
            {{"studies", list}, {"links", page_links(href, q.before_id, page->next_before_id)}});
}

void handle_get(JobService& jobs, const Principal& who, const HttpRequest& req, HttpResponse& res) {
  if (const auto st = find_study(jobs, who, req, res)) send_study(jobs, *st, res, 200);
}

void handle_dismiss(JobService& jobs, const Principal& who, const HttpRequest& req,
                    HttpResponse& res) {
  const auto st = find_study(jobs, who, req, res);
  if (!st) return;
  Result<std::vector<int64_t>> dismissed = jobs.cancel_study(st->id);
  if (!dismissed.ok()) {
    send_status(res, dismissed.status());
    return;
  }
  send_study(jobs, *st, res, 200);
}

void handle_results(JobService& jobs, const Principal& who, const HttpRequest& req,
                    HttpResponse& res) {
  const auto st = find_study(jobs, who, req, res);
  if (!st) return;
  const auto table = definition_and_results(jobs, *st, res);
  if (!table) return;
  const json& results = table->second;
  if (wants_csv(req)) {
    res.set_content(api::study_results_csv(results), "text/csv; charset=utf-8");
    return;
  }
  json body = results;
  body["study"] = std::to_string(st->id);
  send_json(res, body);
}

void handle_plot(JobService& jobs, const Principal& who, const HttpRequest& req,
                 HttpResponse& res) {
  const auto st = find_study(jobs, who, req, res);
  if (!st) return;
  std::vector<api::FieldError> errors;
  if (!req.has_param("x")) errors.push_back({"x", "is required: a field of the study"});
  const std::string y = req.has_param("y") ? req.get_param_value("y") : "ice_load_n";
  if (send_invalid_query(errors, res)) return;
  const auto table = definition_and_results(jobs, *st, res);
  if (!table) return;
  Result<std::string> svg =
      api::study_plot_svg(table->first, table->second, req.get_param_value("x"), y);
  if (!svg.ok()) {
    const std::string param = svg.status().message().rfind("x ", 0) == 0 ? "x" : "y";
    send_problem(res, api::Problem{400,
                                   "invalid-query",
                                   "Invalid query parameters",
                                   svg.status().message(),
                                   {{param, svg.status().message()}}});
    return;
  }
  res.set_content(*svg, "image/svg+xml");
}

}  // namespace

void install_study_routes(HttpService& http, JobService& jobs, const Authenticator& auth) {
  install_collection(http, jobs, auth, "/v1/studies",
                     {handle_submit, handle_list, handle_get, handle_dismiss},
                     {{"/results", handle_results}, {R"(/plot\.svg)", handle_plot}});
}

}  // namespace icedem::server
