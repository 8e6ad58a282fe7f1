#include "server/cli.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <optional>
#include <sstream>
#include <thread>

#include "api/problem.h"
#include "api/scenario_json.h"
#include "icedem/version.h"
#include "server/api_routes.h"
#include "server/auth.h"
#include "server/http_service.h"
#include "server/job_service.h"
#include "server/run_command.h"
#include "server/study_command.h"
#include "server/validate_command.h"
#include "storage/postgres_job_store.h"
#include "storage/sqlite_job_store.h"

namespace icedem::server {

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

std::optional<int> parse_int(const std::string& s) {
  int v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || end != s.data() + s.size()) return std::nullopt;
  return v;
}

// A decimal number that is the whole of `s`: no sign but '-', no spaces, no hex, not
// "inf" or "nan" (std::stod took "5x" as 5 and "inf" as a limit of infinity).
std::optional<double> parse_number(const std::string& s) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

struct ServeArgs {
  ServiceOptions service;
  std::string db_path = "icedem.db";
  bool db_given = false;
  std::string store_url;  // --store: a PostgreSQL URL; "" = the SQLite file db_path
  int workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int threads_per_job = 1;  // --threads-per-job: numerics.threads is capped at it
  int cores = 0;            // --cores: the threads the running jobs share; 0 = the machine's
  double max_cost = JobServiceOptions{}.max_cost;
  int max_queue = JobServiceOptions{}.max_queue;
  double max_job_memory_bytes = JobServiceOptions{}.max_job_memory_bytes;
  double max_series_samples = JobServiceOptions{}.max_series_samples;
  int max_attempts = JobServiceOptions{}.max_attempts;
  double retain_s = 0.0;    // 0: keep finished jobs forever
  std::string tokens_path;  // --tokens; "" = no tokens (anonymous admin, loopback only)
  bool insecure_no_auth = false;
  double lease_s = JobServiceOptions{}.lease_s;
};

// A name fit for a Prometheus label value and a lease owner: letters, digits and
// ".-_:", 1..64 characters.
bool valid_server_id(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  return id.find_first_not_of(
             "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789.-_:") ==
         std::string::npos;
}

// The default server id: the host name (other characters made '_') and the pid, which
// tell apart the servers of one machine and of several.
std::string default_server_id() {
  char host[256] = {};
  std::string id = ::gethostname(host, sizeof host - 1) == 0 && host[0] != '\0' ? host : "host";
  for (char& c : id) {
    if (!valid_server_id(std::string(1, c))) c = '_';
  }
  id = id.substr(0, 40) + "-" + std::to_string(::getpid());
  return id;
}

