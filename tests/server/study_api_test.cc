// The study API against a real server on a loopback port: a sweep submitted as one
// request runs as ordinary jobs and gives its results table, CSV and plot; errors at
// the axis value; dismissal; idempotency; whole-study admission.
#include <gtest/gtest.h>
#include <httplib.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "support/api_server.h"

namespace icedem::server {
namespace {

using nlohmann::json;

// A short run in a field large enough for 50 m floes at every seed used here (in the
// 200 m field of kSmallJob some seeds cannot reach the floe size).
const char* const kStudyBase =
    R"({"type": "moored", "duration_s": 30, "output": {"interval_s": 1.0, "frames": 2},
        "ice": {"field_length_m": 400, "field_width_m": 400}})";

// Two concentrations x two seeds.
std::string small_study(const std::string& extra = "") {
  return R"({"name": "c sweep", "tags": ["demo", "c"],
             "base": )" +
         std::string(kStudyBase) + R"(,
             "axes": [{"path": "/ice/concentration", "values": [0.3, 0.6]}],
             "seeds": 2, "exposure_s": 3600)" +
         extra + "}";
}

httplib::Result post_study(httplib::Client& c, const std::string& body,
                           const std::string& key = "") {
  return post_json(c, "/v1/studies", body, key);
}

json wait_for_study(httplib::Client& c, const std::string& id, const std::set<std::string>& states,
                    double timeout_s = 120.0) {
  return wait_for_status(c, "/v1/studies/" + id, states, timeout_s, std::chrono::milliseconds(50));
}

TEST(StudyApi, ASweepRunsAsJobsAndGivesItsResultsTable) {
  ApiServer server;
  auto c = server.client();
  auto r = post_study(c, small_study());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const json st = json::parse(r->body);
  const std::string id = st["id"];
  EXPECT_EQ(r->get_header_value("Location"), "/v1/studies/" + id);
  EXPECT_EQ(st["jobs"], 4);
  EXPECT_EQ(st["name"], "c sweep");
  EXPECT_EQ(st["definition"]["fields"], json({"/ice/concentration"}));

  const json done = wait_for_study(c, id, {"successful", "failed"});
  ASSERT_EQ(done["status"], "successful") << done.dump();
  EXPECT_EQ(done["counts"]["successful"], 4);
  EXPECT_EQ(done["progress"], 1.0);
  EXPECT_EQ(done["eta_s"], 0.0);

  // Its jobs are ordinary jobs that say what they are.
  auto list = c.Get(("/v1/jobs?study=" + id).c_str());
  ASSERT_TRUE(list && list->status == 200);
  const json jobs = json::parse(list->body)["jobs"];
  ASSERT_EQ(jobs.size(), 4u);
  std::set<double> concentrations;
  for (const json& j : jobs) {
    EXPECT_EQ(j["study"], id);
    EXPECT_EQ(j["name"], "c sweep");
    EXPECT_EQ(j["tags"], json({"demo", "c"}));
    auto full = c.Get(("/v1/jobs/" + j["id"].get<std::string>()).c_str());
    ASSERT_TRUE(full && full->status == 200);
    concentrations.insert(
        json::parse(full->body)["scenario"]["ice"]["concentration"].get<double>());
  }
  EXPECT_EQ(concentrations, (std::set<double>{0.3, 0.6}));
  auto tagged = c.Get("/v1/jobs?tag=demo");
  ASSERT_TRUE(tagged && tagged->status == 200);
  EXPECT_EQ(json::parse(tagged->body)["jobs"].size(), 4u);
  EXPECT_EQ(json::parse(c.Get("/v1/jobs?tag=other")->body)["jobs"].size(), 0u);

  // The results: each point's maxima are its jobs' summary maxima.
  auto res = c.Get(("/v1/studies/" + id + "/results").c_str());
  ASSERT_TRUE(res && res->status == 200) << (res ? res->body : "");
  const json results = json::parse(res->body);
  ASSERT_EQ(results["rows"].size(), 2u);
  for (const json& row : results["rows"]) {
    ASSERT_EQ(row["jobs"].size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      auto summary = c.Get(("/v1/jobs/" + row["jobs"][k].get<std::string>() + "/summary").c_str());
      ASSERT_TRUE(summary && summary->status == 200);
      const json s = json::parse(summary->body);
      EXPECT_EQ(row["maxima"]["ice_load_n"][k], s["ice_load"]["max_n"]);
      EXPECT_EQ(row["maxima"]["offset_m"][k], s["offset"]["max_m"]);
    }
    const json& stats = row["stats"]["mooring_load_n"];
    EXPECT_EQ(stats["count"], 2);
    EXPECT_LE(stats["min"].get<double>(), stats["mean"].get<double>());
    EXPECT_DOUBLE_EQ(row["exposure_over_run"].get<double>(), 3600.0 / 30.0);
  }
  auto csv = c.Get(("/v1/studies/" + id + "/results?format=csv").c_str());
  ASSERT_TRUE(csv && csv->status == 200);
  EXPECT_EQ(csv->get_header_value("Content-Type"), "text/csv; charset=utf-8");
  std::istringstream lines(csv->body);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) ++n;
  EXPECT_EQ(n, 3);
  auto plot = c.Get(("/v1/studies/" + id + "/plot.svg?x=/ice/concentration&y=ice_load_n").c_str());
  ASSERT_TRUE(plot && plot->status == 200);
  EXPECT_EQ(plot->get_header_value("Content-Type"), "image/svg+xml");
  EXPECT_NE(plot->body.find("ice concentration"), std::string::npos);
  expect_problem(c.Get(("/v1/studies/" + id + "/plot.svg").c_str()), 400, "invalid-query");
  expect_problem(c.Get(("/v1/studies/" + id + "/plot.svg?x=/ice/thickness_m").c_str()), 400,
                 "invalid-query");

  auto all = c.Get("/v1/studies");
  ASSERT_TRUE(all && all->status == 200);
  EXPECT_EQ(json::parse(all->body)["studies"].size(), 1u);
}

