#pragma once
// A prepared statement of the object database's connection (RAII), and a Query that uses it
// once. Internal to the object database, which owns every statement. Binds are checked (an
// out-of-range index or a failed allocation throws); a Query resets its statement however its
// scope is left, so a read that throws half-way never leaves a statement mid-step holding a read
// transaction open.
#include "core/db/sql_connection.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace heft::db {

class Statement {
public:
    Statement() = default;
    Statement(SqlConnection* db, std::string_view sql) : c_(db->prepare(sql)) {}  // throws heft::Error naming the SQL

    Statement& bind(int i, int64_t v) {
        c_->bindInteger(i, v);
        return *this;
    }
    Statement& bind(int i, int v) { return bind(i, int64_t(v)); }
    Statement& bind(int i, double v) {
        c_->bindReal(i, v);
        return *this;
    }
    Statement& bind(int i, const std::string& v) {
        c_->bindText(i, v);
        return *this;
    }
    Statement& bind(int i, const char* v) { return bind(i, std::string(v)); }
    Statement& bindBlob(int i, const void* data, size_t bytes) {
        c_->bindBlob(i, data, bytes);
        return *this;
    }
    Statement& bindNull(int i) {
        c_->bindNull(i);
        return *this;
    }
    Statement& bind(int i, std::optional<double> v) { return v ? bind(i, *v) : bindNull(i); }

    // Steps once: true while a row is available. Throws heft::Error on failure.
    bool step() { return c_->step(); }
    // Runs to completion and resets.
    void run() {
        while (step()) {
        }
        reset();
    }
    void reset() { c_->reset(); }

    int64_t integer(int col) const { return c_->integer(col); }
    double real(int col) const { return c_->real(col); }
    std::string text(int col) const { return c_->text(col); }
    bool isNull(int col) const { return c_->type(col) == ColumnType::Null; }
    ColumnType type(int col) const { return c_->type(col); }
    const void* blob(int col, size_t* bytes) const { return c_->blob(col, bytes); }
    // The index of a result column by its name (AS alias or column name); throws when absent.
    int column(std::string_view name) const;

    class Query use();

private:
    std::unique_ptr<SqlCursor> c_;
};

class Query {
public:
    explicit Query(Statement& s) : s_(&s) {}
    ~Query() { s_->reset(); }
    Query(const Query&) = delete;
    Query& operator=(const Query&) = delete;

    template <class T>
    Query& bind(int i, const T& v) {
        s_->bind(i, v);
        return *this;
    }
    Query& bindBlob(int i, const void* data, size_t bytes) {
        s_->bindBlob(i, data, bytes);
        return *this;
    }
    Query& bindNull(int i) {
        s_->bindNull(i);
        return *this;
    }
    bool step() { return s_->step(); }
    void run() { s_->run(); }
    void reset() { s_->reset(); }  // early, before the scope ends (to bind it again)

    int64_t integer(int col) const { return s_->integer(col); }
    double real(int col) const { return s_->real(col); }
    std::string text(int col) const { return s_->text(col); }
    bool isNull(int col) const { return s_->isNull(col); }
    const void* blob(int col, size_t* bytes) const { return s_->blob(col, bytes); }
    int column(std::string_view name) const { return s_->column(name); }

private:
    Statement* s_;
};

inline Query Statement::use() { return Query(*this); }

// Several reads as one snapshot of the store: a read transaction sees every commit made before it
// began and none after (SQLite's WAL; PostgreSQL's repeatable read), so a session another process
// is writing, or a replacement that deletes sessions, is seen whole or not at all. Nothing when a
// transaction is open already.
class ReadSnapshot {
public:
    explicit ReadSnapshot(SqlConnection* db);  // throws heft::Error when the read cannot start
    ~ReadSnapshot();
    ReadSnapshot(const ReadSnapshot&) = delete;
    ReadSnapshot& operator=(const ReadSnapshot&) = delete;

private:
    SqlConnection* db_;
    bool own_;
};

}  // namespace heft::db
