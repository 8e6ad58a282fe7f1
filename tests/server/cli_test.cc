// `icedem serve` option parsing: the numeric limits take a whole, finite number in
// their range, or the command fails (exit 2) naming the option. Every case here fails
// before a store is opened or a port bound.
#include "server/cli.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace icedem::server {
namespace {

constexpr int kExitUsage = 2;

struct CliRun {
  int code = -1;
  std::string err;
};

CliRun run(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  CliRun r;
  r.code = run_cli(args, out, err);
  r.err = err.str();
  return r;
}

const char* const kNumberOptions[] = {"--max-cost", "--max-job-memory-bytes", "--max-samples",
                                      "--retain-days"};

TEST(ServeCli, NumericLimitsRefuseAnythingButAWholeFiniteNumber) {
  for (const std::string option : kNumberOptions) {
    for (const std::string bad : {"5x", "inf", "-inf", "nan", "infinity", "", " 5", "5 ", "+5",
                                  "0x10", "1e400", "-1", "0", "1,5"}) {
      // The bad --port after it stops a wrongly accepted value there (exit 2, naming
      // --port) instead of starting a server.
      const CliRun r = run({"serve", option, bad, "--port", "65536"});
      EXPECT_EQ(r.code, kExitUsage) << option << " '" << bad << "'";
      EXPECT_NE(r.err.find("icedem serve: " + option + " must be a number"), std::string::npos)
          << option << " '" << bad << "': " << r.err;
    }
  }
}

// A good value passes its option, so the command goes on to the next one and fails
// there (an out-of-range --port), naming that one instead.
TEST(ServeCli, NumericLimitsTakeDecimalAndExponentForms) {
  const std::vector<std::pair<std::string, std::string>> good = {
      {"--max-cost", "2e10"},       {"--max-cost", "0.5"},
      {"--max-cost", "1e18"},       {"--max-job-memory-bytes", "1"},
      {"--max-samples", "2000000"}, {"--max-samples", "9007199254740992"},
      {"--retain-days", "0.25"},    {"--retain-days", "100000"}};
  for (const auto& [option, value] : good) {
    const CliRun r = run({"serve", option, value, "--port", "65536"});
    EXPECT_EQ(r.code, kExitUsage) << option << " " << value;
    EXPECT_NE(r.err.find("--port must be an integer"), std::string::npos)
        << option << " " << value << ": " << r.err;
    EXPECT_EQ(r.err.find(option), std::string::npos) << option << " " << value << ": " << r.err;
  }
}

TEST(ServeCli, NumericLimitsStateTheirRange) {
  EXPECT_NE(run({"serve", "--retain-days", "100001", "--port", "65536"})
                .err.find("--retain-days must be a number of days in (0, 100000], got '100001'"),
            std::string::npos);
  EXPECT_NE(run({"serve", "--max-cost", "1e19", "--port", "65536"})
                .err.find("--max-cost must be a number of floe-steps in (0, 1e+18], got '1e19'"),
            std::string::npos);
  EXPECT_NE(run({"serve", "--max-samples", "0.5", "--port", "65536"})
                .err.find("--max-samples must be a number in [1, 9007199254740992], got '0.5'"),
            std::string::npos);
}

TEST(ServeCli, ANumericLimitWithoutItsValueSaysSo) {
  for (const std::string option : kNumberOptions) {
    const CliRun r = run({"serve", option});
    EXPECT_EQ(r.code, kExitUsage) << option;
    EXPECT_NE(r.err.find(option + " needs a value"), std::string::npos) << r.err;
  }
}

TEST(ServeCli, StoreTakesOnlyAPostgresUrlAndNotWithDb) {
  // An SQLite path, another scheme: refused at once, naming the accepted forms.
  for (const std::string value : {"jobs.db", "mysql://u@h/db", "postgresqlx://h/db", ""}) {
    const CliRun r = run({"serve", "--store", value});
    EXPECT_EQ(r.code, kExitUsage) << value;
    EXPECT_NE(r.err.find("--store takes a postgres:// or postgresql:// URL"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("--db FILE"), std::string::npos) << r.err;
  }
  const CliRun both = run({"serve", "--db", "x.db", "--store", "postgresql://u@h/db"});
  EXPECT_EQ(both.code, kExitUsage);
  EXPECT_NE(both.err.find("not both"), std::string::npos) << both.err;
  // A database that cannot be reached: exit 1, and the password is never printed.
  const CliRun down =
      run({"serve", "--store", "postgres://icedem:hunter2@/icedem?host=/nonexistent-dir"});
  EXPECT_EQ(down.code, 1) << down.err;
  EXPECT_NE(down.err.find("cannot connect to PostgreSQL"), std::string::npos) << down.err;
  EXPECT_EQ(down.err.find("hunter2"), std::string::npos) << down.err;
}

TEST(ServeCli, TheEnvironmentsStoreStandsForAMissingStoreOption) {
  // ICEDEM_STORE is read when neither --db nor --store is given: checked like --store,
  // and used (an unreachable database: exit 1, no password printed).
  ::setenv("ICEDEM_STORE", "jobs.db", 1);
  const CliRun bad = run({"serve"});
  EXPECT_EQ(bad.code, kExitUsage) << bad.err;
  EXPECT_NE(bad.err.find("ICEDEM_STORE takes a postgres:// or postgresql:// URL"),
            std::string::npos)
      << bad.err;
  ::setenv("ICEDEM_STORE", "postgres://icedem:hunter2@/icedem?host=/nonexistent-dir", 1);
  const CliRun down = run({"serve"});
  EXPECT_EQ(down.code, 1) << down.err;
  EXPECT_NE(down.err.find("cannot connect to PostgreSQL"), std::string::npos) << down.err;
  EXPECT_EQ(down.err.find("hunter2"), std::string::npos) << down.err;
  // An explicit option wins: --store's own value is the one checked.
  const CliRun option = run({"serve", "--store", "mysql://u@h/db"});
  EXPECT_NE(option.err.find("--store takes"), std::string::npos) << option.err;
  ::unsetenv("ICEDEM_STORE");
}

}  // namespace
}  // namespace icedem::server