TEST(StudyApi, BadStudiesAreRefusedWithThePathOfTheValue) {
  ApiServer server;
  auto c = server.client();
  auto r = post_study(c, R"({"base": {"type": "moored"},
      "axes": [{"path": "/ice/concentration", "values": [0.3, 1.5]},
               {"path": "/ice/colour", "values": [1]}]})");
  expect_problem(r, 422, "invalid-study");
  const json p = json::parse(r->body);
  std::set<std::string> paths;
  for (const json& e : p["errors"]) paths.insert(e["path"].get<std::string>());
  EXPECT_TRUE(paths.count("/axes/0/values/1")) << r->body;
  EXPECT_TRUE(paths.count("/axes/1/path")) << r->body;
  expect_problem(c.Post("/v1/studies", "{", "application/json"), 400, "malformed-json");
  expect_problem(c.Post("/v1/studies", "{}", "text/plain"), 415, "unsupported-media-type");
  expect_problem(c.Get("/v1/studies/99"), 404, "not-found");
  expect_problem(c.Get("/v1/studies/x/results"), 404, "not-found");
  expect_problem(c.Get("/v1/jobs?study=x"), 400, "invalid-query");
  // A job over the cost limits refuses the study, naming its point.
  auto costly = post_study(c, R"({"base": {"type": "moored", "output": {"interval_s": 1e-6}},
      "axes": [{"path": "/ice/concentration", "values": [0.3]}]})");
  expect_problem(costly, 422, "too-costly");
  EXPECT_NE(costly->body.find("point 0"), std::string::npos) << costly->body;
  EXPECT_EQ(json::parse(c.Get("/v1/jobs")->body)["jobs"].size(), 0u);
}

TEST(StudyApi, DismissingAStudyStopsItsUnfinishedJobs) {
  ApiServer server;
  auto c = server.client();
  auto r = post_study(c, R"({"base": )" + std::string(kLongJob) + R"(, "seeds": 3})");
  ASSERT_TRUE(r && r->status == 201) << (r ? r->body : "");
  const std::string id = json::parse(r->body)["id"];
  wait_for_study(c, id, {"running"});
  auto d = c.Delete(("/v1/studies/" + id).c_str());
  ASSERT_TRUE(d && d->status == 200) << (d ? d->body : "");
  const json st = json::parse(d->body);
  EXPECT_EQ(st["status"], "dismissed");
  EXPECT_EQ(st["counts"]["dismissed"], 3);
  // The running runs stop (their workers take new work again).
  auto small = post_job(c, kSmallJob);
  ASSERT_TRUE(small && small->status == 201);
  const json done = wait_for(c, json::parse(small->body)["id"], {"successful"}, 60.0);
  EXPECT_EQ(done["status"], "successful");
}

