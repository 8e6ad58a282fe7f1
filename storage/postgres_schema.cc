// PostgreSQL's schema history (storage/schemas.h). The tables are rendered from
// storage/record_tables.h; the indexes and storage settings are the entry's own SQL.
// tests/storage/record_tables_test.cc pins every entry's text.
#include <string>
#include <vector>

#include "storage/record_tables.h"
#include "storage/schemas.h"

namespace icedem::storage {

namespace {

using namespace tables;  // NOLINT(google-build-using-namespace): the schema's vocabulary

constexpr Dialect kPostgres = Dialect::kPostgres;

// 1: jobs, results, studies, as SQLite's version 4 has them. Time stamps stay the
// interface's fixed-width UTC text (collated "C", record_tables.cc). Ids come from an
// identity sequence: never reused.
std::string version_1() {
  return script({
      create_table(kPostgres, jobs(), 4),
      "CREATE INDEX jobs_status_id ON jobs (status, id)",
      "CREATE INDEX jobs_finished ON jobs (finished) WHERE status IN ('successful', 'failed', "
      "'dismissed')",
      "CREATE INDEX jobs_submitted_by_id ON jobs (submitted_by, id)",
      "CREATE INDEX jobs_submitted_by_status ON jobs (submitted_by, status)",
      "CREATE INDEX jobs_study ON jobs (study_id, study_point, id) WHERE study_id IS NOT NULL",
      create_table(kPostgres, job_summaries(), 4),
      create_table(kPostgres, job_series(), 4),
      "-- Doubles hardly compress; stored uncompressed, a slice (substring) is read without\n"
      "-- decompressing the value from its start.\n"
      "ALTER TABLE job_series ALTER COLUMN data SET STORAGE EXTERNAL",
      create_table(kPostgres, job_frames(), 4),
      create_table(kPostgres, studies(), 4),
      "CREATE INDEX studies_submitted_by_id ON studies (submitted_by, id)",
  });
}

}  // namespace

const std::vector<std::string>& postgres_migrations() {
  static const std::vector<std::string> kMigrations = {version_1()};
  return kMigrations;
}

}  // namespace icedem::storage
