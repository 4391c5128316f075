#pragma once
// The object database on a PostgreSQL server (a lab's shared store): the same schema, written as
// SQLite's and translated (BIGINT, DOUBLE PRECISION, BYTEA, identity ids), marked and versioned
// by the table heft_schema. Writers are serialised by one advisory lock per database, held from a
// write transaction's start, so that several robots teaching at once never interleave a session's
// writes or lose each other's objects or revisions; readers see one committed state.
// The connection string is libpq's: a URI, its environment variables (PGHOST, PGUSER, ...) and
// ~/.pgpass or PGPASSWORD for the password, which no message names.
#include "core/db/sql_connection.h"

namespace heft::db {

std::unique_ptr<SqlConnection> openPostgres(const std::string& uri, const ConnectionOptions& options);

// The SQLite schema text in PostgreSQL's types (one definition of the schema).
std::string postgresSchemaSql(std::string_view sqliteSql);
// `?` parameters as PostgreSQL's `$1, $2, ...` (outside quoted text); `count` receives how many.
std::string postgresParameters(std::string_view sql, int* count);

}  // namespace heft::db