// Parses `serve` flags; on error writes the reason to err and returns nullopt.
std::optional<ServeArgs> parse_serve(const std::vector<std::string>& args, std::ostream& err) {
  ServeArgs a;
  for (size_t i = 1; i < args.size(); ++i) {
    const std::string& flag = args[i];
    auto value = [&]() -> std::optional<std::string> {
      if (i + 1 >= args.size()) {
        err << "icedem serve: " << flag << " needs a value\n";
        return std::nullopt;
      }
      return args[++i];
    };
    auto int_value = [&](int lo, int hi) -> std::optional<int> {
      auto v = value();
      if (!v) return std::nullopt;
      auto n = parse_int(*v);
      if (!n || *n < lo || *n > hi) {
        err << "icedem serve: " << flag << " must be an integer in [" << lo << ", " << hi
            << "], got '" << *v << "'\n";
        return std::nullopt;
      }
      return n;
    };
    // A finite number in [lo, hi] ((lo, hi] unless lo_closed), written out whole.
    auto number_value = [&](double lo, bool lo_closed, double hi,
                            const char* what) -> std::optional<double> {
      auto v = value();
      if (!v) return std::nullopt;
      const std::optional<double> n = parse_number(*v);
      if (!n || *n < lo || (!lo_closed && *n == lo) || *n > hi) {
        std::ostringstream range;
        range << std::setprecision(17) << (lo_closed ? "[" : "(") << lo << ", " << hi << "]";
        err << "icedem serve: " << flag << " must be " << what << " in " << range.str() << ", got '"
            << api::excerpt(*v) << "'\n";
        return std::nullopt;
      }
      return n;
    };
    if (flag == "--port") {
      auto v = int_value(0, 65535);
      if (!v) return std::nullopt;
      a.service.port = *v;
    } else if (flag == "--workers") {
      auto v = int_value(1, 256);
      if (!v) return std::nullopt;
      a.workers = *v;
    } else if (flag == "--threads-per-job") {
      auto v = int_value(1, api::limits::kMaxThreads);
      if (!v) return std::nullopt;
      a.threads_per_job = *v;
    } else if (flag == "--cores") {
      auto v = int_value(1, api::limits::kMaxThreads);
      if (!v) return std::nullopt;
      a.cores = *v;
    } else if (flag == "--db") {
      auto v = value();
      if (!v) return std::nullopt;
      a.db_path = *v;
      a.db_given = true;
    } else if (flag == "--store") {
      auto v = value();
      if (!v) return std::nullopt;
      if (!storage::PostgresJobStore::is_url(*v)) {
        // Only the start of the value: a URL can hold a password.
        err << "icedem serve: --store takes a postgres:// or postgresql:// URL, got '"
            << api::excerpt(*v, 12) << "'; for an SQLite file give --db FILE\n";
        return std::nullopt;
      }
      a.store_url = *v;
    } else if (flag == "--host") {
      auto v = value();
      if (!v) return std::nullopt;
      a.service.host = *v;
    } else if (flag == "--max-cost") {
      auto v = number_value(0.0, false, 1e18, "a number of floe-steps");
      if (!v) return std::nullopt;
      a.max_cost = *v;
    } else if (flag == "--max-job-memory-bytes" || flag == "--max-samples") {
      // 2^53: every whole number up to it is exact in a double.
      auto v = number_value(1.0, true, 9007199254740992.0, "a number");
      if (!v) return std::nullopt;
      (flag == "--max-samples" ? a.max_series_samples : a.max_job_memory_bytes) = *v;
    } else if (flag == "--max-attempts") {
      auto v = int_value(1, 1000);
      if (!v) return std::nullopt;
      a.max_attempts = *v;
    } else if (flag == "--retain-days") {
      auto v = number_value(0.0, false, 1e5, "a number of days");
      if (!v) return std::nullopt;
      a.retain_s = *v * 86400.0;
    } else if (flag == "--max-queue") {
      auto v = int_value(1, 1000000);
      if (!v) return std::nullopt;
      a.max_queue = *v;
    } else if (flag == "--max-body-bytes") {
      auto v = int_value(1024, 1 << 30);
      if (!v) return std::nullopt;
      a.service.max_body_bytes = static_cast<size_t>(*v);
    } else if (flag == "--tokens") {
      auto v = value();
      if (!v) return std::nullopt;
      a.tokens_path = *v;
    } else if (flag == "--insecure-no-auth") {
      a.insecure_no_auth = true;
    } else if (flag == "--allowed-hosts") {  // Host header values answered (else 421)
      auto v = value();
      if (!v) return std::nullopt;
      std::stringstream list(*v);
      for (std::string h; std::getline(list, h, ',');) {
        if (!h.empty()) a.service.allowed_hosts.push_back(h);
      }
    } else if (flag == "--server-id") {
      auto v = value();
      if (!v) return std::nullopt;
      if (!valid_server_id(*v)) {
        err << "icedem serve: --server-id must be 1 to 64 letters, digits or '.-_:', got '"
            << api::excerpt(*v) << "'\n";
        return std::nullopt;
      }
      a.service.server_id = *v;
    } else if (flag == "--lease-seconds") {
      // How soon another server (or this one's maintenance) requeues a job whose
      // process died: short leases for tests, the default otherwise.
      auto v = number_value(0.2, true, 86400.0, "a number of seconds");
      if (!v) return std::nullopt;
      a.lease_s = *v;
    } else if (flag == "--quiet") {
      a.service.access_log = false;
    } else {
      err << "icedem serve: unknown option '" << flag << "' (see icedem --help)\n";
      return std::nullopt;
    }
  }
  if (a.db_given && !a.store_url.empty()) {
    err << "icedem serve: give --db FILE (SQLite) or --store URL (PostgreSQL), not both\n";
    return std::nullopt;
  }
  // ICEDEM_STORE stands for --store when neither option is given: a URL with a password
  // then never shows in the process list (a container's environment from a Secret).
  if (const char* env = std::getenv("ICEDEM_STORE");
      env != nullptr && *env != '\0' && !a.db_given && a.store_url.empty()) {
    if (!storage::PostgresJobStore::is_url(env)) {
      err << "icedem serve: ICEDEM_STORE takes a postgres:// or postgresql:// URL, got '"
          << api::excerpt(env, 12) << "'; unset it for the SQLite file (--db FILE)\n";
      return std::nullopt;
    }
    a.store_url = env;
  }
  if (a.tokens_path.empty() && !a.insecure_no_auth && !is_loopback_host(a.service.host)) {
    err << "icedem serve: --host " << a.service.host
        << " is reachable from other machines, and without --tokens anyone there could "
           "read and delete every job; give --tokens FILE (icedem token new makes entries), "
           "or --insecure-no-auth if a proxy in front authenticates\n";
    return std::nullopt;
  }
  if (a.service.server_id.empty()) a.service.server_id = default_server_id();
  return a;
}

