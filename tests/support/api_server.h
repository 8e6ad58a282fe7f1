// The job API server of the server tests (server/api_test.cc, server/study_api_test.cc): workers
// on, no tokens, on a loopback port (support/loopback_server.h); and the client helpers those tests
// share.
#pragma once

#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>

#include "support/loopback_server.h"

namespace icedem::server {

using nlohmann::json;

inline constexpr const char* kSmallJob =
    R"({"type": "moored", "duration_s": 30, "output": {"interval_s": 1.0, "frames": 2},
        "ice": {"field_length_m": 200, "field_width_m": 200}})";
// Minutes of work: stays running long enough to be seen running and cancelled.
inline constexpr const char* kLongJob = R"({"type": "moored", "duration_s": 20000})";

// Workers on (two unless told), no tokens.
class ApiServer : public test::LoopbackServer {
 public:
  explicit ApiServer(JobServiceOptions options = {}, ServiceOptions http_options = {})
      : LoopbackServer("icedem-api", {options, http_options, std::nullopt, true, 2}) {}
};

// POSTs `body` to `path`, with an Idempotency-Key when `key` is not empty.
inline httplib::Result post_json(httplib::Client& c, const std::string& path,
                                 const std::string& body, const std::string& key) {
  httplib::Headers h;
  if (!key.empty()) h.emplace("Idempotency-Key", key);
  return c.Post(path, h, body, "application/json");
}

// GETs `path` (a job or a study) every `poll` until its status is one of `states`: its
// last answer then, or after `timeout_s` a failure and the last answer seen.
inline json wait_for_status(httplib::Client& c, const std::string& path,
                            const std::set<std::string>& states, double timeout_s,
                            std::chrono::milliseconds poll) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  json doc;
  while (std::chrono::steady_clock::now() < deadline) {
    auto r = c.Get(path.c_str());
    if (r && r->status == 200) {
      doc = json::parse(r->body);
      if (states.count(doc["status"].get<std::string>())) return doc;
    }
    std::this_thread::sleep_for(poll);
  }
  ADD_FAILURE() << path << " did not reach the expected state: " << doc.dump();
  return doc;
}

inline httplib::Result post_job(httplib::Client& c, const std::string& body,
                                const std::string& key = "") {
  return post_json(c, "/v1/jobs", body, key);
}

inline json wait_for(httplib::Client& c, const std::string& id, const std::set<std::string>& states,
                     double timeout_s = 60.0) {
  return wait_for_status(c, "/v1/jobs/" + id, states, timeout_s, std::chrono::milliseconds(20));
}

// Submits kSmallJob and waits for it: its id once it succeeded, "" (and a failure)
// otherwise.
inline std::string finished_small_job(httplib::Client& c) {
  auto r = post_job(c, kSmallJob);
  if (!r || r->status != 201) {
    ADD_FAILURE() << "submitting: " << (r ? r->body : "no answer");
    return "";
  }
  const std::string id = json::parse(r->body)["id"];
  const json done = wait_for(c, id, {"successful", "failed"});
  EXPECT_EQ(done["status"], "successful") << done.dump();
  return done["status"] == "successful" ? id : "";
}

inline void expect_problem(const httplib::Result& r, int status, const std::string& type) {
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, status) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json") << r->body;
  const json p = json::parse(r->body, nullptr, false);
  ASSERT_FALSE(p.is_discarded()) << r->body;
  EXPECT_EQ(p["status"], status);
  EXPECT_EQ(p["type"], "/problems/" + type) << r->body;
  EXPECT_TRUE(p.contains("title") && p.contains("detail"));
}

}  // namespace icedem::server
