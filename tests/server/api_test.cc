// The job API against a real server on a loopback port: every endpoint on its happy
// path and its errors, idempotency, guard rails, paging, and 50 concurrent jobs.
#include <gtest/gtest.h>
#include <httplib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "server/api_routes.h"
#include "server/http_service.h"
#include "server/job_service.h"
#include "server/web_page.h"
#include "storage/sqlite_job_store.h"
#include "support/api_server.h"
#include "support/loopback_server.h"

namespace icedem::server {
namespace {

using nlohmann::json;

TEST(JobApi, SubmitRunAndReadEveryResult) {
  ApiServer server;
  auto c = server.client();
  auto r = post_job(c, kSmallJob);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const json job = json::parse(r->body);
  const std::string id = job["id"];
  EXPECT_EQ(r->get_header_value("Location"), "/v1/jobs/" + id);
  EXPECT_EQ(job["status"], "accepted");
  EXPECT_EQ(job["scenario"]["floater"]["mass_kg"], 2.8e7);  // resolved: defaults filled in

  const json done = wait_for(c, id, {"successful", "failed"});
  ASSERT_EQ(done["status"], "successful") << done.dump();
  EXPECT_EQ(done["progress"], 1.0);
  EXPECT_FALSE(done["finished"].is_null());

  auto summary = c.Get(("/v1/jobs/" + id + "/summary").c_str());
  ASSERT_TRUE(summary && summary->status == 200);
  const json s = json::parse(summary->body);
  for (const char* k : {"ice_load", "mooring_load", "offset", "mooring", "ice_field", "numerics"}) {
    EXPECT_TRUE(s.contains(k)) << k;
  }

  auto series =
      c.Get(("/v1/jobs/" + id + "/series?channels=t_s,ice_global_n&from_s=5&to_s=20").c_str());
  ASSERT_TRUE(series && series->status == 200) << (series ? series->body : "");
  const json sj = json::parse(series->body);
  EXPECT_EQ(sj["channels"], json::array({"t_s", "ice_global_n"}));
  EXPECT_EQ(sj["units"]["ice_global_n"], "N");
  ASSERT_GT(sj["samples"].get<int>(), 10);
  for (double t : sj["data"]["t_s"]) {
    EXPECT_GE(t, 5.0);
    EXPECT_LE(t, 20.0);
  }

  httplib::Headers csv_accept = {{"Accept", "text/csv"}};
  auto csv = c.Get(("/v1/jobs/" + id + "/series?every=5").c_str(), csv_accept);
  ASSERT_TRUE(csv && csv->status == 200);
  EXPECT_EQ(csv->get_header_value("Content-Type"), "text/csv");
  EXPECT_EQ(csv->body.rfind("t_s,ice_fx_n,", 0), 0u) << csv->body.substr(0, 80);
  auto csv2 = c.Get(("/v1/jobs/" + id + "/series?format=csv&every=5").c_str());
  ASSERT_TRUE(csv2);
  EXPECT_EQ(csv2->body, csv->body);

  auto frame = c.Get(("/v1/jobs/" + id + "/frames/1.svg").c_str());
  ASSERT_TRUE(frame && frame->status == 200);
  EXPECT_EQ(frame->get_header_value("Content-Type"), "image/svg+xml");
  EXPECT_EQ(frame->body.rfind("<svg", 0), 0u);
  expect_problem(c.Get(("/v1/jobs/" + id + "/frames/7.svg").c_str()), 404, "not-found");
  const auto unknown = c.Get(("/v1/jobs/" + id + "/series?channels=nope").c_str());
  expect_problem(unknown, 400, "invalid-query");
  // The detail reads as a sentence about the parameter: its name, then the rule.
  EXPECT_EQ(json::parse(unknown->body)["detail"].get<std::string>().rfind(
                "channels names an unknown channel \"nope\" (this job's channels: t_s, ", 0),
            0u)
      << unknown->body;
  expect_problem(c.Get(("/v1/jobs/" + id + "/series?every=0").c_str()), 400, "invalid-query");
  // A finished job cannot be dismissed.
  expect_problem(c.Delete(("/v1/jobs/" + id).c_str()), 409, "job-finished");
}

// Generated clients send an array parameter repeated (`channels=a&channels=b`), people
// type a comma list: both are read, combined in the order given, and the second
// occurrence counts (an unknown name in it is refused, not dropped).
TEST(JobApi, SeriesChannelsMayBeRepeatedOrCommaSeparated) {
  ApiServer server;
  auto c = server.client();
  const std::string id = finished_small_job(c);
  ASSERT_FALSE(id.empty());
  const std::string base = "/v1/jobs/" + id + "/series?";

  auto comma = c.Get((base + "channels=ice_fx_n,t_s,ice_global_n").c_str());
  ASSERT_TRUE(comma && comma->status == 200) << (comma ? comma->body : "");
  const json want = json::array({"ice_fx_n", "t_s", "ice_global_n"});
  EXPECT_EQ(json::parse(comma->body)["channels"], want);
  for (const std::string query : {"channels=ice_fx_n&channels=t_s&channels=ice_global_n",
                                  "channels=ice_fx_n,t_s&channels=ice_global_n",
                                  "channels=ice_fx_n&channels=&channels=t_s,ice_global_n"}) {
    auto got = c.Get((base + query).c_str());
    ASSERT_TRUE(got && got->status == 200) << query << ": " << (got ? got->body : "");
    EXPECT_EQ(json::parse(got->body)["channels"], want) << query;
    EXPECT_EQ(got->body, comma->body) << query;
  }
  auto csv = c.Get((base + "format=csv&channels=t_s&channels=ice_global_n").c_str());
  ASSERT_TRUE(csv && csv->status == 200);
  EXPECT_EQ(csv->body.substr(0, csv->body.find('\n')), "t_s,ice_global_n");
  expect_problem(c.Get((base + "channels=t_s&channels=nope").c_str()), 400, "invalid-query");
}

TEST(JobApi, ResultsCarryAStrongETagAnd304OnIfNoneMatch) {
  ApiServer server;
  auto c = server.client();
  const std::string id = finished_small_job(c);
  ASSERT_FALSE(id.empty());
  std::set<std::string> tags;
  for (const std::string path :
       {"/summary", "/series", "/series?channels=t_s&format=csv", "/frames/0.svg"}) {
    const std::string url = "/v1/jobs/" + id + path;
    auto first = c.Get(url.c_str());
    ASSERT_TRUE(first && first->status == 200) << url;
    const std::string etag = first->get_header_value("ETag");
    ASSERT_FALSE(etag.empty()) << url;
    EXPECT_NE(etag.rfind("W/", 0), 0u) << "a strong tag: " << etag;
    tags.insert(etag);
    auto again = c.Get(url.c_str());
    ASSERT_TRUE(again);
    EXPECT_EQ(again->get_header_value("ETag"), etag) << url;
    auto cached = c.Get(url.c_str(), {{"If-None-Match", etag}});
    ASSERT_TRUE(cached) << url;
    EXPECT_EQ(cached->status, 304) << url;
    EXPECT_TRUE(cached->body.empty()) << url;
    auto stale = c.Get(url.c_str(), {{"If-None-Match", "\"0000\""}});
    ASSERT_TRUE(stale);
    EXPECT_EQ(stale->status, 200) << url;
    EXPECT_EQ(stale->body, first->body) << url;
  }
  EXPECT_EQ(tags.size(), 4u) << "different answers share a tag";
}

TEST(JobApi, WebPageHasItsSecurityHeaders) {
  ApiServer server;
  auto c = server.client();
  auto page = c.Get("/");
  ASSERT_TRUE(page && page->status == 200);
  const std::string csp = page->get_header_value("Content-Security-Policy");
  for (const char* directive :
       {"default-src 'none'", "connect-src 'self'", "frame-ancestors 'none'", "base-uri 'none'",
        "form-action 'none'",
        // With a token the page fetches frames itself and shows them as blob: URLs.
        "img-src 'self' data: blob:"}) {
    EXPECT_NE(csp.find(directive), std::string::npos) << directive << " in " << csp;
  }
  // The one inline script is allowed by its hash, not by 'unsafe-inline'.
  const size_t script = csp.find("script-src ");
  ASSERT_NE(script, std::string::npos) << csp;
  const std::string script_src = csp.substr(script, csp.find(';', script) - script);
  EXPECT_NE(script_src.find("'sha256-"), std::string::npos) << script_src;
  EXPECT_EQ(script_src.find("unsafe"), std::string::npos) << script_src;
  // ... the hash of exactly the script the served page holds (cut out here on its own).
  const size_t open = page->body.find("<script>");
  const size_t close = page->body.find("</script>");
  ASSERT_TRUE(open != std::string::npos && close != std::string::npos);
  EXPECT_EQ(page->body.find("<script", open + 1), std::string::npos) << "a second script";
  const std::string served_script = page->body.substr(open + 8, close - open - 8);
  EXPECT_EQ(script_src, "script-src " + csp_sha256_source(served_script));
  EXPECT_EQ(page->get_header_value("Referrer-Policy"), "no-referrer");
  EXPECT_EQ(page->get_header_value("X-Content-Type-Options"), "nosniff");
}

// The published SHA-256 test vectors (FIPS 180-2 appendix B.1, and the empty message),
// their digests written in base64 as a CSP hash source wants them.
TEST(WebPage, CspHashSourceIsTheBase64OfTheSha256) {
  EXPECT_EQ(csp_sha256_source("abc"), "'sha256-ungWv48Bz+pBQUDeXa4iI7ADYaOWF3qctBD/YfIAFa0='");
  EXPECT_EQ(csp_sha256_source(""), "'sha256-47DEQpj8HBSa+/TImW+5JCeuQeRkm5NMpJWZG3hSuFU='");
}

TEST(JobApi, BadRequestsGetTheRightProblem) {
  ServiceOptions http;
  http.max_body_bytes = 64 * 1024;
  ApiServer server({}, http);
  auto c = server.client();
  expect_problem(c.Post("/v1/jobs", "{\"type\": \"moored\",", "application/json"), 400,
                 "malformed-json");
  expect_problem(c.Post("/v1/jobs", "type=moored", "application/x-www-form-urlencoded"), 415,
                 "unsupported-media-type");
  expect_problem(c.Post("/v1/jobs", std::string(100 * 1024, ' '), "application/json"), 413,
                 "payload-too-large");
  auto invalid = post_job(c, R"({"type": "moored", "ice": {"concentration": 3, "colour": "white"},
                                  "floater": {"mass_kg": -1}})");
  expect_problem(invalid, 422, "invalid-scenario");
  const json p = json::parse(invalid->body);
  std::set<std::string> paths;
  for (const auto& e : p["errors"]) paths.insert(e["path"].get<std::string>());
  EXPECT_EQ(paths,
            (std::set<std::string>{"/ice/concentration", "/ice/colour", "/floater/mass_kg"}));
  expect_problem(c.Get("/v1/jobs/999"), 404, "not-found");
  expect_problem(c.Get("/v1/jobs/abc"), 404, "not-found");
  expect_problem(c.Get("/v1/jobs/999/summary"), 404, "not-found");
  expect_problem(c.Delete("/v1/jobs/999"), 404, "not-found");
  expect_problem(c.Get("/v1/jobs?limit=0"), 400, "invalid-query");
  expect_problem(c.Get("/v1/jobs?status=finished"), 400, "invalid-query");
  expect_problem(c.Get("/v1/jobs?cursor=zzz"), 400, "invalid-query");
}

TEST(JobApi, SummaryIsNotReadyUntilDoneAndCancelDismisses) {
  JobServiceOptions options;
  options.workers = 1;
  ApiServer server(options);
  auto c = server.client();
  auto r = post_job(c, kLongJob);
  ASSERT_TRUE(r && r->status == 201) << (r ? r->body : "");
  const std::string id = json::parse(r->body)["id"];
  expect_problem(c.Get(("/v1/jobs/" + id + "/summary").c_str()), 404, "result-not-ready");
  expect_problem(c.Get(("/v1/jobs/" + id + "/series").c_str()), 404, "result-not-ready");
  const json running = wait_for(c, id, {"running"});
  EXPECT_EQ(running["attempts"], 1);
  const auto t0 = std::chrono::steady_clock::now();
  auto del = c.Delete(("/v1/jobs/" + id).c_str());
  ASSERT_TRUE(del && del->status == 200) << (del ? del->body : "");
  EXPECT_EQ(json::parse(del->body)["status"], "dismissed");
  // The worker notices promptly and takes the next job.
  auto next = post_job(c, kSmallJob);
  ASSERT_TRUE(next && next->status == 201);
  const json done = wait_for(c, json::parse(next->body)["id"], {"successful"}, 30.0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  EXPECT_EQ(json::parse(c.Get(("/v1/jobs/" + id).c_str())->body)["status"], "dismissed");
  expect_problem(c.Get(("/v1/jobs/" + id + "/summary").c_str()), 404, "no-result");
}

TEST(JobApi, IdempotencyKeyReplaysOrConflicts) {
  ApiServer server;
  auto c = server.client();
  auto first = post_job(c, kSmallJob, "key-1");
  ASSERT_TRUE(first && first->status == 201);
  // The same request in another layout is the same request.
  const std::string reformatted = json::parse(kSmallJob).dump(4);
  auto again = post_job(c, reformatted, "key-1");
  ASSERT_TRUE(again && again->status == 201);
  EXPECT_EQ(again->get_header_value("Idempotent-Replayed"), "true");
  EXPECT_EQ(json::parse(again->body)["id"], json::parse(first->body)["id"]);
  auto other = post_job(c, R"({"type": "moored", "duration_s": 31})", "key-1");
  expect_problem(other, 422, "idempotency-key-reused");
  auto fresh = post_job(c, kSmallJob, "key-2");
  ASSERT_TRUE(fresh && fresh->status == 201);
  EXPECT_NE(json::parse(fresh->body)["id"], json::parse(first->body)["id"]);
}

TEST(JobApi, CostCeilingAndQueueBoundAreEnforced) {
  JobServiceOptions options;
  options.workers = 1;
  options.max_cost = 1e8;  // the 100,000 s job is ~7e8 floe-steps, the 2000 s one ~1.5e7
  options.max_queue = 2;
  ApiServer server(options);
  auto c = server.client();
  auto costly = post_job(c, R"({"type": "moored", "duration_s": 100000})");
  expect_problem(costly, 422, "too-costly");
  EXPECT_NE(json::parse(costly->body)["detail"].get<std::string>().find("floe-steps"),
            std::string::npos);
  // One long job runs; two wait; the next is refused with Retry-After.
  const std::string medium = R"({"type": "moored", "duration_s": 2000})";
  auto a = post_job(c, medium);
  ASSERT_TRUE(a && a->status == 201) << (a ? a->body : "");
  wait_for(c, json::parse(a->body)["id"], {"running"});
  ASSERT_EQ(post_job(c, medium)->status, 201);
  ASSERT_EQ(post_job(c, medium)->status, 201);
  auto full = post_job(c, medium);
  expect_problem(full, 503, "queue-full");
  EXPECT_FALSE(full->get_header_value("Retry-After").empty());
}

TEST(JobApi, ListingPagesNewestFirstWithStatusFilter) {
  JobServiceOptions options;
  options.workers = 1;
  ApiServer server(options);
  auto c = server.client();
  std::vector<std::string> ids;
  for (int k = 0; k < 7; ++k) {
    auto r = post_job(c, kSmallJob, "list-" + std::to_string(k));
    ASSERT_TRUE(r && r->status == 201);
    ids.push_back(json::parse(r->body)["id"]);
  }
  for (const auto& id : ids) wait_for(c, id, {"successful"});
  std::vector<std::string> seen;
  std::string next = "/v1/jobs?limit=3&status=successful";
  int pages = 0;
  while (!next.empty() && pages++ < 10) {
    auto r = c.Get(next.c_str());
    ASSERT_TRUE(r && r->status == 200) << next;
    const json page = json::parse(r->body);
    for (const auto& j : page["jobs"]) {
      EXPECT_EQ(j["status"], "successful");
      EXPECT_FALSE(j.contains("scenario"));  // listings stay small
      seen.push_back(j["id"]);
    }
    next.clear();
    bool has_self = false;
    for (const auto& l : page["links"]) {
      if (l["rel"] == "next") next = l["href"];
      has_self |= l["rel"] == "self";
    }
    EXPECT_TRUE(has_self);
  }
  EXPECT_EQ(pages, 3);
  const std::vector<std::string> expected(ids.rbegin(), ids.rend());
  EXPECT_EQ(seen, expected);
}

TEST(JobApi, FiftyConcurrentJobsFromEightClientsEachRunOnce) {
  JobServiceOptions options;
  options.workers = 2;
  ApiServer server(options);
  std::mutex mutex;
  std::vector<std::string> ids;
  std::vector<std::thread> clients;
  std::atomic<int> failures{0};
  for (int t = 0; t < 8; ++t) {
    clients.emplace_back([&, t] {
      auto c = server.client();
      for (int k = t; k < 50; k += 8) {
        const std::string body =
            R"({"type": "moored", "duration_s": 10, "seed": )" + std::to_string(k + 1) +
            R"(, "output": {"frames": 1}, "ice": {"field_length_m": 300, "field_width_m": 300}})";
        auto r = post_job(c, body);
        if (!r || r->status != 201) {
          ++failures;
          continue;
        }
        std::lock_guard<std::mutex> lock(mutex);
        ids.push_back(json::parse(r->body)["id"]);
      }
    });
  }
  for (auto& t : clients) t.join();
  ASSERT_EQ(failures.load(), 0);
  ASSERT_EQ(ids.size(), 50u);
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), 50u);
  auto c = server.client();
  for (const auto& id : ids) {
    const json j = wait_for(c, id, {"successful", "failed"}, 120.0);
    EXPECT_EQ(j["status"], "successful") << j.dump();
    EXPECT_EQ(j["attempts"], 1) << "job " << id << " ran more than once";
  }
  // The counters move just after the store's commit that made the job successful, so
  // a reader can see the last job done a moment before it is counted.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (server.jobs().metrics().completed < 50 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(server.jobs().metrics().completed, 50);
}

