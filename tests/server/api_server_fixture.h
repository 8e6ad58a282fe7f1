// A real job API server on a loopback port for the server tests (api_test.cc,
// study_api_test.cc): its own SQLite store in a temporary folder, the routes of
// install_api_routes, workers started; and the small client helpers the tests share.
#pragma once

#include <gtest/gtest.h>
#include <httplib.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "server/api_routes.h"
#include "server/http_service.h"
#include "server/job_service.h"
#include "storage/sqlite_job_store.h"

namespace icedem::server {
namespace {

using nlohmann::json;

const char* const kSmallJob =
    R"({"type": "moored", "duration_s": 30, "output": {"interval_s": 1.0, "frames": 2},
        "ice": {"field_length_m": 200, "field_width_m": 200}})";
// Minutes of work: stays running long enough to be seen running and cancelled.
const char* const kLongJob = R"({"type": "moored", "duration_s": 20000})";

class ApiServer {
 public:
  explicit ApiServer(JobServiceOptions options = {}, ServiceOptions http_options = {}) {
    dir_ = std::filesystem::temp_directory_path() /
           ("icedem-api-" + std::to_string(getpid()) + "-" + std::to_string(counter_++) + "-" +
            std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    auto store = storage::SqliteJobStore::Open((dir_ / "jobs.db").string());
    EXPECT_TRUE(store.ok()) << store.status().message();
    store_ = std::move(*store);
    if (options.workers <= 0) options.workers = 2;
    jobs_ = std::make_unique<JobService>(store_.get(), &clock_, options);
    http_options.port = 0;
    http_options.access_log = false;
    http_ = std::make_unique<HttpService>(http_options, log_);
    install_api_routes(*http_, *jobs_);
    http_->set_health_check(
        [store = store_.get()] { return store->count(storage::kAccepted).status(); });
    EXPECT_TRUE(http_->bind().ok());
    EXPECT_TRUE(jobs_->start().ok());
    thread_ = std::thread([this] { (void)http_->listen(); });
  }
  ~ApiServer() {
    http_->stop();
    thread_.join();
    jobs_->stop();
    jobs_.reset();
    store_.reset();
    std::filesystem::remove_all(dir_);
  }
  httplib::Client client() {
    httplib::Client c("127.0.0.1", http_->port());
    c.set_read_timeout(30, 0);
    return c;
  }
  JobService& jobs() { return *jobs_; }

 private:
  static inline std::atomic<int> counter_{0};
  std::filesystem::path dir_;
  RealClock clock_;
  std::ostringstream log_;
  std::unique_ptr<storage::SqliteJobStore> store_;
  std::unique_ptr<JobService> jobs_;
  std::unique_ptr<HttpService> http_;
  std::thread thread_;
};

httplib::Result post_job(httplib::Client& c, const std::string& body, const std::string& key = "") {
  httplib::Headers h;
  if (!key.empty()) h.emplace("Idempotency-Key", key);
  return c.Post("/v1/jobs", h, body, "application/json");
}

json wait_for(httplib::Client& c, const std::string& id, const std::set<std::string>& states,
              double timeout_s = 60.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  json job;
  while (std::chrono::steady_clock::now() < deadline) {
    auto r = c.Get(("/v1/jobs/" + id).c_str());
    if (r && r->status == 200) {
      job = json::parse(r->body);
      if (states.count(job["status"].get<std::string>())) return job;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << "job " << id << " did not reach the expected state: " << job.dump();
  return job;
}

void expect_problem(const httplib::Result& r, int status, const std::string& type) {
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, status) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json") << r->body;
  const json p = json::parse(r->body, nullptr, false);
  ASSERT_FALSE(p.is_discarded()) << r->body;
  EXPECT_EQ(p["status"], status);
  EXPECT_EQ(p["type"], "/problems/" + type) << r->body;
  EXPECT_TRUE(p.contains("title") && p.contains("detail"));
}

}  // namespace
}  // namespace icedem::server
