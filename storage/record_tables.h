// The tables of the job store, declared once for both stores; each store renders them
// in its own SQL dialect.
//
// SQLite's file grew these tables over its schema versions (storage/sqlite_schema.cc:
// jobs and its results in version 1, jobs rebuilt in 3, studies and four more job
// columns in 4). PostgreSQL's schema version 1 creates them whole, as SQLite's version
// 4 has them (storage/postgres_schema.cc). Both render their CREATE TABLE and ALTER
// TABLE statements from the declarations here, so that the two stores cannot come to
// differ in a column, its type or its rule, and each column and table rule names the
// SQLite version that added it.
//
// These declarations are part of released migrations: a column or a rule is never
// edited or removed here. A change of schema is a new column or rule (or table) with
// the next version of each store's migrations; tests/storage/record_tables_test.cc pins
// the rendered migrations.
//
// Thread safety: constants and pure functions.
#pragma once

#include <initializer_list>
#include <span>
#include <string>

namespace icedem::storage::tables {

// What a column holds; each dialect spells it its own way (record_tables.cc).
enum class ColumnType {
  kRowId,  // the row's id, from a sequence that never reuses one
  kText,
  kTime,        // a time stamp as fixed-width UTC text, ordered as text is
  kReal,        // a double
  kInt32,       // a count
  kInt64,       // an id of another row, or an index
  kBlob,        // bytes
  kSlicedText,  // a document read in byte slices (the SVG frames)
};

struct Column {
  const char* name;
  ColumnType type;
  const char* rule;  // what follows the type: NOT NULL, DEFAULT, CHECK ("" nothing)
  int since;         // the SQLite schema version that added the column
  // The rule the column had before version `rule_since` (0: it always had `rule`).
  const char* old_rule = "";
  int rule_since = 0;
  // PostgreSQL's spelling of `rule`, where its functions differ (nullptr: `rule`).
  const char* postgres_rule = nullptr;
};

// A rule of the whole table (CHECK, UNIQUE, PRIMARY KEY), from SQLite version `since`.
struct TableRule {
  const char* sql;
  int since;
};

struct Table {
  const char* name;
  std::span<const Column> columns;
  std::span<const TableRule> rules;
};

enum class Dialect { kSqlite, kPostgres };

const Table& jobs();           // the queue and every job's state
const Table& job_summaries();  // a finished job's summary document
const Table& job_series();     // its time series, a channel a row
const Table& job_frames();     // its SVG snapshots
const Table& studies();        // what a study asked for (version 4)

// How `dialect` spells `type` ("INTEGER PRIMARY KEY AUTOINCREMENT", "text", ...).
const char* type_name(Dialect dialect, ColumnType type);

// CREATE TABLE for `table` at schema `version`: the columns and rules added then or
// before, each column with its rule at that version, named `as` ("" the table's own
// name). Names and (SQLite's) types lined up a line each; no final semicolon.
std::string create_table(Dialect dialect, const Table& table, int version, const char* as = "");
// The ALTER TABLE ... ADD COLUMN statements that add the columns of `version` to
// `table`, a line each, ";" between them (none after the last).
std::string add_columns(Dialect dialect, const Table& table, int version);
// The names of the columns added at `version` or before: "id, status, ...".
std::string column_names(const Table& table, int version);

// A migration's script: the statements, each on lines of its own and ended with ";"
// but the last (the stores run a script as it is).
std::string script(std::initializer_list<std::string> statements);

}  // namespace icedem::storage::tables