TEST(JobApi, WrongMethodsOnJobPathsAre405WithTheirAllowList) {
  ApiServer server;
  auto c = server.client();
  const auto expect_405 = [](const httplib::Result& r, const std::string& allow) {
    expect_problem(r, 405, "method-not-allowed");
    if (r) {
      EXPECT_EQ(r->get_header_value("Allow"), allow);
    }
  };
  expect_405(c.Delete("/v1/jobs"), "POST, GET, HEAD, OPTIONS");
  expect_405(c.Put("/v1/jobs", kSmallJob, "application/json"), "POST, GET, HEAD, OPTIONS");
  expect_405(c.Patch("/v1/jobs/1", "{}", "application/json"), "GET, HEAD, DELETE, OPTIONS");
  expect_405(c.Post("/v1/jobs/1/summary", "{}", "application/json"), "GET, HEAD, OPTIONS");
  expect_405(c.Delete("/v1/jobs/1/series"), "GET, HEAD, OPTIONS");
  expect_405(c.Post("/v1/presets", "{}", "application/json"), "GET, HEAD, OPTIONS");
  auto options = c.Options("/v1/jobs/7");
  ASSERT_TRUE(options);
  EXPECT_EQ(options->status, 204);
  EXPECT_EQ(options->get_header_value("Allow"), "GET, HEAD, DELETE, OPTIONS");
  // Served methods are untouched: the job does not exist, so GET and DELETE are 404s.
  expect_problem(c.Get("/v1/jobs/7"), 404, "not-found");
  expect_problem(c.Delete("/v1/jobs/7"), 404, "not-found");
}