TEST(StudyApi, IdempotencyAndWholeStudyAdmission) {
  JobServiceOptions options;
  options.max_queue = 3;
  options.workers = 1;
  ApiServer server(options);
  auto c = server.client();
  // Four jobs cannot enter a queue of three: refused whole, nothing stored.
  auto full = post_study(c, small_study());
  expect_problem(full, 503, "queue-full");
  EXPECT_FALSE(full->get_header_value("Retry-After").empty());
  EXPECT_EQ(json::parse(c.Get("/v1/jobs")->body)["jobs"].size(), 0u);
  EXPECT_EQ(json::parse(c.Get("/v1/studies")->body)["studies"].size(), 0u);

  const std::string two = R"({"base": )" + std::string(kStudyBase) + R"(, "seeds": 2})";
  auto first = post_study(c, two, "key-1");
  ASSERT_TRUE(first && first->status == 201) << (first ? first->body : "");
  auto again = post_study(c, two, "key-1");
  ASSERT_TRUE(again && again->status == 201);
  EXPECT_EQ(again->get_header_value("Idempotent-Replayed"), "true");
  EXPECT_EQ(json::parse(again->body)["id"], json::parse(first->body)["id"]);
  expect_problem(
      post_study(c, R"({"base": )" + std::string(kSmallJob) + R"(, "seeds": 1})", "key-1"), 422,
      "idempotency-key-reused");
  EXPECT_EQ(json::parse(c.Get("/v1/studies")->body)["studies"].size(), 1u);
}

TEST(StudyApi, OneRunsBlockMaximaAndTheirStatistics) {
  ApiServer server;
  auto c = server.client();
  auto r = post_job(c, R"({"type": "moored", "duration_s": 120, "output": {"interval_s": 1.0},
                          "ice": {"field_length_m": 400, "field_width_m": 400}})");
  ASSERT_TRUE(r && r->status == 201) << (r ? r->body : "");
  const std::string id = json::parse(r->body)["id"];
  ASSERT_EQ(wait_for(c, id, {"successful", "failed"})["status"], "successful");
  auto e = c.Get(("/v1/jobs/" + id + "/extremes?channel=mooring_global_n&block_s=20").c_str());
  ASSERT_TRUE(e && e->status == 200) << (e ? e->body : "");
  const json x = json::parse(e->body);
  // t = 0..120 s at 1 s: blocks [0, 20), ..., [100, 120); the sample at 120 s starts a
  // seventh block that is not whole.
  ASSERT_EQ(x["blocks"], 6);
  const json series = json::parse(
      c.Get(("/v1/jobs/" + id + "/series?channels=t_s,mooring_global_n").c_str())->body);
  const auto& t = series["data"]["t_s"];
  const auto& v = series["data"]["mooring_global_n"];
  for (int k = 0; k < 6; ++k) {
    double best = -1e300;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double ti = t[i].get<double>();
      if (ti >= 20.0 * k && ti < 20.0 * (k + 1)) best = std::max(best, v[i].get<double>());
    }
    EXPECT_EQ(x["maxima"][k].get<double>(), best) << k;
  }
  EXPECT_EQ(x["stats"]["count"], 6);
  EXPECT_DOUBLE_EQ(x["exposure_over_block"].get<double>(), 10800.0 / 20.0);
  EXPECT_TRUE(x["stats"]["return_level"].is_number());
  expect_problem(c.Get(("/v1/jobs/" + id + "/extremes").c_str()), 400, "invalid-query");
  expect_problem(c.Get(("/v1/jobs/" + id + "/extremes?block_s=20&channel=nope").c_str()), 400,
                 "invalid-query");
  expect_problem(c.Get(("/v1/jobs/" + id + "/extremes?block_s=500").c_str()), 400, "invalid-query");
}

}  // namespace
}  // namespace icedem::server
