#pragma once
// The object database in one SQLite file (the default): WAL (readers never block the writer; a
// killed writer leaves the last commit intact), foreign keys on, a busy timeout for the lock
// another writer holds. The file is marked by PRAGMA application_id and versioned by user_version.
#include "core/db/sql_connection.h"

namespace heft::db {

std::unique_ptr<SqlConnection> openSqlite(const std::string& path, const ConnectionOptions& options);

}  // namespace heft::db
