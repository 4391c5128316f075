#include "core/db/sqlite_error.h"

#include "core/error.h"

#include <sqlite3.h>

namespace heft::db {

void throwSqlite(sqlite3* db, const std::string& doing, int rc) {
    if (rc == 0) rc = sqlite3_errcode(db);
    const char* file = db ? sqlite3_db_filename(db, "main") : nullptr;
    std::string where = file && *file ? std::string(file) + ": " : std::string();
    switch (rc & 0xff) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
        throw Error(where + "the database is locked by another writer (gave up " + doing +
                    " after the busy timeout); nothing was changed");
    case SQLITE_NOTADB:
        throw Error(where + "not an SQLite database (left untouched)");
    case SQLITE_FULL: throw Error(where + "the disk is full while " + doing + "; the last transaction was rolled back");
    case SQLITE_READONLY: throw Error(where + "cannot write (read-only file or folder) while " + doing);
    case SQLITE_CORRUPT: throw Error(where + "the database file is corrupt (" + doing + ")");
    default: throw Error(where + "SQLite failed " + doing + ": " + (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc)));
    }
}

}  // namespace heft::db
