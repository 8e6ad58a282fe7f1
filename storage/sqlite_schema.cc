// SQLite's schema history (storage/schemas.h). The tables are rendered from
// storage/record_tables.h at the version of each entry; the indexes and the steps of
// the rebuild are the entry's own SQL. tests/storage/record_tables_test.cc pins every
// entry's text.
#include <string>
#include <vector>

#include "storage/record_tables.h"
#include "storage/schemas.h"

namespace icedem::storage {

namespace {

using namespace tables;  // NOLINT(google-build-using-namespace): the schema's vocabulary

constexpr Dialect kSqlite = Dialect::kSqlite;

// 1: jobs, their results, the queue index.
std::string version_1() {
  return script({create_table(kSqlite, jobs(), 1),
                 "CREATE INDEX jobs_status_id ON jobs (status, id)",
                 create_table(kSqlite, job_summaries(), 1), create_table(kSqlite, job_series(), 1),
                 create_table(kSqlite, job_frames(), 1)});
}

// 2: retention (purge_finished) takes the oldest finished jobs straight off this
// partial index, in order, without sorting the whole backlog for every batch.
std::string version_2() {
  return script(
      {"CREATE INDEX jobs_finished ON jobs (finished)\n"
       "  WHERE status IN ('successful', 'failed', 'dismissed')"});
}

// 3: who submitted each job (bearer tokens), and idempotency keys scoped by it. The
// column-level UNIQUE of idempotency_key cannot be dropped in place, so the table is
// rebuilt (SQLite's documented procedure: SqliteDatabase runs migrations with foreign
// keys off, so dropping the old table cascades to no result). ids and the
// AUTOINCREMENT high-water mark are kept: a purged id is still never reused.
std::string version_3() {
  const std::string kept = column_names(jobs(), 1);
  return script({
      create_table(kSqlite, jobs(), 3, "jobs_v3"),
      "INSERT INTO jobs_v3 (" + kept + ")\n  SELECT " + kept + "\n  FROM jobs",
      "DELETE FROM sqlite_sequence WHERE name = 'jobs_v3'",
      "INSERT INTO sqlite_sequence (name, seq) SELECT 'jobs_v3', seq FROM sqlite_sequence "
      "WHERE name = 'jobs'",
      "DROP TABLE jobs",
      "ALTER TABLE jobs_v3 RENAME TO jobs",
      "CREATE INDEX jobs_status_id ON jobs (status, id)",
      "CREATE INDEX jobs_finished ON jobs (finished)\n"
      "  WHERE status IN ('successful', 'failed', 'dismissed')",
      "-- A user's list (newest first), and its accepted + running count for the quota.\n"
      "CREATE INDEX jobs_submitted_by_id ON jobs (submitted_by, id)",
      "CREATE INDEX jobs_submitted_by_status ON jobs (submitted_by, status)",
  });
}

// 4: studies (many jobs submitted as one), and what each job is: a name, tags, its
// study and the index of its point there. A study's jobs are plain rows of jobs; the
// study row holds what was asked. No foreign key from jobs to studies: retention
// deletes jobs, never studies, and a study outlives its purged jobs.
std::string version_4() {
  return script({create_table(kSqlite, studies(), 4),
                 "CREATE INDEX studies_submitted_by_id ON studies (submitted_by, id)",
                 add_columns(kSqlite, jobs(), 4),
                 "CREATE INDEX jobs_study ON jobs (study_id, study_point, id) WHERE study_id IS "
                 "NOT NULL"});
}

}  // namespace

const std::vector<std::string>& sqlite_migrations() {
  static const std::vector<std::string> kMigrations = {version_1(), version_2(), version_3(),
                                                       version_4()};
  return kMigrations;
}

}  // namespace icedem::storage
