// The schema of each store, as the migrations that make it: entry k takes a database
// from schema version k to k + 1. A released entry is never edited in effect; a change
// of schema is a new entry appended, described in docs/storage.md. The record tables'
// columns come from storage/record_tables.h, so both stores declare them alike.
//
// Thread safety: built once, then read only.
#pragma once

#include <string>
#include <vector>

namespace icedem::storage {

// SQLite's (storage/sqlite_job_store.cc): SqliteDatabase::Open runs each pending entry
// in its own BEGIN IMMEDIATE transaction, with foreign keys off.
const std::vector<std::string>& sqlite_migrations();

// PostgreSQL's (storage/postgres_job_store.cc): each pending entry in the one
// transaction that holds the store's migration lock. Version 1 is SQLite's version 4
// (the same tables and columns) in PostgreSQL's types.
const std::vector<std::string>& postgres_migrations();

}  // namespace icedem::storage
