#pragma once
// The storage below the object database: one connection to an SQL store and its prepared
// statements. Two implementations: an SQLite file (the default, sqlite_connection) and a
// PostgreSQL server (postgres_connection), chosen by the database argument (openConnection). The
// object database writes its SQL once, in the dialect both accept (`?` parameters, ON CONFLICT,
// the schema's SQLite names), and each connection translates what it must.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace heft::db {

enum class Dialect { SQLite, PostgreSQL };
enum class ColumnType { Integer, Real, Text, Blob, Null };

// One prepared statement of a connection: bind, step through its rows, read the current one.
class SqlCursor {
public:
    virtual ~SqlCursor() = default;
    virtual void bindInteger(int i, int64_t v) = 0;  // i from 1, as SQLite's
    virtual void bindReal(int i, double v) = 0;
    virtual void bindText(int i, std::string_view v) = 0;
    virtual void bindBlob(int i, const void* data, size_t bytes) = 0;
    virtual void bindNull(int i) = 0;
    virtual bool step() = 0;    // true while a row is available; throws heft::Error
    virtual void reset() = 0;   // back to before the first step, bindings cleared
    virtual int64_t integer(int col) const = 0;
    virtual double real(int col) const = 0;
    virtual std::string text(int col) const = 0;
    virtual ColumnType type(int col) const = 0;
    virtual const void* blob(int col, size_t* bytes) const = 0;
    virtual int columnCount() const = 0;
    virtual std::string columnName(int col) const = 0;
    virtual const std::string& sql() const = 0;
};

// What marks a store as Heft's and which schema it has.
struct SchemaStamp {
    bool heft = false;   // marked as a Heft database
    bool empty = true;   // holds no tables at all (a new store)
    int version = 0;
};

class SqlConnection {
public:
    virtual ~SqlConnection() = default;
    virtual Dialect dialect() const = 0;
    // The store as messages name it: the file, or the URI without its password.
    virtual const std::string& name() const = 0;
    virtual std::unique_ptr<SqlCursor> prepare(std::string_view sql) = 0;
    virtual void exec(std::string_view sql) = 0;  // one or more statements, no rows
    // The id of the row the last INSERT of this connection made; the rows the last statement changed.
    virtual int64_t lastInsertId() = 0;
    virtual int64_t changes() = 0;
    // A write transaction holds the store's one writer lock from its start (SQLite's BEGIN
    // IMMEDIATE; an advisory lock on PostgreSQL), so that what it reads cannot change before it
    // writes and two writers never interleave. A read transaction sees one committed state.
    virtual void beginWrite() = 0;
    virtual void beginRead() = 0;
    virtual void commit() = 0;
    virtual void rollback() noexcept = 0;
    virtual bool inTransaction() const = 0;
    virtual SchemaStamp stamp() = 0;
    // Once the store is known to be Heft's (or new) and is opened to write: SQLite's WAL journal
    // (a foreign file is never touched).
    virtual void prepareForWrites() = 0;
    virtual void writeStamp(int version) = 0;  // inside the migration's write transaction
    virtual int64_t storedBytes() = 0;          // the file's (and its WAL's) or the database's size
};

// True for a PostgreSQL connection URI (postgresql:// or postgres://); anything else is a file.
bool isServerUri(std::string_view database);
// The URI without a password, for messages and logs.
std::string displayName(std::string_view database);

struct ConnectionOptions {
    bool readOnly = false;
    int busyTimeout_ms = 5000;  // how long a writer waits for the lock another one holds
};
std::unique_ptr<SqlConnection> openConnection(const std::string& database, const ConnectionOptions& options);

}  // namespace heft::db
