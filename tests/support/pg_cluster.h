// A throwaway PostgreSQL cluster for the tests (and bench/store_throughput): initdb into
// a fresh temporary folder, a free port, the unix socket in that folder (no TCP), and
// at the end `pg_ctl stop -m immediate` and the folder removed.
//
// PostgreSQL refuses to run as root: when the tests run as root (this machine's CI),
// initdb and pg_ctl run as the unprivileged `postgres` user of Debian's postgresql
// package (runuser), with the folder given to it. Where no initdb is found under
// /usr/lib/postgresql/*/bin (or that user is missing when one is needed), start()
// returns false with the reason, and the PostgreSQL tests are skipped, saying so.
//
// Durability settings are off (fsync, synchronous_commit, full_page_writes) unless
// asked for: the tests check the store's logic, not the disk.
#pragma once

#include <netinet/in.h>
#include <pwd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace icedem::test {

class PgCluster {
 public:
  PgCluster() = default;
  ~PgCluster() { stop(); }
  PgCluster(const PgCluster&) = delete;
  PgCluster& operator=(const PgCluster&) = delete;

  // The newest /usr/lib/postgresql/<major>/bin holding initdb; "" when none.
  static std::string find_bin_dir() {
    std::vector<std::pair<int, std::string>> found;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator("/usr/lib/postgresql", ec)) {
      const std::filesystem::path bin = e.path() / "bin";
      if (std::filesystem::exists(bin / "initdb") && std::filesystem::exists(bin / "pg_ctl")) {
        found.emplace_back(std::atoi(e.path().filename().c_str()), bin.string());
      }
    }
    if (found.empty()) return {};
    return std::max_element(found.begin(), found.end())->second;
  }

  // Starts the cluster; false with *why when it cannot. `durable`: PostgreSQL's own
  // defaults (fsync, synchronous_commit, full_page_writes on), for measurements.
  bool start(std::string* why, bool durable = false) {
    const std::string bin = find_bin_dir();
    if (bin.empty()) {
      *why =
          "PostgreSQL is not installed (no initdb under /usr/lib/postgresql/*/bin; "
          "scripts/setup.sh --test installs it)";
      return false;
    }
    std::string run_as;
    if (::geteuid() == 0) {
      const passwd* pw = ::getpwnam("postgres");
      if (!pw) {
        *why = "running as root and there is no 'postgres' user to run PostgreSQL as";
        return false;
      }
      run_as = "runuser -u postgres -- ";
      uid_ = static_cast<int>(pw->pw_uid);
      gid_ = static_cast<int>(pw->pw_gid);
    }
    char tmpl[] = "/tmp/icedem-pg-XXXXXX";
    if (!::mkdtemp(tmpl)) {
      *why = "cannot make a temporary folder";
      return false;
    }
    dir_ = tmpl;
    if (uid_ >= 0 &&
        ::chown(dir_.c_str(), static_cast<uid_t>(uid_), static_cast<gid_t>(gid_)) != 0) {
      *why = "cannot give " + dir_ + " to the postgres user";
      return false;
    }
    port_ = free_port();
    const std::string data = dir_ + "/data", log = dir_ + "/log";
    pg_ctl_ = run_as + bin + "/pg_ctl -D " + data;
    if (!run(run_as + bin + "/initdb -D " + data + " -U postgres -A trust -E UTF8 --no-locale " +
                 "--no-sync >" + dir_ + "/initdb.log 2>&1",
             why, "initdb failed", dir_ + "/initdb.log")) {
      return false;
    }
    std::ostringstream opts;
    opts << "-p " << port_ << " -k " << dir_ << " -c listen_addresses='' -c max_connections=200";
    if (!durable) opts << " -c fsync=off -c synchronous_commit=off -c full_page_writes=off";
    if (!run(pg_ctl_ + " -w -t 60 -l " + log + " -o \"" + opts.str() + "\" start >/dev/null 2>&1",
             why, "pg_ctl start failed", log)) {
      return false;
    }
    started_ = true;
    return true;
  }

  void stop() {
    if (started_) {
      (void)std::system((pg_ctl_ + " -m immediate -w stop >/dev/null 2>&1").c_str());
      started_ = false;
    }
    if (!dir_.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(dir_, ec);
      dir_.clear();
    }
  }

  // A URL of database `db` (the superuser `postgres`, over the unix socket).
  std::string url(const std::string& db = "postgres") const {
    return "postgresql://postgres@/" + db + "?host=" + dir_ + "&port=" + std::to_string(port_);
  }
  int port() const { return port_; }
  const std::string& dir() const { return dir_; }

 private:
  // A port the kernel says is free now (the cluster binds it a moment later; its socket
  // file is in our own folder, so only the number could collide, and only with TCP).
  static int free_port() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    socklen_t n = sizeof a;
    int port = 54329;
    if (fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n) == 0) {
      port = ntohs(a.sin_port);
    }
    if (fd >= 0) ::close(fd);
    return port;
  }

  static bool run(const std::string& cmd, std::string* why, const std::string& what,
                  const std::string& log) {
    if (std::system(cmd.c_str()) == 0) return true;
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    *why = what + ": " + text.str().substr(0, 2000);
    return false;
  }

  std::string dir_, pg_ctl_;
  int port_ = 0;
  int uid_ = -1, gid_ = -1;
  bool started_ = false;
};

}  // namespace icedem::test
