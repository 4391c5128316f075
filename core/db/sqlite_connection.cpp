#include "core/db/sqlite_connection.h"

#include "core/db/schema.h"
#include "core/db/sqlite_error.h"
#include "core/error.h"

#include <sqlite3.h>

#include <filesystem>

namespace heft::db {

namespace {

class SqliteCursor final : public SqlCursor {
public:
    SqliteCursor(sqlite3* db, std::string_view sql) : db_(db), sql_(sql) {
        if (sqlite3_prepare_v3(db, sql.data(), int(sql.size()), SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr) != SQLITE_OK)
            throwSqlite(db, "preparing \"" + std::string(sql.substr(0, 60)) + "\"");
    }
    ~SqliteCursor() override { sqlite3_finalize(stmt_); }

    void bindInteger(int i, int64_t v) override { check(sqlite3_bind_int64(stmt_, i, v), i); }
    void bindReal(int i, double v) override { check(sqlite3_bind_double(stmt_, i, v), i); }
    void bindText(int i, std::string_view v) override {
        check(sqlite3_bind_text64(stmt_, i, v.data(), sqlite3_uint64(v.size()), SQLITE_TRANSIENT, SQLITE_UTF8), i);
    }
    void bindBlob(int i, const void* data, size_t bytes) override {
        check(sqlite3_bind_blob64(stmt_, i, data, sqlite3_uint64(bytes), SQLITE_TRANSIENT), i);
    }
    void bindNull(int i) override { check(sqlite3_bind_null(stmt_, i), i); }

    bool step() override {
        int rc = sqlite3_step(stmt_);
        if (rc == SQLITE_ROW) return true;
        if (rc == SQLITE_DONE) return false;
        sqlite3_reset(stmt_);
        throwSqlite(db_, "running \"" + sql_.substr(0, 60) + "\"", rc);
    }
    void reset() override {
        sqlite3_reset(stmt_);
        sqlite3_clear_bindings(stmt_);
    }

    int64_t integer(int col) const override { return sqlite3_column_int64(stmt_, col); }
    double real(int col) const override { return sqlite3_column_double(stmt_, col); }
    std::string text(int col) const override {
        const unsigned char* t = sqlite3_column_text(stmt_, col);
        return t ? std::string(reinterpret_cast<const char*>(t), size_t(sqlite3_column_bytes(stmt_, col))) : std::string();
    }
    ColumnType type(int col) const override {
        switch (sqlite3_column_type(stmt_, col)) {
        case SQLITE_INTEGER: return ColumnType::Integer;
        case SQLITE_FLOAT: return ColumnType::Real;
        case SQLITE_TEXT: return ColumnType::Text;
        case SQLITE_BLOB: return ColumnType::Blob;
        default: return ColumnType::Null;
        }
    }
    const void* blob(int col, size_t* bytes) const override {
        const void* p = sqlite3_column_blob(stmt_, col);
        *bytes = size_t(sqlite3_column_bytes(stmt_, col));
        return p;
    }
    int columnCount() const override { return sqlite3_column_count(stmt_); }
    std::string columnName(int col) const override {
        const char* s = sqlite3_column_name(stmt_, col);
        return s ? s : "";
    }
    const std::string& sql() const override { return sql_; }

private:
    void check(int rc, int index) {
        if (rc != SQLITE_OK)
            throwSqlite(db_, "binding parameter " + std::to_string(index) + " of \"" + sql_.substr(0, 60) + "\"", rc);
    }
    sqlite3* db_;
    std::string sql_;
    sqlite3_stmt* stmt_ = nullptr;
};

class SqliteConnection final : public SqlConnection {
public:
    SqliteConnection(const std::string& path, const ConnectionOptions& options) : path_(path) {
        namespace fs = std::filesystem;
        std::error_code ec;
        const bool exists = fs::exists(path_, ec);
        if (exists && fs::is_directory(path_, ec)) throw Error(path_ + " is a folder, not a Heft database");
        if (!exists && options.readOnly) throw Error(path_ + ": no such database");
        if (!exists && !fs::is_directory(fs::absolute(path_, ec).parent_path(), ec))
            throw Error(path_ + ": cannot create the database: its folder does not exist");
        const int flags = options.readOnly ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
        if (sqlite3_open_v2(path_.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
            std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
            sqlite3_close(db_);
            db_ = nullptr;
            throw Error(path_ + ": cannot open the database (" + why + ")");
        }
        sqlite3_extended_result_codes(db_, 1);
        sqlite3_busy_timeout(db_, options.busyTimeout_ms);
    }
    ~SqliteConnection() override { sqlite3_close_v2(db_); }

    Dialect dialect() const override { return Dialect::SQLite; }
    const std::string& name() const override { return path_; }
    std::unique_ptr<SqlCursor> prepare(std::string_view sql) override { return std::make_unique<SqliteCursor>(db_, sql); }
    void exec(std::string_view sql) override {
        const std::string text(sql);
        char* err = nullptr;
        int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &err);
        sqlite3_free(err);
        if (rc != SQLITE_OK) throwSqlite(db_, "running " + text.substr(0, 40), rc);
    }
    int64_t lastInsertId() override { return sqlite3_last_insert_rowid(db_); }
    int64_t changes() override { return sqlite3_changes64(db_); }
    void beginWrite() override { exec("BEGIN IMMEDIATE"); }
    void beginRead() override { exec("BEGIN"); }
    void commit() override { exec("COMMIT"); }
    void rollback() noexcept override { sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr); }
    bool inTransaction() const override { return sqlite3_get_autocommit(db_) == 0; }

    SchemaStamp stamp() override {
        int64_t appId = 0, version = 0, tables = 0;
        one("PRAGMA application_id", appId);
        one("PRAGMA user_version", version);
        one("SELECT count(*) FROM sqlite_master", tables);
        SchemaStamp s;
        s.empty = appId == 0 && tables == 0 && version == 0;
        s.heft = appId == kApplicationId;
        s.version = int(version);
        return s;
    }
    void writeStamp(int version) override {
        exec("PRAGMA application_id = " + std::to_string(kApplicationId));
        exec("PRAGMA user_version = " + std::to_string(version));
    }
    int64_t storedBytes() override {
        std::error_code ec;
        int64_t bytes = int64_t(std::filesystem::file_size(path_, ec));
        auto wal = std::filesystem::file_size(path_ + "-wal", ec);
        if (!ec) bytes += int64_t(wal);
        return bytes;
    }
    void prepareForWrites() override {
        {
            SqliteCursor wal(db_, "PRAGMA journal_mode = WAL");
            if (!wal.step() || wal.text(0) != "wal") throw Error(path_ + ": cannot switch the database to WAL mode");
        }
        exec("PRAGMA synchronous = NORMAL");
    }

private:
    void one(const char* sql, int64_t& out) {
        SqliteCursor c(db_, sql);
        if (c.step()) out = c.integer(0);
    }
    std::string path_;
    sqlite3* db_ = nullptr;
};

}  // namespace

std::unique_ptr<SqlConnection> openSqlite(const std::string& path, const ConnectionOptions& options) {
    auto c = std::make_unique<SqliteConnection>(path, options);
    c->exec("PRAGMA foreign_keys = ON");
    return c;
}

}  // namespace heft::db