int serve(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::optional<ServeArgs> a = parse_serve(args, err);
  if (!a) return kExitUsage;

  Authenticator auth;
  if (!a->tokens_path.empty()) {
    Result<Authenticator> loaded = Authenticator::FromFile(a->tokens_path);
    if (!loaded.ok()) {
      err << "icedem serve: " << loaded.status().message() << "\n";
      return kExitUsage;
    }
    auth = std::move(*loaded);
  }

  // SQLite: one server per file (an exclusive lock). PostgreSQL: any number of servers
  // on one database; one connection per worker and per io thread would be idle most of
  // the time, so a pool as large as the workers plus two for the HTTP reads.
  std::unique_ptr<storage::JobStore> store;
  std::string store_name;
  if (a->store_url.empty()) {
    storage::SqliteJobStoreOptions store_options;
    store_options.exclusive = true;
    auto sqlite = storage::SqliteJobStore::Open(a->db_path, store_options);
    if (!sqlite.ok()) {
      err << "icedem serve: " << sqlite.status().message() << "\n";
      return kExitFailure;
    }
    store = std::move(*sqlite);
    store_name = "sqlite " + (a->db_path == ":memory:"
                                  ? std::string(":memory:, gone when this process exits")
                                  : a->db_path);
  } else {
    storage::PostgresJobStoreOptions store_options;
    store_options.pool_size = a->workers + 2;
    auto pg = storage::PostgresJobStore::Open(a->store_url, store_options);
    if (!pg.ok()) {
      err << "icedem serve: " << pg.status().message() << "\n";
      return kExitFailure;
    }
    store = std::move(*pg);
    store_name = "postgresql";  // the URL may hold a password
  }

  // Signals are taken by one thread with sigwait, so no handler runs inside the HTTP io
  // threads; every thread created from here on inherits the blocked mask.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  signal(SIGPIPE, SIG_IGN);

  RealClock clock;
  JobServiceOptions job_options;
  job_options.workers = a->workers;
  job_options.threads_per_job = a->threads_per_job;
  job_options.cores = a->cores;
  // No connection holds an io thread (the server is event-driven), but handlers run on
  // them and read the store while the workers write it: keep one more io thread than
  // workers so that answers never wait behind every worker's result write.
  a->service.http_threads = std::max(a->service.http_threads, a->workers + 1);
  job_options.max_cost = a->max_cost;
  job_options.max_queue = a->max_queue;
  job_options.max_job_memory_bytes = a->max_job_memory_bytes;
  job_options.max_series_samples = a->max_series_samples;
  job_options.max_attempts = a->max_attempts;
  job_options.retain_s = a->retain_s;
  job_options.lease_s = a->lease_s;
  // Unique per start (a restarted server must requeue what its previous life left
  // running), and saying which server holds a lease.
  job_options.owner =
      a->service.server_id + "/" + std::to_string(clock.now().time_since_epoch().count());
  JobService jobs(store.get(), &clock, job_options);
  HttpService service(a->service, err);
  install_api_routes(service, jobs, auth);
  // Health is "unavailable" (503) while the store cannot answer a cheap query.
  service.set_health_check([db = store.get()] { return db->count(storage::kAccepted).status(); });
  if (Status s = service.bind(); !s.ok()) {
    err << "icedem serve: " << s.message() << "\n";
    return kExitFailure;
  }
  out << "icedem " << kVersion << " serving on http://" << a->service.host << ":" << service.port()
      << " (store: " << store_name << ", server id: " << a->service.server_id
      << ", workers: " << a->workers << ", tokens: "
      << (auth.enabled() ? std::to_string(auth.size()) + " from " + a->tokens_path : "off") << ")"
      << std::endl;

  if (Status s = jobs.start(); !s.ok()) {
    err << "icedem serve: " << s.message() << "\n";
    return kExitFailure;
  }
  std::thread signal_thread([&service, &stop_signals, &err] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    if (sig == SIGINT || sig == SIGTERM) {
      err << "icedem serve: received " << (sig == SIGINT ? "SIGINT" : "SIGTERM")
          << ", finishing in-flight requests" << std::endl;
    }
    service.stop();
  });

  const Status s = service.listen();
  // listen() may also end without a signal (an error): wake the signal thread.
  pthread_kill(signal_thread.native_handle(), SIGTERM);
  signal_thread.join();
  // Running simulations are cancelled; they stay "running" in the store and the next
  // start runs them again.
  jobs.stop();
  if (!s.ok()) {
    err << "icedem serve: " << s.message() << "\n";
    return kExitFailure;
  }
  out << "icedem serve: stopped" << std::endl;
  return kExitOk;
}

}  // namespace

