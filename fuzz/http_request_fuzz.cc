// libFuzzer target for the HTTP request path: every input is the bytes one client
// sends on one connection, fed through HttpService::handle_bytes() (the same Beast
// parser settings, head checks, routing and handlers as a socket) with the job API
// installed over a JobService on a temporary SQLite store. The JobService is never
// started, so a submitted job is stored but never run: inputs stay fast and bounded.
//
// Built by fuzz/CMakeLists.txt (the `fuzz` preset: clang, libFuzzer, ASan+UBSan);
// seeds in fuzz/corpus/http_request/. A crash, a sanitizer report or an answer that is
// not an HTTP/1.1 status line is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>

#include "server/api_routes.h"
#include "server/clock.h"
#include "server/http_service.h"
#include "server/job_service.h"
#include "storage/sqlite_job_store.h"

namespace {

using icedem::server::HttpService;

struct Harness {
  Harness() {
    dir = std::filesystem::temp_directory_path() / ("icedem-http-fuzz-" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    auto opened = icedem::storage::SqliteJobStore::Open((dir / "jobs.db").string());
    if (!opened.ok()) std::abort();
    store = std::move(*opened);
    icedem::server::JobServiceOptions job_options;
    job_options.workers = 1;
    job_options.max_queue = 1000000;  // never 503 because earlier inputs filled the queue
    jobs = std::make_unique<icedem::server::JobService>(store.get(), &clock, job_options);
    icedem::server::ServiceOptions options;
    options.port = 0;
    options.access_log = false;
    options.max_body_bytes = 64 * 1024;
    http = std::make_unique<HttpService>(options, log);
    icedem::server::install_api_routes(*http, *jobs);
    http->set_health_check([s = store.get()] { return s->count("accepted").status(); });
  }
  std::filesystem::path dir;
  icedem::server::RealClock clock;
  std::ostringstream log;
  std::unique_ptr<icedem::storage::JobStore> store;
  std::unique_ptr<icedem::server::JobService> jobs;
  std::unique_ptr<HttpService> http;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // Once per process, and never destroyed (libFuzzer may exit from any thread); the
  // temporary store goes at exit.
  static Harness* harness = [] {
    auto* h = new Harness();
    static const std::filesystem::path dir = h->dir;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    });
    return h;
  }();
  const std::string out =
      harness->http->handle_bytes(std::string_view(reinterpret_cast<const char*>(data), size));
  // Whatever came in, what goes out is empty (an incomplete request) or HTTP/1.1.
  if (!out.empty() && out.rfind("HTTP/1.1 ", 0) != 0) std::abort();
  harness->log.str({});  // the error log must not grow without bound
  return 0;
}
