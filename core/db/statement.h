#pragma once
// A prepared SQLite statement (RAII). Internal to the object database, which owns every one.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace heft::db {

class Statement {
public:
    Statement() = default;
    Statement(sqlite3* db, std::string_view sql);  // throws heft::Error naming the SQL
    ~Statement();
    Statement(Statement&& o) noexcept;
    Statement& operator=(Statement&& o) noexcept;
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;

    Statement& bind(int i, int64_t v);
    Statement& bind(int i, int v) { return bind(i, int64_t(v)); }
    Statement& bind(int i, double v);
    Statement& bind(int i, const std::string& v);
    Statement& bind(int i, const char* v) { return bind(i, std::string(v)); }
    Statement& bindBlob(int i, const void* data, size_t bytes);
    Statement& bindNull(int i);
    Statement& bind(int i, std::optional<double> v) { return v ? bind(i, *v) : bindNull(i); }

    // Steps once: true while a row is available. Throws heft::Error on failure.
    bool step();
    // Runs to completion and resets.
    void run();
    void reset();

    int64_t integer(int col) const;
    double real(int col) const;
    std::string text(int col) const;
    bool isNull(int col) const;
    const void* blob(int col, size_t* bytes) const;

private:
    sqlite3* db_ = nullptr;
    sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace heft::db
