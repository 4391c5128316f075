#include "core/db/postgres_connection.h"

#include "core/error.h"

#include <libpq-fe.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <regex>
#include <vector>

namespace heft::db {

namespace {

// Type OIDs of pg_type (stable across versions).
constexpr Oid kBool = 16, kBytea = 17, kInt8 = 20, kInt2 = 21, kInt4 = 23, kOid = 26, kFloat4 = 700, kFloat8 = 701,
              kNumeric = 1700;
// The one writer lock of a Heft database ('HEFT'); advisory locks are per database.
constexpr long kWriterLock = 0x48454654;

std::string firstLine(const char* message) {
    std::string m = message ? message : "";
    while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
    if (auto nl = m.find('\n'); nl != std::string::npos) m = m.substr(0, nl);
    return m;
}

[[noreturn]] void throwResult(const std::string& where, const PGresult* r, PGconn* conn, const std::string& doing) {
    const char* state = r ? PQresultErrorField(r, PG_DIAG_SQLSTATE) : nullptr;
    const std::string code = state ? state : "";
    const std::string why = firstLine(r && *PQresultErrorMessage(r) ? PQresultErrorMessage(r) : PQerrorMessage(conn));
    if (code == "55P03" || code == "40P01")
        throw Error(where + ": the database is locked by another writer (gave up " + doing +
                    " after the busy timeout); nothing was changed");
    if (code == "25006") throw Error(where + ": cannot write (opened read-only) while " + doing);
    if (PQstatus(conn) == CONNECTION_BAD)
        throw Error(where + ": the connection to the server was lost while " + doing + " (" + why + ")");
    throw Error(where + ": PostgreSQL failed " + doing + ": " + why);
}

class Result {
public:
    explicit Result(PGresult* r = nullptr) : r_(r) {}
    ~Result() { PQclear(r_); }
    Result(Result&& o) noexcept : r_(o.r_) { o.r_ = nullptr; }
    Result& operator=(Result&& o) noexcept {
        std::swap(r_, o.r_);
        return *this;
    }
    PGresult* get() const { return r_; }
    bool ok() const {
        auto s = PQresultStatus(r_);
        return r_ && (s == PGRES_COMMAND_OK || s == PGRES_TUPLES_OK);
    }

private:
    PGresult* r_;
};

class PostgresConnection;

class PostgresCursor final : public SqlCursor {
public:
    PostgresCursor(PostgresConnection& c, std::string_view sql);
    ~PostgresCursor() override;

    void bindInteger(int i, int64_t v) override { set(i, std::to_string(v), false); }
    void bindReal(int i, double v) override {
        if (std::isnan(v)) return set(i, "NaN", false);
        if (std::isinf(v)) return set(i, v > 0 ? "Infinity" : "-Infinity", false);
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g", v);
        set(i, buf, false);
    }
    void bindText(int i, std::string_view v) override { set(i, std::string(v), false); }
    void bindBlob(int i, const void* data, size_t bytes) override {
        set(i, std::string(static_cast<const char*>(data), bytes), true);
    }
    void bindNull(int i) override {
        slot(i);
        values_[size_t(i - 1)].reset();
        binary_[size_t(i - 1)] = 0;
    }
    bool step() override;
    void reset() override {
        result_ = Result();
        executed_ = false;
        row_ = 0;
        decodedRow_.assign(decodedRow_.size(), -1);
        for (auto& v : values_) v.reset();
    }
    int64_t integer(int col) const override {
        if (isNullCell(col)) return 0;
        const char* v = PQgetvalue(result_.get(), row_, col);
        if (PQftype(result_.get(), col) == kBool) return *v == 't';
        if (PQftype(result_.get(), col) == kFloat8 || PQftype(result_.get(), col) == kFloat4) return int64_t(std::strtod(v, nullptr));
        return std::strtoll(v, nullptr, 10);
    }
    double real(int col) const override { return isNullCell(col) ? 0.0 : std::strtod(PQgetvalue(result_.get(), row_, col), nullptr); }
    std::string text(int col) const override {
        if (isNullCell(col)) return {};
        if (PQftype(result_.get(), col) == kBool) return *PQgetvalue(result_.get(), row_, col) == 't' ? "1" : "0";
        return std::string(PQgetvalue(result_.get(), row_, col), size_t(PQgetlength(result_.get(), row_, col)));
    }
    ColumnType type(int col) const override {
        if (isNullCell(col)) return ColumnType::Null;
        switch (PQftype(result_.get(), col)) {
        case kBool:
        case kInt2:
        case kInt4:
        case kInt8:
        case kOid: return ColumnType::Integer;
        case kFloat4:
        case kFloat8:
        case kNumeric: return ColumnType::Real;
        case kBytea: return ColumnType::Blob;
        default: return ColumnType::Text;
        }
    }
    const void* blob(int col, size_t* bytes) const override;
    int columnCount() const override { return int(columns_.size()); }
    std::string columnName(int col) const override { return columns_.at(size_t(col)); }
    const std::string& sql() const override { return sql_; }

private:
    void slot(int i) {
        if (i < 1 || i > int(values_.size()))
            throw Error("binding parameter " + std::to_string(i) + " of \"" + sql_.substr(0, 60) + "\": it has " +
                        std::to_string(values_.size()));
    }
    void set(int i, std::string v, bool binary) {
        slot(i);
        values_[size_t(i - 1)] = std::move(v);
        binary_[size_t(i - 1)] = binary ? 1 : 0;
    }
    bool isNullCell(int col) const { return !executed_ || PQgetisnull(result_.get(), row_, col); }