TEST(JobApi, RetentionDeletesFinishedJobsAfterTheirTime) {
  JobServiceOptions options;
  options.retain_s = 1.0;  // sweeps every 0.05 s
  ApiServer server(options);
  auto c = server.client();
  auto r = post_job(c, kSmallJob);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const std::string id = json::parse(r->body)["id"];
  auto long_run = post_job(c, kLongJob);
  ASSERT_TRUE(long_run);
  ASSERT_EQ(long_run->status, 201) << long_run->body;
  const std::string long_id = json::parse(long_run->body)["id"];
  const json done = wait_for(c, id, {"successful", "failed"});
  ASSERT_EQ(done["status"], "successful") << done.dump();
  const auto finished = std::chrono::steady_clock::now();
  // Gone (with its results) within the retention time plus a few sweeps.
  int status = 200;
  while (status == 200 && std::chrono::steady_clock::now() - finished < std::chrono::seconds(20)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    auto g = c.Get(("/v1/jobs/" + id).c_str());
    ASSERT_TRUE(g);
    status = g->status;
  }
  // (That it is not deleted before its time is the store's cutoff, tested there.)
  EXPECT_EQ(status, 404);
  expect_problem(c.Get(("/v1/jobs/" + id + "/summary").c_str()), 404, "not-found");
  // The counter moves just after the purge's commit.
  const auto wait_purged = [&](int64_t n) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (server.jobs().metrics().purged < n && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return server.jobs().metrics().purged;
  };
  EXPECT_EQ(wait_purged(1), 1);
  // The long job runs on, untouched; cancelled, it too goes after its time.
  const json running = wait_for(c, long_id, {"running"});
  EXPECT_EQ(running["status"], "running");
  ASSERT_TRUE(c.Delete(("/v1/jobs/" + long_id).c_str()));
  status = 200;
  const auto dismissed = std::chrono::steady_clock::now();
  while (status == 200 && std::chrono::steady_clock::now() - dismissed < std::chrono::seconds(20)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    auto g = c.Get(("/v1/jobs/" + long_id).c_str());
    status = g ? g->status : -1;
  }
  EXPECT_EQ(status, 404);
  EXPECT_EQ(wait_purged(2), 2);
  auto metrics = c.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_NE(metrics->body.find("\nicedem_jobs_purged_total 2\n"), std::string::npos)
      << metrics->body;
}

