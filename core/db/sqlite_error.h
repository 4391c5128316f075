#pragma once
// Turns an SQLite failure into a heft::Error that says what was being done and why it failed,
// in words an operator can act on (locked, not a database, disk full, ...).
#include <string>

struct sqlite3;

namespace heft::db {

// rc: the failing result code (0: read it from the connection).
[[noreturn]] void throwSqlite(sqlite3* db, const std::string& doing, int rc = 0);

}  // namespace heft::db