    PostgresConnection& c_;
    std::string sql_, name_;
    std::vector<std::optional<std::string>> values_;
    std::vector<int> binary_;
    std::vector<std::string> columns_;
    Result result_;
    bool executed_ = false;
    int row_ = 0;
    // The bytea cells decoded, by column, and the row each holds (-1: none): a column's buffer is
    // reused row after row, so reading every descriptor of a large result allocates once per column.
    mutable std::vector<std::vector<unsigned char>> decoded_;
    mutable std::vector<int> decodedRow_;
};

class PostgresConnection final : public SqlConnection {
public:
    PostgresConnection(const std::string& uri, const ConnectionOptions& options) : name_(displayName(uri)) {
        conn_ = PQconnectdb(uri.c_str());
        if (!conn_) throw Error(name_ + ": cannot connect to the server (out of memory)");
        if (PQstatus(conn_) != CONNECTION_OK) {
            std::string why = firstLine(PQerrorMessage(conn_));
            PQfinish(conn_);
            conn_ = nullptr;
            throw Error(name_ + ": cannot connect to the PostgreSQL server: " + why);
        }
        PQsetNoticeProcessor(conn_, [](void*, const char*) {}, nullptr);  // NOTICEs are not the operator's
        exec("SET client_min_messages = warning; SET lock_timeout = " + std::to_string(options.busyTimeout_ms) +
             (options.readOnly ? "; SET default_transaction_read_only = on" : ""));
    }
    ~PostgresConnection() override { PQfinish(conn_); }

    Dialect dialect() const override { return Dialect::PostgreSQL; }
    const std::string& name() const override { return name_; }
    std::unique_ptr<SqlCursor> prepare(std::string_view sql) override { return std::make_unique<PostgresCursor>(*this, sql); }
    void exec(std::string_view sql) override { run(std::string(sql), "running " + std::string(sql.substr(0, 40))); }
    int64_t lastInsertId() override {
        Result r = run("SELECT lastval()", "reading the new row's id");
        return std::strtoll(PQgetvalue(r.get(), 0, 0), nullptr, 10);
    }
    int64_t changes() override { return changes_; }
    void beginWrite() override {
        run("BEGIN; SELECT pg_advisory_xact_lock(" + std::to_string(kWriterLock) + ")", "waiting for the writer lock");
    }
    void beginRead() override { exec("BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY"); }
    void commit() override { exec("COMMIT"); }
    void rollback() noexcept override { PQclear(PQexec(conn_, "ROLLBACK")); }
    bool inTransaction() const override { return PQtransactionStatus(conn_) != PQTRANS_IDLE; }

    SchemaStamp stamp() override {
        SchemaStamp s;
        Result tables = run("SELECT count(*) FROM pg_catalog.pg_tables WHERE schemaname = current_schema()", "reading the schema");
        s.empty = std::strtoll(PQgetvalue(tables.get(), 0, 0), nullptr, 10) == 0;
        Result has = run("SELECT to_regclass('heft_schema') IS NOT NULL", "reading the schema");
        if (*PQgetvalue(has.get(), 0, 0) != 't') return s;
        Result v = run("SELECT application, version FROM heft_schema", "reading the schema version");
        if (PQntuples(v.get()) == 1 && std::string(PQgetvalue(v.get(), 0, 0)) == "heft") {
            s.heft = true;
            s.version = int(std::strtol(PQgetvalue(v.get(), 0, 1), nullptr, 10));
        }
        return s;
    }
    void writeStamp(int version) override {
        exec("CREATE TABLE IF NOT EXISTS heft_schema(application TEXT NOT NULL, version INTEGER NOT NULL); "
             "DELETE FROM heft_schema; INSERT INTO heft_schema VALUES('heft', " +
             std::to_string(version) + ")");
    }
    int64_t storedBytes() override {
        Result r = run("SELECT pg_database_size(current_database())", "reading the database's size");
        return std::strtoll(PQgetvalue(r.get(), 0, 0), nullptr, 10);
    }
    void prepareForWrites() override {}

