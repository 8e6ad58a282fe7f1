// The job API on a real loopback port for the server suites: a fresh SQLite store in a
// temporary folder of its own, a JobService, the API routes (with or without bearer
// tokens) and an HTTP thread. The destructor stops them in order and removes the folder.
#pragma once

#include <gtest/gtest.h>
#include <httplib.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "server/api_routes.h"
#include "server/auth.h"
#include "server/clock.h"
#include "server/http_service.h"
#include "server/job_service.h"
#include "storage/sqlite_job_store.h"
#include "support/temp_dir.h"

namespace icedem::server::test {

struct LoopbackOptions {
  JobServiceOptions jobs;             // workers <= 0: the server's default_workers
  ServiceOptions http;                // port (any free one) and access log are set here
  std::optional<Authenticator> auth;  // tokens on when given
  bool start_workers = true;          // false: nothing is claimed, every job stays accepted
  int default_workers = 2;
};

class LoopbackServer {
 public:
  LoopbackServer(const std::string& prefix, LoopbackOptions o)
      : dir_(icedem::test::fresh_temp_dir(prefix)), auth_(std::move(o.auth)) {
    auto store = storage::SqliteJobStore::Open((dir_ / "jobs.db").string());
    EXPECT_TRUE(store.ok()) << store.status().message();
    store_ = std::move(*store);
    if (o.jobs.workers <= 0) o.jobs.workers = o.default_workers;
    jobs_ = std::make_unique<JobService>(store_.get(), &clock_, o.jobs);
    o.http.port = 0;
    o.http.access_log = false;
    http_ = std::make_unique<HttpService>(o.http, log_);
    if (auth_) {
      install_api_routes(*http_, *jobs_, *auth_);
    } else {
      install_api_routes(*http_, *jobs_);
    }
    http_->set_health_check(
        [store = store_.get()] { return store->count(storage::kAccepted).status(); });
    EXPECT_TRUE(http_->bind().ok());
    if (o.start_workers) {
      EXPECT_TRUE(jobs_->start().ok());
    }
    thread_ = std::thread([this] { (void)http_->listen(); });
  }
  ~LoopbackServer() {
    http_->stop();
    thread_.join();
    jobs_->stop();
    jobs_.reset();
    store_.reset();
    std::filesystem::remove_all(dir_);
  }
  LoopbackServer(const LoopbackServer&) = delete;
  LoopbackServer& operator=(const LoopbackServer&) = delete;

  // A client sending `token` ("" = none).
  httplib::Client client(const std::string& token = "") {
    httplib::Client c("127.0.0.1", http_->port());
    c.set_read_timeout(30, 0);
    if (!token.empty()) c.set_bearer_token_auth(token.c_str());
    return c;
  }
  JobService& jobs() { return *jobs_; }
  storage::JobStore& store() { return *store_; }

 private:
  std::filesystem::path dir_;
  RealClock clock_;
  std::ostringstream log_;
  std::optional<Authenticator> auth_;
  std::unique_ptr<storage::JobStore> store_;
  std::unique_ptr<JobService> jobs_;
  std::unique_ptr<HttpService> http_;
  std::thread thread_;
};

}  // namespace icedem::server::test
