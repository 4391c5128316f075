#include "core/db/statement.h"

#include "core/db/sqlite_error.h"
#include "core/error.h"

#include <sqlite3.h>

namespace heft::db {

Statement::Statement(sqlite3* db, std::string_view sql) : db_(db) {
    if (sqlite3_prepare_v3(db, sql.data(), int(sql.size()), SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr) != SQLITE_OK)
        throwSqlite(db, "preparing \"" + std::string(sql.substr(0, 60)) + "\"");
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement::Statement(Statement&& o) noexcept : db_(o.db_), stmt_(o.stmt_) { o.stmt_ = nullptr; }

Statement& Statement::operator=(Statement&& o) noexcept {
    if (this != &o) {
        sqlite3_finalize(stmt_);
        db_ = o.db_, stmt_ = o.stmt_;
        o.stmt_ = nullptr;
    }
    return *this;
}

void Statement::check(int rc, int index) {
    if (rc == SQLITE_OK) return;
    std::string sql = sqlite3_sql(stmt_) ? sqlite3_sql(stmt_) : "";
    throwSqlite(db_, "binding parameter " + std::to_string(index) + " of \"" + sql.substr(0, 60) + "\"", rc);
}

Statement& Statement::bind(int i, int64_t v) {
    check(sqlite3_bind_int64(stmt_, i, v), i);
    return *this;
}
Statement& Statement::bind(int i, double v) {
    check(sqlite3_bind_double(stmt_, i, v), i);
    return *this;
}
Statement& Statement::bind(int i, const std::string& v) {
    check(sqlite3_bind_text64(stmt_, i, v.data(), sqlite3_uint64(v.size()), SQLITE_TRANSIENT, SQLITE_UTF8), i);
    return *this;
}
Statement& Statement::bindBlob(int i, const void* data, size_t bytes) {
    check(sqlite3_bind_blob64(stmt_, i, data, sqlite3_uint64(bytes), SQLITE_TRANSIENT), i);
    return *this;
}
Statement& Statement::bindNull(int i) {
    check(sqlite3_bind_null(stmt_, i), i);
    return *this;
}

int Statement::column(std::string_view name) const {
    for (int c = 0, n = sqlite3_column_count(stmt_); c < n; ++c)
        if (const char* s = sqlite3_column_name(stmt_, c); s && name == s) return c;
    throw Error("no column '" + std::string(name) + "' in \"" + std::string(sqlite3_sql(stmt_) ? sqlite3_sql(stmt_) : "") + "\"");
}

bool Statement::step() {
    int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    std::string sql = sqlite3_sql(stmt_) ? sqlite3_sql(stmt_) : "";
    sqlite3_reset(stmt_);
    throwSqlite(db_, "running \"" + sql.substr(0, 60) + "\"", rc);
}

void Statement::run() {
    while (step()) {
    }
    reset();
}

void Statement::reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
}

int64_t Statement::integer(int col) const { return sqlite3_column_int64(stmt_, col); }
double Statement::real(int col) const { return sqlite3_column_double(stmt_, col); }
std::string Statement::text(int col) const {
    const unsigned char* t = sqlite3_column_text(stmt_, col);
    return t ? std::string(reinterpret_cast<const char*>(t), size_t(sqlite3_column_bytes(stmt_, col))) : std::string();
}
bool Statement::isNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
int Statement::type(int col) const { return sqlite3_column_type(stmt_, col); }
const void* Statement::blob(int col, size_t* bytes) const {
    const void* p = sqlite3_column_blob(stmt_, col);
    *bytes = size_t(sqlite3_column_bytes(stmt_, col));
    return p;
}

ReadSnapshot::ReadSnapshot(sqlite3* db) : db_(db), own_(sqlite3_get_autocommit(db) != 0) {
    if (own_ && sqlite3_exec(db_, "BEGIN", nullptr, nullptr, nullptr) != SQLITE_OK) throwSqlite(db_, "starting a read");
}

ReadSnapshot::~ReadSnapshot() {
    if (own_) sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);  // a read: nothing to commit
}

}  // namespace heft::db