TEST(JobApi, OpenApiDocumentsExactlyTheRoutesServed) {
  // Both ways: every documented operation is served, and every served route and method
  // is documented (a documented path is instantiated with "1" for each parameter).
  ServiceOptions http_options;
  std::ostringstream log;
  HttpService http(http_options, log);
  RealClock clock;
  JobService jobs(nullptr, &clock, {});
  install_api_routes(http, jobs);
  const json doc = json::parse(openapi_document());
  std::set<std::pair<std::string, std::string>> documented;  // (instantiated path, METHOD)
  for (const auto& [path, item] : doc["paths"].items()) {
    const std::string concrete = std::regex_replace(path, std::regex(R"(\{[^}]+\})"), "1");
    for (const auto& [method, operation] : item.items()) {
      static const std::set<std::string> kHttpMethods = {"get",     "put",  "post",  "delete",
                                                         "options", "head", "patch", "trace"};
      if (!kHttpMethods.count(method)) continue;  // "parameters", "summary", ...
      std::string upper = method;
      for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      documented.insert({concrete, upper});
      const std::string allowed = http.allowed_methods(concrete);
      EXPECT_NE((", " + allowed + ",").find(", " + upper + ","), std::string::npos)
          << upper << " " << path << " is documented but not served (served: " << allowed << ")";
    }
  }
  for (const auto& [pattern, methods] : http.routes()) {
    const std::regex route(pattern);
    for (const std::string& method : methods) {
      if (method == "HEAD") continue;  // implied by GET, not an OpenAPI operation
      const bool found = std::any_of(documented.begin(), documented.end(), [&](const auto& d) {
        return d.second == method && std::regex_match(d.first, route);
      });
      EXPECT_TRUE(found) << method << " " << pattern << " is served but not documented";
    }
  }
  EXPECT_GE(documented.size(), 13u);
}