    PGconn* conn() { return conn_; }
    std::string nextStatementName() { return "heft_" + std::to_string(++statements_); }
    void noteChanges(const PGresult* r) { changes_ = std::strtoll(PQcmdTuples(const_cast<PGresult*>(r)), nullptr, 10); }
    [[noreturn]] void fail(const PGresult* r, const std::string& doing) { throwResult(name_, r, conn_, doing); }

private:
    Result run(const std::string& sql, const std::string& doing) {
        Result r(PQexec(conn_, sql.c_str()));
        if (!r.ok()) fail(r.get(), doing);
        noteChanges(r.get());
        return r;
    }
    std::string name_;
    PGconn* conn_ = nullptr;
    int64_t statements_ = 0, changes_ = 0;
};

PostgresCursor::PostgresCursor(PostgresConnection& c, std::string_view sql) : c_(c), sql_(sql), name_(c.nextStatementName()) {
    int count = 0;
    const std::string translated = postgresParameters(sql, &count);
    values_.resize(size_t(count));
    binary_.assign(size_t(count), 0);
    const std::string doing = "preparing \"" + sql_.substr(0, 60) + "\"";
    Result prepared(PQprepare(c_.conn(), name_.c_str(), translated.c_str(), 0, nullptr));
    if (!prepared.ok()) c_.fail(prepared.get(), doing);
    Result described(PQdescribePrepared(c_.conn(), name_.c_str()));
    if (!described.ok()) c_.fail(described.get(), doing);
    for (int k = 0, n = PQnfields(described.get()); k < n; ++k) columns_.push_back(PQfname(described.get(), k));
}

PostgresCursor::~PostgresCursor() {
    if (PQtransactionStatus(c_.conn()) != PQTRANS_INERROR && PQstatus(c_.conn()) == CONNECTION_OK)
        PQclear(PQexec(c_.conn(), ("DEALLOCATE " + name_).c_str()));
}

bool PostgresCursor::step() {
    if (executed_) return ++row_ < PQntuples(result_.get());
    std::vector<const char*> values(values_.size());
    std::vector<int> lengths(values_.size());
    for (size_t k = 0; k < values_.size(); ++k) {
        values[k] = values_[k] ? values_[k]->data() : nullptr;
        lengths[k] = values_[k] ? int(values_[k]->size()) : 0;
    }
    result_ = Result(PQexecPrepared(c_.conn(), name_.c_str(), int(values.size()), values.data(), lengths.data(),
                                    binary_.data(), 0));
    if (!result_.ok()) {
        Result failed = std::move(result_);
        c_.fail(failed.get(), "running \"" + sql_.substr(0, 60) + "\"");
    }
    c_.noteChanges(result_.get());
    executed_ = true;
    row_ = 0;
    decoded_.resize(size_t(PQnfields(result_.get())));
    decodedRow_.assign(decoded_.size(), -1);
    return row_ < PQntuples(result_.get());
}

const void* PostgresCursor::blob(int col, size_t* bytes) const {
    *bytes = 0;
    if (isNullCell(col)) return nullptr;
    const char* v = PQgetvalue(result_.get(), row_, col);
    if (PQftype(result_.get(), col) != kBytea) {
        *bytes = size_t(PQgetlength(result_.get(), row_, col));
        return v;
    }
    std::vector<unsigned char>& cell = decoded_.at(size_t(col));
    if (decodedRow_[size_t(col)] != row_) {
        size_t n = 0;
        unsigned char* raw = PQunescapeBytea(reinterpret_cast<const unsigned char*>(v), &n);
        if (!raw) throw Error(c_.name() + ": a blob of \"" + sql_.substr(0, 60) + "\" does not decode");
        cell.assign(raw, raw + n);
        PQfreemem(raw);
        decodedRow_[size_t(col)] = row_;
    }
    *bytes = cell.size();
    return cell.data();
}

}  // namespace

std::unique_ptr<SqlConnection> openPostgres(const std::string& uri, const ConnectionOptions& options) {
    return std::make_unique<PostgresConnection>(uri, options);
}

std::string postgresSchemaSql(std::string_view sqliteSql) {
    std::string s(sqliteSql);
    s = std::regex_replace(s, std::regex(R"(\bid INTEGER PRIMARY KEY\b)"), "id BIGINT GENERATED BY DEFAULT AS IDENTITY PRIMARY KEY");
    s = std::regex_replace(s, std::regex(R"(\bINTEGER\b)"), "BIGINT");
    s = std::regex_replace(s, std::regex(R"(\bREAL\b)"), "DOUBLE PRECISION");
    s = std::regex_replace(s, std::regex(R"(\bBLOB\b)"), "BYTEA");
    return s;
}

std::string postgresParameters(std::string_view sql, int* count) {
    std::string out;
    int n = 0;
    bool quoted = false;
    for (char ch : sql) {
        if (ch == '\'') quoted = !quoted;
        if (ch == '?' && !quoted) out += "$" + std::to_string(++n);
        else out += ch;
    }
    *count = n;
    return out;
}

}  // namespace heft::db
