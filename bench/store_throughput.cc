// Job-store throughput: jobs submitted (create) and claimed (claim + complete with a
// small result) per second, through the JobStore interface, on SQLite (a file in a
// temporary folder) and on PostgreSQL (a throwaway cluster with PostgreSQL's durable
// defaults, on the unix socket, or the database given with --pg URL). One process;
// `--threads N` submitting and claiming threads (default 1). `--servers N` (PostgreSQL):
// N stores on the one database, each with its own connection pool, as N servers have
// (the threads take turns over them; the HTTP layer is left out, so these are the
// store's own rates). A benchmark, not a test: docs/storage.md quotes its figures.
//
//   store_throughput [--jobs N] [--threads N] [--servers N] [--pg URL]
//                    [--only sqlite|postgres]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "storage/postgres_job_store.h"
#include "storage/sqlite_job_store.h"
#include "support/pg_cluster.h"

namespace {

using icedem::storage::JobResult;
using icedem::storage::JobStore;
using icedem::storage::NewJob;

// A scenario of the size the service stores (a resolved moored scenario is ~2 kB).
const std::string kScenario = "{\"type\":\"moored\",\"pad\":\"" + std::string(2000, 'x') + "\"}";
const char* kNow = "2026-12-13T06:00:00.000Z";
const char* kExpiry = "2026-12-13T07:00:00.000Z";

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Runs `per_thread(thread index)` on `threads` threads; the wall time in seconds.
template <typename F>
double timed(int threads, F per_thread) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(per_thread, t);
  for (auto& th : pool) th.join();
  return seconds_since(t0);
}

bool measure(const char* name, const std::vector<JobStore*>& stores, int jobs, int threads) {
  JobResult result;
  result.summary_json = "{\"peak_load_N\":1}";
  result.series = {{"t_s", std::vector<double>(1200, 0.5)}, {"load_N", std::vector<double>(1200)}};
  std::atomic<bool> failed{false};
  const double submit_s = timed(threads, [&](int t) {
    JobStore& store = *stores[static_cast<size_t>(t) % stores.size()];
    for (int k = t; k < jobs; k += threads) {
      NewJob j;
      j.scenario_json = kScenario;
      j.created = kNow;
      j.max_accepted = 1000000;  // the server always sets a queue limit (admission counted)
      if (!store.create(j).ok()) failed = true;
    }
  });
  const double claim_s = timed(threads, [&](int t) {
    JobStore& store = *stores[static_cast<size_t>(t) % stores.size()];
    const std::string worker = "bench-" + std::to_string(t % static_cast<int>(stores.size()));
    for (;;) {
      auto c = store.claim(worker, kNow, kExpiry);
      if (!c.ok()) {
        failed = true;
        return;
      }
      if (!c->has_value()) return;
      if (!store.complete((*c)->id, worker, result, kNow).ok()) failed = true;
    }
  });
  std::printf(
      "%-10s servers %zu  threads %d  jobs %d  submitted %8.0f /s  claimed+completed %8.0f /s%s\n",
      name, stores.size(), threads, jobs, jobs / submit_s, jobs / claim_s,
      failed ? "  (ERRORS)" : "");
  return !failed;
}

}  // namespace

int main(int argc, char** argv) {
  int jobs = 2000, threads = 1, servers = 1;
  std::string pg_url, only;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--jobs")
      jobs = std::atoi(argv[i + 1]);
    else if (flag == "--threads")
      threads = std::atoi(argv[i + 1]);
    else if (flag == "--servers")
      servers = std::max(1, std::atoi(argv[i + 1]));
    else if (flag == "--pg")
      pg_url = argv[i + 1];
    else if (flag == "--only")
      only = argv[i + 1];
  }
  bool ok = true;
  if (only != "postgres") {
    const auto dir = std::filesystem::temp_directory_path() / "icedem-store-bench";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    {
      auto store = icedem::storage::SqliteJobStore::Open((dir / "jobs.db").string());
      if (!store.ok()) {
        std::fprintf(stderr, "sqlite: %s\n", store.status().message().c_str());
        return 1;
      }
      ok = measure("sqlite", {store->get()}, jobs, threads) && ok;
    }
    std::filesystem::remove_all(dir);
  }
  if (only != "sqlite") {
    icedem::test::PgCluster cluster;
    if (pg_url.empty()) {
      std::string why;
      if (!cluster.start(&why, /*durable=*/true)) {
        std::fprintf(stderr, "postgres: %s\n", why.c_str());
        return ok ? 0 : 1;
      }
      pg_url = cluster.url();
    }
    icedem::storage::PostgresJobStoreOptions options;
    options.pool_size = (threads + servers - 1) / servers + 1;
    std::vector<std::unique_ptr<JobStore>> owned;
    std::vector<JobStore*> stores;
    for (int k = 0; k < servers; ++k) {
      auto store = icedem::storage::PostgresJobStore::Open(pg_url, options);
      if (!store.ok()) {
        std::fprintf(stderr, "postgres: %s\n", store.status().message().c_str());
        return 1;
      }
      owned.push_back(std::move(*store));
      stores.push_back(owned.back().get());
    }
    ok = measure("postgresql", stores, jobs, threads) && ok;
  }
  return ok ? 0 : 1;
}