TEST(JobApi, MetricsOpenApiPresetsAndHealth) {
  ServiceOptions http_options;
  http_options.server_id = "api-test-7";
  ApiServer server({}, http_options);
  auto c = server.client();
  ASSERT_EQ(c.Get("/v1/health")->status, 200);
  // Requests are counted as their answer is written: a client can see the answer a
  // moment before the count, so poll.
  httplib::Result metrics = c.Get("/metrics");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (metrics && metrics->body.find("route=\"/v1/health\",code=\"200\"") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    metrics = c.Get("/metrics");
  }
  ASSERT_TRUE(metrics && metrics->status == 200);
  for (const char* name : {"icedem_jobs{state=\"accepted\"}", "icedem_job_run_seconds_count",
                           "icedem_server_info{server_id=\"api-test-7\",version=\"",
                           "icedem_http_requests_total{route=\"/v1/health\",code=\"200\"}",
                           "\nicedem_job_threads 0\n"}) {
    EXPECT_NE(metrics->body.find(name), std::string::npos) << name;
  }
  auto openapi = c.Get("/v1/openapi.json");
  ASSERT_TRUE(openapi && openapi->status == 200);
  const json doc = json::parse(openapi->body);
  EXPECT_EQ(doc["openapi"].get<std::string>().rfind("3.", 0), 0u);
  auto presets = c.Get("/v1/presets");
  ASSERT_TRUE(presets && presets->status == 200);
  EXPECT_EQ(json::parse(presets->body)["presets"].size(), 3u);
  auto kulluk = c.Get("/v1/presets/kulluk");
  ASSERT_TRUE(kulluk && kulluk->status == 200);
  EXPECT_EQ(json::parse(kulluk->body)["floater"]["diameter_m"], 70.0);
  expect_problem(c.Get("/v1/presets/nope"), 404, "not-found");
}

}  // namespace
}  // namespace icedem::server