std::string usage_text() {
  return std::string("icedem ") + kVersion +
         " - managed sea-ice loads on moored floating platforms (2-D DEM)\n"
         "\n"
         "Usage:\n"
         "  icedem serve [--port N] [--db PATH | --store URL] [--workers N] [--host ADDR]\n"
         "               [--quiet]\n"
         "               [--max-cost FLOE_STEPS] [--max-queue N] [--max-body-bytes N]\n"
         "               [--retain-days DAYS] [--tokens FILE] [--insecure-no-auth]\n"
         "               [--allowed-hosts H1,H2] [--max-job-memory-bytes N]\n"
         "               [--max-samples N] [--max-attempts N] [--server-id ID]\n"
         "               [--lease-seconds S] [--threads-per-job N] [--cores N]\n"
         "      HTTP service (default 127.0.0.1:8080, SQLite store icedem.db,\n"
         "      one worker per core; a job steps on min(numerics.threads,\n"
         "      --threads-per-job) threads, default 1, and the running jobs share\n"
         "      --cores threads, default one per core). --store postgresql://USER@HOST/DB\n"
         "      keeps the jobs in PostgreSQL instead, shared by any number of servers\n"
         "      (docs/storage.md); without --db or --store, the environment's\n"
         "      ICEDEM_STORE gives the URL. SIGINT/SIGTERM stop it cleanly; jobs that were\n"
         "      running run again at the next start. --retain-days deletes finished\n"
         "      jobs and their results that many days after they finished (default:\n"
         "      keep everything). --tokens FILE turns on bearer tokens (docs/api.md);\n"
         "      without it only a loopback --host is allowed, unless --insecure-no-auth.\n"
         "      --allowed-hosts lists the Host header values answered (default: the\n"
         "      loopback names, or any host when serving on 0.0.0.0). A job over a cost\n"
         "      limit is refused (422): --max-cost\n"
         "      (default 2e10 floe-steps), --max-job-memory-bytes (1 GiB estimated peak),\n"
         "      --max-samples (2e6 per series channel). A job whose process died while\n"
         "      running it --max-attempts times (default 3) is failed, not rerun.\n"
         "      --db :memory: keeps the store in memory (for tests: no file, nothing\n"
         "      survives the process). --server-id names this process in the health\n"
         "      probes and /metrics (default: host name and pid). --lease-seconds (120)\n"
         "      is how long a claimed job stays with a server that stopped renewing it.\n"
         "  icedem token new NAME [--role user|admin] [--max-queued N]\n"
         "      Print a fresh token (line 1) and its entry for the --tokens file (line 2;\n"
         "      defaults: role user, max_queued 100). The token is stored nowhere.\n"
         "  icedem run SCENARIO.json [--out DIR] [--threads N] [--no-limits] [--estimate]\n"
         "      Run one job locally; writes DIR/summary.json, series.csv, scenario.json\n"
         "      and frames/*.svg (DIR defaults to SCENARIO.out). '-' reads standard input.\n"
         "      A job over the service's default cost limits is refused unless --no-limits;\n"
         "      --estimate prints the cost estimate (JSON) and runs nothing. --threads N\n"
         "      steps the run on N threads (default: numerics.threads); same result.\n"
         "  icedem presets [NAME]\n"
         "      List the presets, or print one as a scenario.\n"
         "  icedem study STUDY.json [--out DIR] [--threads N] [--no-limits]\n"
         "      Run a study (a sweep of points, each with several seeds; docs/studies.md)\n"
         "      locally on every core (or N threads): DIR/results.json, results.csv,\n"
         "      report.md and plots/*.svg (DIR defaults to STUDY.out). '-' reads stdin.\n"
         "  icedem validate [--quick] [--out DIR]\n"
         "      Run the reference cases of docs/model.md §6 (impact calibration, towed iceberg,\n"
         "      moored floater) and write DIR/report.md, report.json and SVG plots\n"
         "      (DIR defaults to validation-report). Exits 1 when a check fails; the\n"
         "      paper targets are reported met or missed and do not change the exit code.\n"
         "  icedem validate --list-references\n"
         "      Print the reference numbers, bands and tolerances of the checks (JSON).\n"
         "  icedem --version\n"
         "  icedem --help\n";
}

int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    (args.empty() ? err : out) << usage_text();
    return args.empty() ? kExitUsage : kExitOk;
  }
  const std::string& command = args[0];
  if (command == "--version" || command == "version") {
    out << "icedem " << kVersion << "\n";
    return kExitOk;
  }
  if (command == "serve") return serve(args, out, err);
  if (command == "run") return run_command(args, out, err);
  if (command == "token") return token_command(args, out, err);
  if (command == "presets") return presets_command(args, out, err);
  if (command == "validate") return validate_command(args, out, err);
  if (command == "study") return study_command(args, out, err);
  err << "icedem: unknown command '" << command << "'\n\n" << usage_text();
  return kExitUsage;
}

}  // namespace icedem::server
